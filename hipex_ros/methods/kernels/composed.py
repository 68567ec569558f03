"""
Compiled pressure models: an impact method, its detachment rule and a shadow law.

One pass per condition over a block of faces, as kernels/tangent_wedge.py: the lit faces
(sin theta > 0) are gathered and take the impact law, the leeward ones (sin theta < 0) the
shadow law, faces at sin theta = 0 Cp = 0.  The numpy definitions (methods/compose.py over
methods/tangent_wedge.py, tangent_cone.py, detachment.py, shadow.py) are what this computes:

- impact: the tangent-wedge weak shock (kernels/tangent_wedge.py `wedge_cp`), the
  tangent-cone table (kernels/tangent_cone.py `cone_cp`) or Cp = k sin^2 theta (newtonian,
  modified-newtonian: the registered k, no detachment);
- beyond detachment, either rule as one expression: Cp* + (Cp,max - Cp*) clip((sin^2 theta -
  s2) / (1 - s2), 0, 1), which with Cp* = s2 = 0 is the modified Newtonian Cp,max sin^2
  theta (`newtonian`) and with the method's Cp*, s2 = sin^2 theta* is `blend`
  (methods/detachment.py; Cp* and theta* per condition by the numpy functions);
- shadow: a per-condition constant (vacuum, high-mach-base: the registered numpy law's
  value) or the Prandtl-Meyer expansion (kernels/prandtl_meyer.py), whose floored faces are
  counted.

Faces within 1e-9 of sin(theta*) and within 1e-12 of nu_max are left to the numpy law, so
that the detached and floored counts are the numpy path's (test/test_fused_laws.py).  The
laws are named "impact/shadow/rule" in FUSED (registry.Method.fused "...composed:name").
"""

from functools import partial

import numpy as np

from hipex_ros.gasdynamics.normal_shock import check_mach_gamma
from hipex_ros.methods.detachment import RULES, wedge_limit
from hipex_ros.methods.kernels import FusedLaw, njit
from hipex_ros.methods.kernels.distinct import njit_distinct
from hipex_ros.methods.kernels import prandtl_meyer as pm
from hipex_ros.methods.kernels import tangent_cone as cone
from hipex_ros.methods.kernels import tangent_wedge as wedge
from hipex_ros.methods.registry import get_method
from hipex_ros.methods.shadow import get_shadow, prandtl_meyer_shadow, SHADOWS

WEDGE, CONE, SIN2 = 0, 1, 2
ZERO, CONSTANT, EXPANSION = 0, 1, 2
#: Columns: the impact's 13 (wedge: kernels/tangent_wedge.constants; cone: kernels/
#: tangent_cone.constants, Cp,max, the sine band, M and gamma in the same places), the rule's
#: Cp*, s2, 1 / (1 - s2), the constant shadow Cp, the Prandtl-Meyer constants.
RULE, SHADOW = 13, 16
N_CONSTANTS = SHADOW + 1 + pm.N_CONSTANTS
_IMPACTS = {"tangent-wedge": WEDGE, "tangent-cone": CONE, "newtonian": SIN2,
            "modified-newtonian": SIN2}


@njit(inline="always", error_model="numpy")
def lit_law(k, impact, table, lit_s, n_lit, lit_cp, lit_detached):
    """
    Impact Cp of the n_lit lit faces lit_s of one condition (constants k) into lit_cp.

    lit_detached (n,): 1.0 where detached.  Returns the detached count and the number of
    faces within 1e-9 of sin(theta*) left attached and not counted (the numpy law decides).
    """
    cp_max, s_lo, s_hi = k[8], k[9], k[10]
    cp_star, s2, inv_den = k[RULE], k[RULE + 1], k[RULE + 2]
    edge = hits = 0
    if impact == WEDGE:
        hits, edge = wedge.wedge_cp(k, cp_star, s2, inv_den, lit_s, n_lit, lit_cp,
                                    lit_detached)
    elif impact == SIN2:  # Cp = k sin^2 theta, k in the Cp,max column; no detachment
        for j in range(n_lit):
            s = lit_s[j]
            lit_cp[j] = cp_max * (s * s)
            lit_detached[j] = 0.0
    else:
        cone.cone_cp(lit_s, n_lit, k, table, lit_cp, lit_detached)  # (set below)
        for j in range(n_lit):
            s = lit_s[j]
            beyond = s > s_hi
            edge += s >= s_lo and not beyond
            hits += beyond
            rule = cp_star + (cp_max - cp_star) * min(max((s * s - s2) * inv_den, 0.0), 1.0)
            lit_cp[j] = rule if beyond else lit_cp[j]
            lit_detached[j] = 1.0 if beyond else 0.0
    return hits, edge


