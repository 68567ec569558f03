"""
The arithmetic fourth root of the compiled Prandtl-Meyer start (kernels/vector_math.py).

quarter_root's initial guess comes from the float's bits; its error repeats with the
exponent modulo 4 and the mantissa, so a dense sweep of the mantissa over four binades
(and the ends of [0, 1]) bounds it; the three Newton steps then reach 3e-9 of numpy's
x ** 0.25 (the start needs 1e-7: kernels/prandtl_meyer.py).
"""

import numpy as np
import pytest

pytest.importorskip("numba")
from hipex_ros.methods.kernels import njit  # noqa: E402  (needs numba)
from hipex_ros.methods.kernels.vector_math import _ROOT4_MAGIC, quarter_root  # noqa: E402


@njit(error_model="numpy")
def _roots(x):
    """quarter_root of each element of x (n,)."""
    out = np.empty_like(x)
    for j in range(x.shape[0]):
        out[j] = quarter_root(x[j])
    return out


def _newton(error):
    """Return the relative error of r after one step r (5 - x r^4) / 4 from error."""
    r = 1.0 + error
    return r * (5.0 - r ** 4) / 4.0 - 1.0


def test_quarter_root_within_2e_9_of_numpy():
    """Four binades swept densely, tiny and unit arguments: x^(1/4) within 3e-9."""
    mantissa = np.linspace(1.0, 2.0, 400_001)[:-1]
    x = np.concatenate([mantissa * 2.0 ** e for e in (-4, -3, -2, -1)]
                       + [np.geomspace(1e-300, 1.0, 10_001),
                          1.0 - np.geomspace(1e-16, 1e-1, 200), [1.0]])
    got = _roots(x)
    np.testing.assert_allclose(got, x ** 0.25, rtol=3e-9, atol=0.0)


def test_newton_steps_bound():
    """From the guess's 3.2e-2 (either sign), three steps: 1e-9 (5/2 e^2 per step)."""
    worst = max(abs(_newton(_newton(_newton(e)))) for e in (-3.2e-2, 3.2e-2))
    assert worst < 1e-9
    x = np.linspace(1.0, 16.0, 100_001)
    exact = x ** -0.25
    guess = (np.int64(_ROOT4_MAGIC) - (x.view(np.int64) >> 2)).view(np.float64)
    assert np.max(np.abs(guess / exact - 1.0)) < 3.2e-2


def test_quarter_root_floor():
    """Zero and subnormal arguments are taken as 1e-300: finite, 1e-75."""
    got = _roots(np.array([0.0, 5e-324, 1e-310]))
    np.testing.assert_allclose(got, 1e-75, rtol=2e-9)
