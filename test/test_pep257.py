"""ament_pep257 on the package (the ament_python template test)."""

import pathlib

import pytest

ament_pep257 = pytest.importorskip("ament_pep257.main")

ROOT = pathlib.Path(__file__).resolve().parents[1]
SOURCES = ("hipex_ros", "test", "benchmarks", "scripts", "launch", "setup.py")
PATHS = [str(ROOT / p) for p in SOURCES if (ROOT / p).exists()]


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    """No docstring style errors under the ament convention."""
    # D401 (imperative mood) is added to the ament ignores: fixtures, properties and helpers
    # here are described by what they return ("The reference area ...").
    rc = ament_pep257.main(argv=[*PATHS, "--add-ignore", "D401"])
    assert rc == 0, "Found code style errors / warnings"