@njit(inline="always", error_model="numpy")
def dark_law(k, kind, pm_table, dark_s, n_dark, dark_cp, work_a, work_b, work_i):
    """
    Shadow Cp of the n_dark leeward faces dark_s (kind CONSTANT or EXPANSION) into dark_cp.

    work_a, work_b (n,) float, work_i (n,) int: workspace.  Returns the floored count and
    the number of faces within 1e-12 of nu_max (the numpy law decides them).
    """
    if kind == CONSTANT:
        value = k[SHADOW]
        for j in range(n_dark):
            dark_cp[j] = value
    elif kind == EXPANSION:
        return pm.shadow_cp(dark_s, n_dark, k[SHADOW + 1:], pm_table, k[12], dark_cp,
                            work_a, work_b, work_i)
    return 0, 0


@njit_distinct(error_model="numpy", fastmath={"contract"})  # a * b + c: one FMA
def block_kernel(sin_theta, consts, areas, impact, kind, table, pm_table, cp, count, area,
                 edges, floored, nu_edges, lit_s, lit_face, lit_area, lit_cp, lit_detached,
                 dark_s, dark_face, dark_cp):
    """
    Cp (c, f) of a block and per condition the detached count and area, floored count.

    sin_theta (c, f) unclipped, consts (c, N_CONSTANTS), areas (f,); impact WEDGE, CONE or
    SIN2 (table: the flat cone table), kind ZERO, CONSTANT or EXPANSION (pm_table: the start
    table).  edges, nu_edges (c,): faces left to the numpy law (module docstring).  The
    workspace lit_* and dark_* (f,) is passed in, distinct arrays (kernels/distinct.py).
    """
    n_cond, n_face = sin_theta.shape
    for c in range(n_cond):
        k = consts[c]
        srow, cp_row = sin_theta[c], cp[c]
        n_lit = n_dark = 0
        if kind == ZERO:
            n_lit = wedge.gather_lit(srow, areas, lit_s, lit_face, lit_area, cp_row)
        else:
            for f in range(n_face):  # gather (store always, advance if lit / leeward)
                s = srow[f]
                lit_s[n_lit] = s
                lit_face[n_lit] = f
                lit_area[n_lit] = areas[f]
                n_lit += s > 0.0
                dark_s[n_dark] = s
                dark_face[n_dark] = f
                n_dark += s < 0.0
                cp_row[f] = 0.0
        hits, edges[c] = lit_law(k, impact, table, lit_s, n_lit, lit_cp, lit_detached)
        for j in range(n_lit):  # scatter
            cp_row[lit_face[j]] = lit_cp[j]
        count[c] = hits
        area[c] = wedge._masked_sum(lit_area[:n_lit], lit_detached[:n_lit]) if hits else 0.0
        # (lit_cp, lit_area, lit_face are free again: the workspace of the expansion)
        floored[c], nu_edges[c] = dark_law(k, kind, pm_table, dark_s, n_dark, dark_cp, lit_cp,
                                           lit_area, lit_face)
        for j in range(n_dark):
            cp_row[dark_face[j]] = dark_cp[j]


def constants(impact: str, shadow: str, rule: str, mach: np.ndarray, gamma: float) -> np.ndarray:
    """
    Per-condition constants, (C, N_CONSTANTS), of the model (module docstring, RULE, SHADOW).

    Parameters
    ----------
    impact, shadow, rule : str
        The model (a key of FUSED, split).
    mach : (C,) float
        Mach numbers, >= 1.
    gamma : float
        Ratio of specific heats, > 1.

    """
    m, g = check_mach_gamma(np.asarray(mach, dtype=np.float64).reshape(-1), gamma)
    g = float(g)
    out = np.zeros((m.shape[0], N_CONSTANTS))
    if _IMPACTS[impact] == SIN2:  # the registered k(M, gamma); no detachment band
        out[:, 8] = get_method(impact).sin2_coefficient(m, g)
        out[:, 9:11] = np.inf
        out[:, 11], out[:, 12] = m, g
        limit = None
    elif impact == "tangent-wedge":
        out[:, :wedge.N_CONSTANTS] = wedge.constants(m, g)
        limit = wedge_limit
    else:
        out[:, :cone.N_CONSTANTS] = cone.constants(m, g)
        limit = partial(_cone_limit, out)
    out[:, RULE + 2] = 1.0
    if rule == "blend" and limit is not None:
        cp_star, sin_star = limit(m, g)
        s2 = np.square(sin_star)
        out[:, RULE], out[:, RULE + 1] = cp_star, s2
        out[:, RULE + 2] = 1.0 / np.maximum(1.0 - s2, 1e-300)
    if shadow == "prandtl-meyer":
        out[:, SHADOW + 1:] = pm.constants(m, g)
    elif shadow != "zero":
        out[:, SHADOW] = get_shadow(shadow).cp(np.full(m.shape, -1.0), m, g)[0]
    return out


def impact_code(impact: str) -> int:
    """The kernel's code of an impact method: WEDGE, CONE or SIN2."""
    return _IMPACTS[impact]


def shadow_kind(shadow: str) -> int:
    """The kernel's code of a shadow law: ZERO, CONSTANT or EXPANSION."""
    return EXPANSION if shadow == "prandtl-meyer" else ZERO if shadow == "zero" else CONSTANT


