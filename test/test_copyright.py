"""ament_copyright (skipped where ament_copyright is not installed, as on the PyPI path)."""

import pytest

ament_copyright = pytest.importorskip("ament_copyright.main",
                                      reason="ament_copyright is not on PyPI")


@pytest.mark.copyright
@pytest.mark.linter
@pytest.mark.skip(reason="no copyright headers in this package yet")
def test_copyright():
    """Copyright headers (not used)."""
    rc = ament_copyright.main(argv=[".", "test"])
    assert rc == 0, "Found errors"
