"""The compiled viscous kernel (hipex_ros.viscous.kernels) against the numpy path."""

import numpy as np
import pytest

from hipex_ros.freestream import flight_conditions
from hipex_ros.geometry import generators, load_mesh, mesh_from_arrays
from hipex_ros.geometry.bundled import bundled_mesh_path
from hipex_ros.integration import evaluate, Reference
from hipex_ros.integration.viscous_loads import VISCOUS_KEYS
from hipex_ros.viscous import compiled, loads, ViscousSettings
from hipex_ros.viscous.wall_temperature import radiative_equilibrium

pytest.importorskip("numba")

SETTINGS = [ViscousSettings(), ViscousSettings(heating="fay-riddell", transition_reynolds=1e6),
            ViscousSettings(wall_temperature_k=900.0, nose_radius_m=0.3),
            ViscousSettings(emissivity=0.5, prandtl=0.72, transition_reynolds=2e4)]


def _conditions(seed, n):
    rng = np.random.default_rng(seed)
    return flight_conditions(rng.uniform(15e3, 80e3, n), velocity_mps=rng.uniform(900, 7800, n),
                             alpha_rad=np.radians(rng.uniform(-30, 40, n)),
                             beta_rad=np.radians(rng.uniform(-15, 15, n)))


@pytest.fixture(scope="module")
def meshes():
    apollo = generators.apollo_cm()
    return [load_mesh(bundled_mesh_path()), mesh_from_arrays(apollo.vertices, apollo.faces)]


def _assert_agree(numpy_result, kernel_result):
    for key in VISCOUS_KEYS[8:]:   # heating: relative
        np.testing.assert_allclose(kernel_result[key], numpy_result[key], rtol=1e-12, atol=0.0)
    # friction coefficients: relative to the largest of the condition's (a symmetric body's
    # CY is zero to rounding)
    friction = np.stack([numpy_result[k] for k in VISCOUS_KEYS[:8]], axis=1)
    other = np.stack([kernel_result[k] for k in VISCOUS_KEYS[:8]], axis=1)
    scale = np.abs(friction).max(axis=1, keepdims=True)
    assert np.all(np.abs(other - friction) <= 1e-12 * scale)
    # the coefficients with friction (the compiled assembly sums them: compiled_assembly)
    keys = ("CX", "CY", "CZ", "CD", "CYw", "CL", "Cl", "Cm", "Cn")
    total = np.stack([numpy_result[k] for k in keys], axis=1)
    other = np.stack([kernel_result[k] for k in keys], axis=1)
    scale = np.abs(total).max(axis=1, keepdims=True)
    assert np.all(np.abs(other - total) <= 1e-12 * scale)


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("which", range(len(SETTINGS)))
def test_kernel_agrees_with_numpy_on_random_conditions(meshes, seed, which):
    conditions = _conditions(seed, 12 if seed == 1 else 4)
    reference = Reference(1.0, 1.0, np.array([0.3, 0.0, 0.1]))
    for mesh in meshes if seed == 1 else meshes[:1]:
        results = [evaluate(mesh, conditions, "tangent-wedge", reference,
                            viscous=SETTINGS[which], compiled=flag) for flag in (False, True)]
        _assert_agree(*results)


def test_kernel_is_chosen_by_the_call(monkeypatch):
    visc = ViscousSettings()
    assert compiled.kernel_module(visc, 10, False) is None
    assert compiled.kernel_module(visc, 10, None) is None
    assert compiled.kernel_module(visc, compiled.LOAD_ELEMENTS, None) is not None
    assert compiled.kernel_module(visc, 10, True) is not None
    assert compiled.kernel_module(ViscousSettings(gas="equilibrium-air"), 10, True) is None
    monkeypatch.setenv("HIPEX_NUMBA", "0")
    assert compiled.kernel_module(visc, 10, True) is None


def test_one_stagnation_pass_of_a_wall_independent_conductance_is_the_four():
    # Sutton-Graves in a perfect gas: H_s = q_s / T_0, so the four passes of the stagnation
    # wall repeat the first; the shortcut gives the same bits.
    t0 = np.array([2000.0, 9000.0, 21000.0])
    h_s = np.array([50.0, 400.0, 900.0])
    wall = 0.5 * t0
    for _ in range(loads.STAGNATION_PASSES):
        wall = radiative_equilibrium(h_s, t0, 0.85)
    got = loads._stagnation_point(ViscousSettings(), t0, lambda w: h_s)
    assert np.array_equal(got[0], wall)
    assert np.array_equal(got[1], h_s * (t0 - wall))


