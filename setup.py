"""What pyproject.toml cannot say: the code's packages found, not listed, plus the bundled cases.

The case files live in the top-level ``cases/`` folder of the checkout (the README's
``python -m compare cases/case1.yaml``); a wheel carries them inside the package as
``compare/bundled_cases/`` (the package data of packages mapped onto ``cases/`` and its
subfolders), where ``compare.casefiles.bundled`` finds them from any folder.  tests/test_wheel_install.py
checks the built wheel against the tree.
"""
from setuptools import find_namespace_packages, find_packages, setup

CODE = ["fem", "analytic", "compare", "benchmarks"]
CASES = "compare.bundled_cases"
"""The package the wheel puts the ``cases/`` folder in (``compare/bundled_cases``)."""
CASE_PACKAGES = [CASES] + [f"{CASES}.{sub}" for sub in find_namespace_packages("cases")]
CASE_FILES = ["*.yaml", "*.csv"]
"""The case files and the trajectory tables a case may name."""

setup(
    packages=find_packages(include=[name for top in CODE for name in (top, f"{top}.*")]) + CASE_PACKAGES,
    package_dir={CASES: "cases"},
    package_data={package: CASE_FILES for package in CASE_PACKAGES},
)
