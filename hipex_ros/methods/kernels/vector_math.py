"""
atan, asin, log and exp in arithmetic only, so that the compiler vectorizes the loops using them.

numba calls libm for math.atan, math.log, math.exp, one element at a time (no vector math
library here); these versions use only +, *, /, sqrt, selects and the bits of the float, so
that a loop over faces runs in SIMD lanes.  Each reduces its argument by exact identities and
sums a truncated Taylor series (coefficients exact, truncation below 1e-17 relative) or, for
atan, a polynomial interpolant of the same accuracy:

- atan: atan x = pi/2 - atan(1/x) for x > 1, atan x = pi/6 + atan((sqrt(3) x - 1) / (x +
  sqrt(3))) for x > tan(pi/12), then a degree-7 polynomial in t^2 on |t| <= tan(pi/12);
  as atan2_pos(y, x) on the pair, one division (divisions bound these loops);
- asin x = atan(x / sqrt((1 - x)(1 + x))) (x in [0, 1]; 1 - x is exact for x >= 1/2);
- log x = e ln 2 + 2 atanh((m - 1)/(m + 1)), x = m 2^e with m in [sqrt(1/2), sqrt(2)) (the
  float's exponent bits; ln 2 split in two parts), the atanh series to t^21;
- exp y = 2^n exp(r), n = round(y / ln 2), |r| <= ln(2)/2, the series to r^14; 2^n built
  from its exponent bits, 0 below 2^-1022.

Each is within a few units in the last place of numpy's (test/test_fused_laws.py), which is
what the kernels need to agree with the numpy path to 1e-12.
"""

import math

import numpy as np

from hipex_ros.methods.kernels import njit

_HALF_PI = 0.5 * math.pi
_SIXTH_PI = math.pi / 6.0
_SQRT3 = math.sqrt(3.0)
_TAN_12 = 2.0 - math.sqrt(3.0)  # tan(pi/12)
#: atan(t) = t + t u P(u), u = t^2 <= tan^2(pi/12): P's monomial coefficients, the degree-7
#: Chebyshev interpolant of (atan(t)/t - 1)/u on [0, tan^2(pi/12)] (numpy.polynomial; within
#: 1.1 units in the last place, test/test_fused_laws.py); near -1/3, 1/5, -1/7 (Taylor).
ATAN = (-0.3333333333333317, 0.19999999999728552, -0.1428571423903624, 0.11111106703915719,
        -0.09090666759274615, 0.07684689015199697, -0.06531917660278477, 0.04617255554830964)
#: atanh(t) = t (1 + sum ATANH[k] t^(2k)), |t| <= 3 - 2 sqrt(2): the Taylor series.
ATANH = tuple(1.0 / (2 * k + 1) for k in range(11))
#: exp(r) = sum EXP[k] r^k, |r| <= ln(2)/2: the Taylor series.
EXP = tuple(1.0 / math.factorial(k) for k in range(15))
_LN2_HI = 6.93147180369123816490e-01  # ln 2 = _LN2_HI + _LN2_LO, _LN2_HI with 32 bits
_LN2_LO = 1.90821492927058770002e-10
_INV_LN2 = 1.0 / math.log(2.0)
_ROUND = 1.5 * 2.0 ** 52  # adding it rounds to an integer held in the low mantissa bits
_MANTISSA = (1 << 52) - 1
_ONE_BITS = 1023 << 52
_SQRT2 = math.sqrt(2.0)
#: 2^52 * 1.25 * (1023 - 0.0475): minus a quarter of a float's bits, about x^(-1/4).
_ROOT4_MAGIC = 5758710622272146432


@njit(inline="always", error_model="numpy")
def atan2_pos(y, x):
    """
    Arctangent of y / x for y, x >= 0, not both 0, with one division (x = 0 gives pi/2).

    The reductions of the module docstring on the pair: y > x swaps them (pi/2 - atan(x /
    y)), then y > tan(pi/12) x maps them to (sqrt(3) y - x, y + sqrt(3) x) (pi/6 + ...).
    """
    big = y > x
    n = x if big else y
    d = y if big else x
    mid = n > _TAN_12 * d
    num = _SQRT3 * n - d if mid else n
    den = n + _SQRT3 * d if mid else d
    t = num / den
    u = t * t
    k = ATAN
    p = k[7]
    for j in range(6, -1, -1):  # unrolled (constant trip count)
        p = k[j] + u * p
    r = t + t * (u * p)
    r = r + _SIXTH_PI if mid else r
    return _HALF_PI - r if big else r


@njit(inline="always", error_model="numpy")
def atan_pos(x):
    """Arctangent of x >= 0 (inf gives pi/2)."""
    return atan2_pos(x, 1.0) if x < math.inf else _HALF_PI


@njit(inline="always", error_model="numpy")
def asin_pos(x):
    """Arcsine of x in [0, 1]: atan(x / sqrt((1 - x)(1 + x)))."""
    return atan2_pos(x, math.sqrt((1.0 - x) * (1.0 + x)))


@njit(inline="always", error_model="numpy")
def log_pos(x):
    """Natural logarithm of a normal x > 0 (the exponent bits, then the atanh series)."""
    bits = np.float64(x).view(np.int64)
    e = (bits >> 52) - 1023
    m = np.int64((bits & _MANTISSA) | _ONE_BITS).view(np.float64)
    high = m > _SQRT2
    m = 0.5 * m if high else m
    e = e + 1 if high else e
    t = (m - 1.0) / (m + 1.0)
    u = t * t
    k = ATANH
    p = k[10]
    for j in range(9, 0, -1):
        p = k[j] + u * p
    fe = float(e)
    return fe * _LN2_HI + (2.0 * (t + t * (u * p)) + fe * _LN2_LO)


@njit(inline="always", error_model="numpy")
def exp_neg(y):
    """Exponential of y <= 0 (0 below about -708, where 2^n is not normal)."""
    shifted = y * _INV_LN2 + _ROUND
    n = shifted - _ROUND
    r = (y - n * _LN2_HI) - n * _LN2_LO
    k = EXP
    p = k[14]
    for j in range(13, -1, -1):
        p = k[j] + r * p
    n_int = np.float64(shifted).view(np.int64) - np.float64(_ROUND).view(np.int64)
    scale = np.int64((n_int + 1023) << 52).view(np.float64)
    return p * scale if n > -1022.0 else 0.0


@njit(inline="always", error_model="numpy")
def quarter_root(x):
    """
    x^(1/4) of x in [0, 1], within 3e-9 relative (x below 1e-300 taken as 1e-300): no root.

    r = x^(-1/4) from the float's bits (the exponent and mantissa divided by -4 about
    _ROOT4_MAGIC: within 3.2e-2), three Newton steps r (5 - x r^4) / 4 on r^-4 = x (error
    e -> about -5/2 e^2: below 1e-9; test/test_prandtl_meyer_start.py), then x r^3.  For
    starts (kernels/prandtl_meyer.py), where two square roots cost more.
    """
    y = max(x, 1.0e-300)
    r = np.int64(_ROOT4_MAGIC - (np.float64(y).view(np.int64) >> 2)).view(np.float64)
    q = 0.25 * y
    for _ in range(3):  # unrolled (constant trip count)
        r2 = r * r
        r = r * (1.25 - q * (r2 * r2))
    return y * (r * (r * r))
