"""
Compiled tangent-wedge law: sin(theta) -> weak-shock p2/p1 -> Cp of a block, vectorized.

The weak attached shock is the same closed-form root of Thompson's cubic as the numpy path
(gasdynamics.oblique_shock._weak_root, Anderson, Modern Compressible Flow, eq. 4.19; p2/p1 as
in _pressure_from_w; Cp = 2 (p2/p1 - 1) / (gamma M^2), Anderson, HHTGD, sec. 14.4; beyond
detachment the modified Newtonian Cp,max sin^2 theta, docs/interfaces.md section 1), with
its three transcendental functions replaced by exact identities so that the compiler
vectorizes the loop (only +, *, /, sqrt):

- tan(asin s) = s / sqrt(1 - s^2) (attached faces have s < sin 46 deg, no cancellation);
- c = cos(acos(x) / 3), x in [0, 1], the root in [cos 30 deg, 1] of the Chebyshev cubic
  4 c^3 - 3 c = x: a degree-12 polynomial (error below 1e-12, test/test_fused.py) polished
  by one Newton step, whose error is at most 2 e^2 (|f''| <= 24, f' >= 6 there): rounding;
- theta <= theta_max is s <= sin(theta_max); within 1e-9 of it, numpy's arcsin and
  theta_max decide, as in the numpy path, so that the detached flags are the same.

The two paths agree to rounding: p2/p1 to 1e-13 relative, which is Cp to 1e-12 relative
except where p2/p1 - 1 cancels (theta -> 0, where both carry that cancellation).  Faces in
shadow (sin theta <= 0) carry Cp = 0 exactly.
"""

import math

import numpy as np

from hipex_ros.gasdynamics import theta_max
from hipex_ros.gasdynamics.normal_shock import check_mach_gamma
from hipex_ros.methods.kernels import FusedLaw, njit

_THIRD = 1.0 / 3.0
_TINY = 1.0e-30  # floor of M^2 - 1, as gasdynamics.oblique_shock
#: Relative width about sin(theta_max) within which detachment is decided by asin.
_EDGE = 1.0e-9
#: Columns of the per-condition constants (`constants`).
N_CONSTANTS = 13
#: Monomial coefficients in y = 2 x - 1 of the degree-12 Chebyshev interpolant of
#: cos(acos(x) / 3) on [0, 1] (numpy.polynomial.chebyshev; test/test_fused.py checks them).
COS_THIRD = (0.9396926207859091, 0.06582180726417114, -0.006431413985233242,
             0.0011066551868964777, -0.0002336453479388487, 5.491258500562023e-05,
             -1.3790732492695793e-05, 3.6294824912772155e-06, -9.853842087983093e-07,
             2.63637507858496e-07, -7.465049134864348e-08, 2.99510081078913e-08,
             -8.793115797162001e-09)
#: Cubic in c within 2.2e-4 of 1 / (12 c^2 - 3) on [cos 30 deg, 1] (least squares; checked in
#: test/test_fused.py): the gain of the Newton step of `cos_third`.
NEWTON_GAIN = (3.3600538510810636, -8.613275448903565, 7.779374876220956, -2.4150660672573774)


def constants(mach: np.ndarray, gamma: float) -> np.ndarray:
    """
    Per-condition constants of the kernel, (C, N_CONSTANTS) float.

    Columns: the weak-root coefficients scale, (1 + e)/2, e, M^2 - 1, 4 k M^2, 1 - k and
    theta_max of oblique_shock._coefficients, 2 / (gamma M^2), the Rayleigh-pitot Cp,max
    (normal_shock.rayleigh_pitot_cp_max) and sin(theta_max) (1 -/+ 1e-9); compiled, the same
    operations in the same order (test/test_fused.py compares them).

    Parameters
    ----------
    mach : (C,) float
        Mach numbers, >= 1.
    gamma : float
        Ratio of specific heats, > 1.

    """
    m, g = check_mach_gamma(np.asarray(mach, dtype=np.float64).reshape(-1), gamma)
    out = np.empty((m.shape[0], N_CONSTANTS))
    _constants(m, float(g), out)
    return out