def _cone_limit(consts, mach, gamma):
    """
    tangent_cone.cone_limit from the cone constants: Cp* and sin(theta*) at theta_c,max.

    There phi = 1: the last column of the table, between rows i and i + 1 by w (to rounding).
    """
    flat = cone.flat_table(gamma)
    n_s = int(consts[0, 4])
    at = consts[:, 0].astype(np.int64) + (n_s - 1)
    low = flat[at]
    return (flat[at + n_s] - low) * consts[:, 1] + low, np.sin(1.0 / consts[:, 2])


def _numpy_law(impact):
    """The numpy cp of the impact method (registry)."""
    return get_method(impact).cp


def block(impact: str, shadow: str, rule: str, sin_theta: np.ndarray, consts: np.ndarray,
          areas: np.ndarray):
    """
    Cp (c, f), detached count (c,) and area (c,), floored count (c,) of a block.

    Parameters
    ----------
    impact, shadow, rule : str
        The model.
    sin_theta : (c, f) float
        Sine of the local inclination, unclipped.
    consts : (c, N_CONSTANTS) float
        `constants` of the block's conditions.
    areas : (f,) float
        Face areas, m^2.

    """
    n_cond, n_face = sin_theta.shape
    gamma = float(consts[0, 12])
    cp = np.empty((n_cond, n_face))
    count = np.empty(n_cond, dtype=np.int64)
    floored = np.empty(n_cond, dtype=np.int64)
    area = np.empty(n_cond)
    edges = np.empty(n_cond, dtype=np.int64)
    nu_edges = np.empty(n_cond, dtype=np.int64)
    sin_theta = np.ascontiguousarray(sin_theta)
    areas = np.ascontiguousarray(areas)
    kind = shadow_kind(shadow)
    table = cone.flat_table(gamma) if impact == "tangent-cone" else cone.NO_TABLE
    pm_table = pm.start_table(gamma) if kind == EXPANSION else cone.NO_TABLE
    work = [np.empty(n_face) for _ in range(6)]
    block_kernel(sin_theta, consts, areas, impact_code(impact), kind, table, pm_table, cp, count,
                 area, edges, floored, nu_edges, work[0], np.empty(n_face, dtype=np.int64),
                 *work[1:5], np.empty(n_face, dtype=np.int64), work[5])
    mach = consts[:, 11]
    if edges.any():  # faces at the detachment angle: the numpy law decides
        rows, cols = np.nonzero((sin_theta >= consts[:, 9:10]) & (sin_theta <= consts[:, 10:11]))
        value, detached = _numpy_law(impact)(sin_theta[None, rows, cols], mach[None, rows],
                                             gamma, detached_rule=rule)
        cp[rows, cols] = value[0]
        rows, cols = rows[detached[0]], cols[detached[0]]
        count += np.bincount(rows, minlength=n_cond)
        area += np.bincount(rows, weights=areas[cols], minlength=n_cond)
    if nu_edges.any():  # faces at the vacuum limit: the numpy law decides
        rows, cols = np.nonzero((sin_theta < 0.0) & (nu_edges > 0)[:, None])
        near = pm.edge_nu(sin_theta[rows, cols], consts[rows, SHADOW + 2], gamma)
        rows, cols = rows[near], cols[near]
        value, flag = prandtl_meyer_shadow(sin_theta[rows, cols], mach[rows], gamma)
        cp[rows, cols] = value
        floored += np.bincount(rows[flag], minlength=n_cond)
    return cp, count, area, floored


def _sums(impact, shadow, *args):
    """The face sums of a model (kernels/face_sums.py sums; imported on use)."""
    from hipex_ros.methods.kernels.face_sums import sums
    return sums(impact, shadow, *args)


def _warm(impact, shadow, rule):
    """Compile, or load from the disk cache, the kernels (a 2 x 4 block)."""
    law = FUSED[f"{impact}/{shadow}/{rule}"]
    consts = law.constants(np.array([5.0, 20.0]), 1.4)
    law.block(np.array([[-0.5, 0.3, 0.9, 0.0], [0.1, -0.6, 1.0, -1.0]]), consts, np.ones(4))
    from hipex_ros.methods.kernels.face_sums import warm_sums
    warm_sums(law.sums, consts)


def _fused(impact, shadow, rule):
    """The FusedLaw of a model."""
    return FusedLaw(partial(constants, impact, shadow, rule), partial(block, impact, shadow, rule),
                    partial(_warm, impact, shadow, rule), partial(_sums, impact, shadow))


#: The compiled models, by "impact/shadow/rule": every pressure model that is not a
#: registered law (tangent-wedge has its own kernels/tangent_wedge.py; a Cp = k sin^2 law with
#: the zero shadow its direction cones, and no detachment rule), and tangent-cone.
FUSED = {f"{impact}/{shadow}/{rule}": _fused(impact, shadow, rule)
         for impact in _IMPACTS for shadow in SHADOWS for rule in RULES
         if (impact, shadow, rule) != ("tangent-wedge", "zero", "newtonian")
         and not (_IMPACTS[impact] == SIN2 and shadow == "zero")}
