"""compare.studies.design.allocator: the allocator of a process that evaluates designs is tuned
once on glibc, and never where the user set glibc's own MALLOC_*_ variables."""
import platform

import pytest

from compare.studies.design import allocator


@pytest.mark.skipif(platform.system() != "Linux" or platform.libc_ver()[0] != "glibc", reason="glibc only")
def test_glibc_allocator_is_tuned_once(monkeypatch):
    """mallopt answers 1 for each setting (glibc's documented success value, malloc.h)."""
    for name in allocator.USER_VARIABLES + ("GLIBC_TUNABLES",):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(allocator, "_state", {})
    assert allocator.keep_freed_memory() is True
    assert allocator._state == {"tuned": True}
    monkeypatch.setattr(allocator, "_tune", lambda: pytest.fail("tuned twice"))
    assert allocator.keep_freed_memory() is True


@pytest.mark.parametrize("name", allocator.USER_VARIABLES)
def test_the_users_malloc_variables_win(monkeypatch, name):
    monkeypatch.setenv(name, "1048576")
    monkeypatch.setattr(allocator, "_state", {})
    assert allocator.keep_freed_memory() is False


@pytest.mark.skipif(platform.system() != "Linux" or platform.libc_ver()[0] != "glibc", reason="glibc only")
def test_dasks_nanny_default_is_not_the_users_choice(monkeypatch):
    """Dask's nanny puts MALLOC_TRIM_THRESHOLD_=65536 in every worker's environment by default
    (distributed.yaml, nanny.pre-spawn-environ): that worker is tuned all the same."""
    for name in allocator.USER_VARIABLES + ("GLIBC_TUNABLES",):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "65536")
    monkeypatch.setattr(allocator, "_state", {})
    assert allocator.keep_freed_memory() is True


def test_the_users_glibc_malloc_tunables_win(monkeypatch):
    for name in allocator.USER_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("GLIBC_TUNABLES", "glibc.malloc.mmap_threshold=1048576")
    monkeypatch.setattr(allocator, "_state", {})
    assert allocator.keep_freed_memory() is False