@njit(inline="always", error_model="numpy")
def shock_constants(m, g):
    """
    (M^2 - 1, max(M^2 - 1, tiny), B, e, theta_max, beta*) of one Mach number (compiled).

    As oblique_shock._coefficients and _theta_max: A = 1 + (g-1)/2 M^2, B = 1 + (g+1)/2 M^2,
    e = 3 A / (B (M^2 - 1)); sin^2 beta* of NACA 1135 eq. 168 and theta_max = theta(beta*).
    """
    gp1, gm1 = g + 1.0, g - 1.0
    m2 = m * m
    m2m1 = m2 - 1.0
    mm = max(m2m1, _TINY)
    b = 1.0 + 0.5 * gp1 * m2
    e = 3.0 * (1.0 + 0.5 * gm1 * m2) / (b * mm)
    root = math.sqrt(gp1 * (gp1 / 16.0 * m2 * m2 + 0.5 * gm1 * m2 + 1.0))
    beta = math.asin(math.sqrt(min((0.25 * gp1 * m2 - 1.0 + root) / (g * m2), 1.0)))
    sin_b, cos_b = math.sin(beta), math.cos(beta)
    t_max = math.atan2(2.0 * cos_b * (m2 * sin_b * sin_b - 1.0),
                       sin_b * (m2 * (g + math.cos(2.0 * beta)) + 2.0))
    return m2m1, mm, b, e, t_max, beta


@njit(error_model="numpy")
def _constants(mach, g, out):
    """Body of `constants`: one row of out (C, N_CONSTANTS) per Mach number of mach (C,)."""
    gp1 = g + 1.0
    gm1 = g - 1.0
    k = 2.0 * g / gp1
    for i in range(mach.shape[0]):
        m = mach[i]
        m2 = m * m
        m2m1, mm, b, e, t_max, _ = shock_constants(m, g)
        pitot = (0.5 * gp1 * m2) ** (g / gm1) * (gp1 / (2.0 * g * m2 - gm1)) ** (1.0 / gm1)
        s_max = math.sin(t_max)
        row = out[i]
        row[0], row[1], row[2], row[3] = b / (3.0 * math.sqrt(mm)), 0.5 * (1.0 + e), e, m2m1
        row[4], row[5], row[6] = 4.0 * k * m2, 1.0 - k, t_max
        row[7], row[8] = 2.0 / (g * m * m), 2.0 * (pitot - 1.0) / (g * m2)
        row[9], row[10] = s_max * (1.0 - _EDGE), s_max * (1.0 + _EDGE)
        row[11], row[12] = m, g


@njit(inline="always", error_model="numpy")
def cos_third(x):
    """
    cos(acos(x) / 3) for x in [0, 1]: COS_THIRD, then one Newton step on 4c^3 - 3c = x.

    The step divides by the derivative 12 c^2 - 3 through NEWTON_GAIN, within 2.2e-4 of its
    reciprocal, so that the error e <= 1e-12 of the polynomial becomes 2.2e-4 e + 2 e^2.
    """
    k = COS_THIRD
    y = 2.0 * x - 1.0
    c = k[12]
    for j in range(11, -1, -1):  # unrolled by the compiler (constant trip count)
        c = k[j] + y * c
    g = NEWTON_GAIN
    return c - (4.0 * c * c * c - 3.0 * c - x) * (g[0] + c * (g[1] + c * (g[2] + c * g[3])))


