"""
Compiled Prandtl-Meyer shadow Cp of the leeward faces of one condition, in SIMD lanes.

The numpy law (methods/shadow.py prandtl_meyer_shadow, gasdynamics/prandtl_meyer.py) turns
the freestream by theta = asin|sin theta|: nu2 = nu(M1) + theta, M2 = nu^-1(nu2), p2/p1
isentropic (NACA Report 1135, eqs. 44, 171; Anderson, Modern Compressible Flow, sec. 4.14),
Cp = 2 (p2/p1 - 1) / (gamma M1^2), the vacuum Cp where nu2 >= nu_max (floored).  Here, per
face, with b = sqrt(M^2 - 1) and only arithmetic (kernels/vector_math.py):

- the start b0 from a table per gamma of w = b (1 - z) against v = z^(1/4), z = nu / nu_max
  (v by vector_math.quarter_root, within 3e-9: v w'(v) / w <= 1.9 adds 6e-9 to b0;
  1025 nodes, linear; w is smooth at both ends: b ~ z^(1/3) at M -> 1 and
  b ~ (k - 1) / (nu_max - nu) at M -> infinity), within 6e-6 of b for z >= 1e-4 (M2 above
  about 1.02), 5e-4 down to z = 1e-8;
- one Halley step on f(b) = nu(b) - nu(b1) - theta, written with atan x - atan y =
  atan((x - y) / (1 + x y)) so that f carries no cancellation (its error is relative to
  theta, not to nu), f' = b^2 (1 - 1/k) / ((1 + b^2/k)(1 + b^2)) and f''/f' in closed form:
  the error of b0 cubed, below rounding (three steps for a condition with faces below
  z = 1e-4, whose freestream is within about 2 % of M = 1);
- p2/p1 = exp(gamma/(gamma - 1) (log A - log(1 + h M2^2))), A = 1 + h M1^2,
  h = (gamma - 1)/2 (log A per condition, `constants`); for gamma = 1.4, x^3 sqrt(x),
  x = A / (1 + h M2^2) (one division and one root).  These three steps run on the faces
  not floored at vacuum only (at high Mach most leeward faces are).

The faces with |sin theta| >= sin(nu_max - nu1 + MARGIN nu_max) are floored (beyond the
EDGE band: asin is within a few ulp, far below MARGIN) without their arcsine; theta and the
floored test nu1 + theta >= nu_max run on the others only
(test/test_prandtl_meyer_setaside.py).

The numpy path converges nu2 = nu1 + theta, rounded once, so the two agree to p2/p1 within
1e-13 absolute (Cp to 1e-12 relative except as theta -> 0, where that rounding of nu2 is the
numpy path's own error; test/test_fused_laws.py).  Faces with nu2 within 1e-12 of nu_max
are flagged `edge` and left to the numpy law (kernels/composed.py), so that the floored
flags are the same.
"""

import math
import threading

import numpy as np

from hipex_ros.gasdynamics.prandtl_meyer import inverse_prandtl_meyer, nu_max
from hipex_ros.methods.kernels import njit
from hipex_ros.methods.kernels.distinct import njit_distinct
from hipex_ros.methods.kernels.vector_math import asin_pos, atan2_pos, exp_neg, log_pos
from hipex_ros.methods.kernels.vector_math import quarter_root

#: Intervals of the start table in v = (nu / nu_max)^(1/4).
N_TABLE = 1024
#: Relative band about nu_max left to the numpy law.
EDGE = 1.0e-12
#: Relative margin of the set-aside of the surely floored faces by sin theta (`shadow_cp`).
MARGIN = 4.0 * EDGE
#: Below this nu / nu_max (M2 -> 1, b ~ nu^(1/3)) the start is within 5e-4 only, not 3e-6:
#: a condition with such faces takes three Halley steps.
LOW = 1.0e-4
#: Per-condition constants: b1, nu(M1), log(1 + h M1^2), 2 / (gamma M1^2).
N_CONSTANTS = 4

_TABLES = {}
_LOCK = threading.Lock()


