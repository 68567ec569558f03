"""
The compiled Prandtl-Meyer shadow's set-aside of surely floored faces by sin(theta).

kernels/prandtl_meyer.py shadow_cp floors, without their arcsine, the leeward faces with
|sin theta| >= sin(nu_max - nu1 + MARGIN nu_max); the others get theta and the numpy law's
test nu1 + theta >= nu_max.  Faces on either side of that threshold and of the vacuum turn
itself must get the numpy law's floored flags and Cp (methods/shadow.py
prandtl_meyer_shadow, the definition, checked in test_shadow.py).
"""

import numpy as np
import pytest

from hipex_ros.gasdynamics.prandtl_meyer import nu_max, prandtl_meyer_nu
from hipex_ros.methods.compose import pressure_law

pytest.importorskip("numba")
from hipex_ros.methods.kernels import composed  # noqa: E402  (needs numba)
from hipex_ros.methods.kernels import prandtl_meyer as pm  # noqa: E402

MODEL = "newtonian/prandtl-meyer/newtonian"


@pytest.fixture(autouse=True)
def _kernel_allowed(monkeypatch):
    """Let the tests choose the path, whatever HIPEX_NUMBA the run was started with."""
    monkeypatch.delenv("HIPEX_NUMBA", raising=False)


@pytest.mark.parametrize("gamma", (1.1, 1.4, 1.67))
def test_faces_about_the_set_aside_threshold_get_the_numpy_flags(gamma):
    """Turns within 1e-16..1e-6 of nu_max - nu1 and of the threshold: numpy's counts and Cp."""
    mach = np.array([1.5, 3.0, 5.0, 8.0, 12.0, 25.0, 60.0])
    top = float(nu_max(gamma))
    gap = top - prandtl_meyer_nu(mach, gamma)[:, None]
    offset = np.geomspace(1e-16, 1e-6, 40)
    relative = np.concatenate([-offset, [0.0], offset])[None, :]
    turns = np.concatenate([gap * (1.0 + relative),  # about the vacuum turn
                            gap + pm.MARGIN * top + gap * relative], axis=1)  # the threshold
    sin_theta = -np.sin(np.minimum(turns, 0.5 * np.pi))
    fused = composed.FUSED[MODEL]
    cp, _, _, floored = fused.block(sin_theta, fused.constants(mach, gamma),
                                    np.ones(sin_theta.shape[1]))
    ref, _, ref_floored = pressure_law(*MODEL.split("/")).cp(sin_theta, mach[:, None], gamma)
    np.testing.assert_array_equal(floored, ref_floored.sum(axis=1))
    assert ref_floored[:, turns[0] > gap[0]].any() and (~ref_floored).any()
    factor = 2.0 / (gamma * mach[:, None] ** 2)
    np.testing.assert_allclose(cp / factor + 1.0, ref / factor + 1.0, rtol=1e-6, atol=1e-12)
    np.testing.assert_array_equal(cp[ref_floored], ref[ref_floored])


@pytest.mark.parametrize("gamma", (1.1, 1.4, 1.67))
def test_shadow_cp_counts_equal_the_arcsine_test(gamma):
    """Random leeward faces: shadow_cp's floored and edge counts are nu1 + asin|s| >= nu_max's."""
    rng = np.random.default_rng(int(gamma * 100))
    table = pm.start_table(gamma)
    top = float(nu_max(gamma))
    for m in rng.uniform(1.01, 40.0, 30):
        s = -rng.uniform(0.0, 1.0, 2000)
        k = pm.constants(np.array([m]), gamma)[0]
        out, work_a, work_b = np.empty(s.size), np.empty(s.size), np.empty(s.size)
        n_floored, n_edge = pm.shadow_cp(s, s.size, k, table, gamma, out, work_a, work_b,
                                         np.empty(s.size, dtype=np.int64))
        nu2 = k[1] + np.arcsin(-s)
        near = np.abs(nu2 - top) <= 1e-10 * top  # far wider than EDGE: none here
        assert not near.any() and n_edge == 0
        assert n_floored == np.count_nonzero(nu2 >= top)
        np.testing.assert_array_equal(out[nu2 >= top], -k[3])