@njit(inline="always", error_model="numpy")
def weak_w2(s, scale, half, e):
    """
    (W V^2)^2 and V^4 of the weak attached shock at sin theta = s, 0 <= s < 1: W^2 = n2 / v4.

    _weak_root's steps with tan theta = s / q, q = sqrt(1 - s^2), and sigma = a / q,
    a = scale s, multiplied through by q: r = R / q with R^2 = a^2 + q^2 / 3,
    -z = a (a^2 + (1+e)/2 q^2) / R^3, v = V / q with V = 2 R cos(acos(-z)/3) + a, so that
    P = e a / V and S = (1 + P) q / V; W = S + sqrt(S^2 - 4 P).  Multiplied through by
    V^4: with X = (V + e a)^2 q^2 and D = X - 4 e a V^3 (= V^4 (S^2 - 4 P)),
    (W V^2)^2 = X + D + 2 sqrt(X D) (a sum of non-negative terms), so that q and
    sqrt(S^2 - 4 P) are one square root and 1 / V goes: one division and two square roots,
    the units these loops wait on.  s = 0 gives the Mach wave, W = 2.
    """
    a = scale * s
    q2 = 1.0 - s * s
    a2 = a * a
    big_r2 = a2 + q2 * _THIRD
    big_r = math.sqrt(big_r2)
    x = min(a * (a2 + half * q2) / (big_r * big_r2), 1.0)     # -z
    v = 2.0 * big_r * cos_third(x) + a                         # V
    ea = e * a
    u = v + ea
    big_x = u * u * q2                                          # X = (V + e a)^2 q^2
    v2 = v * v
    d = max(big_x - 4.0 * ea * v2 * v, 0.0)                     # D
    n2 = (big_x + d) + 2.0 * math.sqrt(big_x * d)               # (W V^2)^2
    return n2, v2 * v2


@njit(inline="always", error_model="numpy")
def _attached_cp(s, scale, half, e, m2m1, c4, c0, factor):
    """
    Tangent-wedge Cp of the weak attached shock at sin theta = s, 0 <= s < 1.

    W^2 = n2 / v4 of `weak_w2`, then p2/p1 as _pressure_from_w: two divisions and two
    square roots in all.
    """
    n2, v4 = weak_w2(s, scale, half, e)
    return (c4 * v4 / (n2 * m2m1 + 4.0 * v4) + c0 - 1.0) * factor


@njit(inline="always", error_model="numpy")
def wedge_cp(k, cp_star, s2, inv_den, lit_s, n_lit, lit_cp, lit_detached):
    """
    Tangent-wedge Cp of the n_lit lit faces lit_s of one condition (constants k) into lit_cp.

    Beyond detachment (s > sin(theta_max)) the rule Cp* + (Cp,max - Cp*) clip((s^2 - s2)
    inv_den, 0, 1) (methods/detachment.py; Cp* = s2 = 0, inv_den = 1: Cp,max sin^2 theta),
    lit_detached 1.0.  Returns the detached count and the number of faces within 1e-9 of
    sin(theta_max) left attached and not counted (the numpy law decides them).  One
    vectorized loop: selects, no branch.
    """
    scale, half, e, m2m1, c4, c0, factor = k[0], k[1], k[2], k[3], k[4], k[5], k[7]
    cp_max, s_lo, s_hi = k[8], k[9], k[10]
    edge = hits = 0
    for j in range(n_lit):
        s = lit_s[j]
        attached = _attached_cp(min(s, s_hi), scale, half, e, m2m1, c4, c0, factor)
        beyond = s > s_hi
        edge += s >= s_lo and not beyond
        hits += beyond
        rule = cp_star + (cp_max - cp_star) * min(max((s * s - s2) * inv_den, 0.0), 1.0)
        lit_cp[j] = rule if beyond else attached
        lit_detached[j] = 1.0 if beyond else 0.0
    return hits, edge


@njit(error_model="numpy", fastmath={"reassoc", "nsz"})
def _masked_sum(values, mask):
    """Sum of `values` (n,) where `mask` (n,) is 1.0 (reassociated: vectorized)."""
    total = 0.0
    for j in range(values.shape[0]):
        total += values[j] * mask[j]
    return total


@njit(inline="always", error_model="numpy")
def gather_lit(srow, areas, lit_s, lit_face, lit_area, cp_row):
    """
    Gather the lit faces (sin theta > 0) of one condition; zero its Cp row; their count.

    Stores always and advances on a lit face (no branch): lit_s, lit_face, lit_area (n,)
    take sin theta, the face index and the area of the lit faces, in face order.
    """
    n_lit = 0
    for f in range(srow.shape[0]):
        s = srow[f]
        lit_s[n_lit] = s
        lit_face[n_lit] = f
        lit_area[n_lit] = areas[f]
        n_lit += s > 0.0
        cp_row[f] = 0.0
    return n_lit