def start_table(gamma: float) -> np.ndarray:
    """
    (N_TABLE + 1,) w = b (1 - z) at v = i / N_TABLE, z = v^4 (module docstring), kept per gamma.

    From the numpy inverse (gasdynamics.prandtl_meyer.inverse_prandtl_meyer); the last node
    is the limit (k - 1) / nu_max.
    """
    key = float(gamma)
    with _LOCK:
        table = _TABLES.get(key)
        if table is None:
            z = np.linspace(0.0, 1.0, N_TABLE + 1) ** 4
            top = float(nu_max(key))
            mach = inverse_prandtl_meyer(z[:-1] * top, key)
            table = np.empty(N_TABLE + 1)
            table[:-1] = np.sqrt(np.maximum(mach * mach - 1.0, 0.0)) * (1.0 - z[:-1])
            table[-1] = ((key + 1.0) / (key - 1.0) - 1.0) / top
            _TABLES[key] = table
        return table


def constants(mach: np.ndarray, gamma: float) -> np.ndarray:
    """
    Per-condition constants, (C, N_CONSTANTS): b1, nu(M1), log(1 + h M1^2), 2/(gamma M1^2).

    The numpy law's expressions (prandtl_meyer_nu, isentropic_pressure_ratio, the Cp factor
    of shadow.prandtl_meyer_shadow), compiled: libm's atan and log, within an ulp of numpy's
    (nu(M1) only places the start and the floored test, whose edge goes to numpy).
    """
    m = np.ascontiguousarray(mach, dtype=np.float64)
    out = np.empty((m.shape[0], N_CONSTANTS))
    _constants(m, float(gamma), out)
    return out


@njit(error_model="numpy")
def _constants(mach, gamma, out):
    """Body of `constants`: one row of out per Mach number of mach (C,)."""
    rk = math.sqrt((gamma + 1.0) / (gamma - 1.0))
    h = 0.5 * (gamma - 1.0)
    for i in range(mach.shape[0]):
        m = mach[i]
        b = math.sqrt(max(m * m - 1.0, 0.0))
        out[i, 0] = b
        out[i, 1] = rk * math.atan(b / rk) - math.atan(b)
        out[i, 2] = math.log(1.0 + h * m * m)
        out[i, 3] = 2.0 / (gamma * (m * m))


@njit(inline="always", error_model="numpy")
def _atan2(y, x):
    """atan(y / x) for a signed y and x > 0."""
    a = atan2_pos(abs(y), x)
    return a if y >= 0.0 else -a


@njit_distinct(error_model="numpy", fastmath={"contract"})  # a * b + c: one FMA
def _halley(b_work, theta_work, n_dark, b1, rk, q):
    """One Halley step on each b of b_work (n,) (module docstring), vectorized."""
    for j in range(n_dark):
        # Halley on f(b) = nu(b) - nu(b1) - theta (module docstring): with P = (1 + q b^2)
        # (1 + b^2), f' = (1 - q) b^2 / P and f''/f' = 2 (1 - q b^4) / (b P), the step
        # (f/f') / (1 - f f'' / (2 f'^2)) is f P b / ((1 - q) b^3 - f (1 - q b^4))
        b = b_work[j]
        d = b - b1
        b2 = b * b
        f = (rk * _atan2(d, rk * (1.0 + b * b1 * q)) - _atan2(d, 1.0 + b * b1)
             - theta_work[j])
        big_p = (1.0 + q * b2) * (1.0 + b2)
        b_work[j] = b - f * big_p * b / ((1.0 - q) * b2 * b - f * (1.0 - q * b2 * b2))


