"""ament_flake8 on the package (the ament_python template test)."""

import pathlib

import pytest

ament_flake8 = pytest.importorskip("ament_flake8.main")

ROOT = pathlib.Path(__file__).resolve().parents[1]
SOURCES = ("hipex_ros", "test", "benchmarks", "scripts", "launch", "setup.py")
PATHS = [str(ROOT / p) for p in SOURCES if (ROOT / p).exists()]


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    """No flake8 errors under the ament configuration."""
    rc, errors = ament_flake8.main_with_errors(argv=PATHS)
    assert rc == 0, "Found %d code style errors / warnings:\n" % len(errors) + "\n".join(errors)