@njit(error_model="numpy", fastmath={"contract"})  # a * b + c: one FMA
def cp_block(sin_theta, consts, areas, cp, count, area, edges):
    """
    Tangent-wedge Cp of a block, and the number and area of its detached faces per condition.

    sin_theta (c, f) unclipped, consts (c, N_CONSTANTS), areas (f,); out: cp (c, f) (0 in
    shadow), count (c,) int, area (c,) float, and edges (c,) int: the faces within 1e-9 of
    sin(theta_max), left attached and not counted (`tangent_wedge_block` decides them).  Per
    condition the lit faces are gathered first, so that the law runs on them only.
    """
    n_cond, n_face = sin_theta.shape
    lit_s = np.empty(n_face)
    lit_face = np.empty(n_face, dtype=np.int64)
    lit_area = np.empty(n_face)
    lit_cp = np.empty(n_face)
    lit_detached = np.empty(n_face)
    for c in range(n_cond):
        srow, cp_row = sin_theta[c], cp[c]
        n_lit = gather_lit(srow, areas, lit_s, lit_face, lit_area, cp_row)
        # beyond detachment Cp,max sin^2 theta (the rule of wedge_cp with Cp* = s2 = 0)
        hits, edge = wedge_cp(consts[c], 0.0, 0.0, 1.0, lit_s, n_lit, lit_cp, lit_detached)
        for j in range(n_lit):  # scatter
            cp_row[lit_face[j]] = lit_cp[j]
        count[c] = hits
        area[c] = _masked_sum(lit_area[:n_lit], lit_detached[:n_lit]) if hits else 0.0
        edges[c] = edge


def tangent_wedge_block(sin_theta: np.ndarray, consts: np.ndarray, areas: np.ndarray):
    """
    Cp (c, f), detached count (c,) and area (c,) of a block (`cp_block`, new outputs).

    Parameters
    ----------
    sin_theta : (c, f) float
        Sine of the local inclination, unclipped (shadow faces <= 0 carry Cp = 0).
    consts : (c, N_CONSTANTS) float
        `constants` of the block's conditions.
    areas : (f,) float
        Face areas, m^2.

    """
    n_cond, n_face = sin_theta.shape
    cp = np.empty((n_cond, n_face))
    count = np.empty(n_cond, dtype=np.int64)
    area = np.empty(n_cond)
    edges = np.empty(n_cond, dtype=np.int64)
    sin_theta = np.ascontiguousarray(sin_theta)
    areas = np.ascontiguousarray(areas)
    cp_block(sin_theta, consts, areas, cp, count, area, edges)
    if edges.any():  # the rare faces at theta_max: numpy's asin and theta_max, as the law
        rows, cols = np.nonzero((sin_theta >= consts[:, 9:10]) & (sin_theta <= consts[:, 10:11]))
        s = sin_theta[rows, cols]
        beyond = ~(np.arcsin(s) <= theta_max(consts[rows, 11], consts[0, 12])[0])
        rows, cols, s = rows[beyond], cols[beyond], s[beyond]
        cp[rows, cols] = consts[rows, 8] * np.square(s)
        count += np.bincount(rows, minlength=n_cond)
        area += np.bincount(rows, weights=areas[cols], minlength=n_cond)
    return cp, count, area


def _sums(*args):
    """The face sums of tangent-wedge (kernels/face_sums.py wedge_sums; imported on use)."""
    from hipex_ros.methods.kernels.face_sums import wedge_sums
    return wedge_sums(*args)


def warm() -> None:
    """Compile, or load from the disk cache, the kernels (a 2 x 3 block)."""
    consts = constants(np.array([5.0, 20.0]), 1.4)
    tangent_wedge_block(np.array([[-0.5, 0.3, 0.9], [0.1, 0.6, 1.0]]), consts, np.ones(3))
    from hipex_ros.methods.kernels.face_sums import warm_sums
    warm_sums(_sums, consts)


#: The compiled law of tangent-wedge (methods.kernels).
FUSED = FusedLaw(constants, tangent_wedge_block, warm, _sums)