@njit_distinct(error_model="numpy", fastmath={"contract"})
def shadow_cp(dark_s, n_dark, k, table, gamma, out, theta_work, b_work, live):
    """
    Prandtl-Meyer Cp of the n_dark leeward faces dark_s (< 0) of one condition, into out.

    k: the condition's constants (N_CONSTANTS); theta_work, b_work (n,) float and live (n,)
    int: workspace.  Returns the number of faces floored at vacuum, those within EDGE of
    nu_max excluded, and the number of the latter (`edge_nu`).  The vacuum Cp of every face
    and the faces not surely floored by sin theta gathered (module docstring), theta and
    the floored test on them (vectorized; the few floored after all set aside), then the
    start, Halley step and pressure (three vectorized loops: one loop of all three runs at
    half the speed, register pressure; theta in the loop of the start, slower), scattered.
    """
    b1, nu1, log_a, factor = k[0], k[1], k[2], k[3]
    rk2 = (gamma + 1.0) / (gamma - 1.0)
    rk = math.sqrt(rk2)
    q = 1.0 / rk2
    top = (rk - 1.0) * (0.5 * math.pi)
    inv_top = 1.0 / top
    h = 0.5 * (gamma - 1.0)
    # Faces with |sin theta| >= s_hi are floored, beyond the EDGE band: nu1 + asin_pos(x)
    # >= top + MARGIN - (rounding, ~1e-15) there; the others are tested as edge_nu does.
    gap = top - nu1 + MARGIN * top
    s_hi = math.sin(gap) if gap < 0.5 * math.pi else 2.0
    n_cand = 0
    for j in range(n_dark):  # the candidates (not surely floored), gathered
        x = min(-dark_s[j], 1.0)
        out[j] = -factor  # the vacuum Cp (the faces not floored are overwritten)
        theta_work[n_cand] = x
        live[n_cand] = j
        n_cand += x < s_hi
    n_floored = n_dark - n_cand
    n_edge = n_over = 0
    for j in range(n_cand):  # theta, the floored faces; selects, no branch
        theta = asin_pos(theta_work[j])
        nu2 = nu1 + theta  # as edge_nu
        near = abs(nu2 - top) <= EDGE * top
        n_over += nu2 >= top and not near
        n_edge += near
        theta_work[j] = theta
    n_live = n_cand
    if n_over:  # candidates floored after all (within MARGIN of s_hi): set aside
        n_live = 0
        for j in range(n_cand):
            nu2 = nu1 + theta_work[j]
            theta_work[n_live] = theta_work[j]
            live[n_live] = live[j]
            n_live += nu2 < top or abs(nu2 - top) <= EDGE * top
        n_floored += n_over
    n_low = 0
    for j in range(n_live):  # the start b0 (module docstring)
        z = min((nu1 + theta_work[j]) * inv_top, 1.0 - 1.0e-12)
        n_low += z < LOW
        pos = quarter_root(z) * N_TABLE
        i = min(int(pos), N_TABLE - 1)
        low = table[i]
        b_work[j] = (low + (pos - i) * (table[i + 1] - low)) / (1.0 - z)
    for _ in range(1 if n_low == 0 else 3):  # near M = 1 the start is poorer: 3 steps
        _halley(b_work, theta_work, n_live, b1, rk, q)
    if gamma == 1.4:  # p2/p1 = x^3.5 = x^3 sqrt(x): one division and one root
        _pressure(b_work, live, n_live, h, 1.0 + h * (1.0 + b1 * b1), 0.0, 0.0, factor,
                  True, out)
    else:
        _pressure(b_work, live, n_live, h, 0.0, gamma / (gamma - 1.0), log_a, factor, False,
                  out)
    return n_floored, n_edge


@njit(inline="always", error_model="numpy")
def _pressure(b_work, live, n_live, h, big_a, power, log_a, factor, rational, out):
    """
    Cp of the faces live[:n_live] (b = sqrt(M2^2 - 1) in b_work) into out, scattered.

    p2/p1 = x^(gamma/(gamma-1)), x = A / (1 + h M2^2), A = 1 + h M1^2 (isentropic, NACA
    1135 eq. 44): for gamma = 1.4 (`rational`, A given) x^3 sqrt(x), else exp(power
    (log A - log(1 + h M2^2))) (log A given).
    """
    for j in range(n_live):
        b = b_work[j]
        m2 = 1.0 + h * (1.0 + b * b)
        if rational:
            x = big_a / m2
            p = x * x * x * math.sqrt(x)
        else:
            p = exp_neg(power * (log_a - log_pos(m2)))
        out[live[j]] = (p - 1.0) * factor


@njit(error_model="numpy", fastmath={"contract"})  # as shadow_cp: the same bits
def edge_nu(sin_theta, nu1, gamma):
    """
    nu2 of leeward elements (n,) as `shadow_cp` computes it, and whether it is within EDGE.

    The same operations, so the same bits: the faces `shadow_cp` left to the numpy law.
    """
    top = (math.sqrt((gamma + 1.0) / (gamma - 1.0)) - 1.0) * (0.5 * math.pi)
    near = np.empty(sin_theta.shape[0], dtype=np.bool_)
    for j in range(sin_theta.shape[0]):
        nu2 = nu1[j] + asin_pos(min(-sin_theta[j], 1.0))
        near[j] = abs(nu2 - top) <= EDGE * top
    return near