@pytest.mark.parametrize("offset", [-1e-12, 0.0, 1e-12, -1e-6, 1e-6])
def test_kernel_decides_detachment_at_theta_max_as_numpy(offset):
    # A box whose lower face meets the flow at theta_max (NACA 1135 eq. 168) give or take
    # `offset`: within 1e-9 of sin(theta_max) the kernel hands the decision to math.asin, so
    # the face's edge state (weak shock or modified Newtonian) is numpy's.
    from hipex_ros.gasdynamics import theta_max
    import trimesh
    box = trimesh.creation.box(extents=(2.0, 1.0, 0.2))
    mesh = mesh_from_arrays(box.vertices, box.faces)
    mach = np.array([6.0, 12.0, 25.0])
    alpha = theta_max(mach)[0] + offset
    conditions = flight_conditions(np.full(3, 30e3), mach=mach, alpha_rad=alpha)
    reference = Reference(2.0, 2.0)
    # Within 1e-6 of theta_max the weak root W = S + sqrt(S^2 - 4P) has S^2 - 4P -> 0: any
    # formulation carries (rounding)/sqrt(theta_max - theta) there, 1e-10 at 1e-12 rad; the
    # attached and detached edge states differ by about 25 % of CD_viscous.
    rtol = 1e-12 if abs(offset) > 1e-7 else 1e-7
    for settings in SETTINGS[:3]:
        results = [evaluate(mesh, conditions, "tangent-wedge", reference, viscous=settings,
                            compiled=flag) for flag in (False, True)]
        # a coefficient's error is relative to the largest one (a moment that nearly cancels,
        # Cm_viscous 1/300 of CD_viscous, carries the rounding of its larger terms)
        scale = max(np.abs(results[0][key]).max() for key in VISCOUS_KEYS[:8])
        for key in VISCOUS_KEYS:
            np.testing.assert_allclose(results[1][key], results[0][key], rtol=rtol,
                                       atol=(rtol * scale if key in VISCOUS_KEYS[:8] else
                                             1e-12 * np.abs(np.nan_to_num(results[0][key])).max()))
        if offset != 0.0:  # (at theta_max itself the pressure driver's flag may be either:
            # its faces are within methods/kernels/driver.py DETACHMENT_EPS of the threshold)
            np.testing.assert_array_equal(results[0]["detached_faces"],
                                          results[1]["detached_faces"])


def test_kernel_agrees_on_laminar_turbulent_and_mixed_blocks(meshes):
    # Transition Reynolds numbers that make every face laminar, every face turbulent, and a
    # mixture; Apollo's heat shield is all nose region, the bundled vehicle's nose small.
    conditions = _conditions(7, 6)
    reference = Reference(1.0, 1.0)
    for transition in (1e30, 1.0, 3e5):
        settings = ViscousSettings(transition_reynolds=transition)
        for mesh in meshes:
            results = [evaluate(mesh, conditions, "tangent-wedge", reference, viscous=settings,
                                compiled=flag) for flag in (False, True)]
            _assert_agree(*results)


@pytest.mark.parametrize("given", [None, 0.3])
def test_compiled_vehicle_geometry_is_the_numpy_one(meshes, given):
    # stagnation_kernel.condition_table forms the leading point, body length, stagnation face
    # and nose sphere of loads.condition_geometry (the reference) and the stagnation heat flux
    # of loads.prepare; a stagnation face whose sphere is not fitted yet is answered back.
    from hipex_ros.frames import wind_to_body
    from hipex_ros.viscous import geometry, stagnation_kernel
    conditions = _conditions(11, 16)
    direction = np.ascontiguousarray(
        wind_to_body(conditions.alpha_rad, conditions.beta_rad)[:, :, 0])
    settings = ViscousSettings(nose_radius_m=given)
    compiled.kernel_module(settings, 0, True)           # (loads the kernels)
    for source in meshes:
        mesh = mesh_from_arrays(source.vertices, source.faces)   # (its caches empty)
        n = len(conditions)
        face = compiled._MODULE[0]
        table = np.empty((n, face.N_CONDITION))
        q_s, reported, stag = np.empty(n), np.empty(n), np.empty(n, dtype=np.int64)
        arguments = (conditions.rows(), direction,
                     np.ascontiguousarray(geometry.hull_of(mesh).T),
                     np.ascontiguousarray(mesh.normals.T), geometry.nose_cache(mesh),
                     np.nan if given is None else given, geometry.largest_extent(mesh),
                     compiled._scalars(settings, 1.4)[0], table, q_s, reported, stag)
        assert stagnation_kernel.condition_table(*arguments) == stagnation_kernel.UNKNOWN_NOSE
        geo = loads.condition_geometry(mesh, direction, settings)   # (fits the spheres)
        assert stagnation_kernel.condition_table(*arguments) == 0
        _, numpy_q_s = loads.prepare(mesh, conditions, direction, settings, 1.4, geo)
        size = np.abs(mesh.vertices).max()
        np.testing.assert_allclose(table[:, face.LEAD], geo.lead, rtol=0.0, atol=1e-14 * size)
        np.testing.assert_allclose(table[:, face.LENGTH], geo.length, rtol=0.0,
                                   atol=1e-14 * size)
        # (the same face's sphere: its cached numbers; NaN where it is not a blunt nose)
        np.testing.assert_allclose(reported, geo.nose_radius_m, rtol=1e-12, equal_nan=True)
        np.testing.assert_allclose(table[:, face.CAP_R], geo.cap_radius, rtol=1e-12,
                                   equal_nan=True)
        np.testing.assert_allclose(table[:, [face.CAP_X, face.CAP_Y, face.CAP_Z]],
                                   geo.cap_centre, rtol=0.0, atol=1e-12 * size, equal_nan=True)
        np.testing.assert_allclose(q_s, numpy_q_s, rtol=1e-12, atol=0.0)
