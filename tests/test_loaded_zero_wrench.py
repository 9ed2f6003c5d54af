"""--loaded under a zero wrench is refused (exit 2, naming ``wrench``): the stiffness "under the
case's wrench" is then the linear one, and the deflection's relative change would be 0 / 0 --
printed as "holds" with exit 0 before (found by an adversarial pass, 2026-12-17)."""
from pathlib import Path

from tests.inprocess import run_main

CASES = Path(__file__).resolve().parents[1] / "cases"


def test_loaded_with_a_zero_wrench_is_refused_by_key(tmp_path):
    text = (CASES / "example2.yaml").read_text()
    assert "wrench: {fy: 0.0, fz: 500.0, mx: 0.0}" in text
    case = tmp_path / "zero.yaml"
    case.write_text(text.replace("wrench: {fy: 0.0, fz: 500.0, mx: 0.0}", "wrench: {fy: 0.0, fz: 0.0, mx: 0.0}"))
    out = tmp_path / "out"
    run = run_main(str(case), "--loaded", "--quiet", "--out", str(out))
    assert run.returncode == 2
    assert "wrench: --loaded" in run.stderr and "zero" in run.stderr and "Traceback" not in run.stderr
    assert not out.exists() and run.stdout == ""
