"""
Cost of skin friction and heating next to the pressure loads (hipex_ros.viscous).

Prints, per mesh and number of conditions, the best wall time and the best process CPU time
(all threads; less affected by other load) of `evaluate` with tangent-wedge alone and with
ViscousSettings() (friction, heating, radiative-equilibrium wall), the two called in turn,
and the ratio extra / tangent-wedge of each (the targets, compiled: one condition on the
bundled vehicle adds at most the tangent-wedge evaluation + 20 us, on Apollo's 16 k faces at
most 4 times it; batches at most 100 ns per face and condition), for `compiled` None (numpy
below the kernels' load sizes: `hipex
point`, `sweep`) and True (the compiled kernels: a configured model, the node and `hipex
bag`; hipex_ros.viscous.compiled).  Conditions: the 60 kPa corridor of the HipeX paper at
alpha 0-10 deg.
Run: python benchmarks/bench_viscous.py [--repeat N] (20 N calls of one condition).
"""

import argparse

import numpy as np

from bench_gasdynamics import _best_time  # the benchmarks' timer (this folder)
from hipex_ros.freestream import flight_conditions
from hipex_ros.geometry import generators, load_mesh, mesh_from_arrays
from hipex_ros.geometry.bundled import bundled_mesh_path
from hipex_ros.integration import evaluate, Reference
from hipex_ros.viscous import ViscousSettings


def corridor(n):
    """N conditions near q = 60 kPa, 2-7 km/s, alpha 0-10 deg."""
    velocity = np.linspace(2000.0, 7000.0, n)
    altitude = np.clip(7000.0 * np.log(0.5 * 1.225 * velocity ** 2 / 60000.0), 0.0, 80000.0)
    return flight_conditions(altitude, velocity_mps=velocity,
                             alpha_rad=np.radians(np.linspace(0.0, 10.0, n)))


def best(functions, repeat):
    """
    Smallest wall and process CPU time of `repeat` calls of each function, s, called in turn.

    One call of each in each round, so that a slow phase of the shared machine (seconds
    long) weighs on both sides of a ratio alike.
    """
    for func in functions:
        func()
    times = [[np.inf, np.inf] for _ in functions]
    for _ in range(repeat):
        for func, kept in zip(functions, times):
            wall, cpu = _best_time(func, (), 1)
            kept[0], kept[1] = min(kept[0], wall), min(kept[1], cpu)
    return times


def main():
    """Print the timings."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=10, help="calls per case (best is kept)")
    args = parser.parse_args()
    apollo = generators.apollo_cm()
    meshes = {"bundled vehicle": load_mesh(bundled_mesh_path()),
              "apollo-cm": mesh_from_arrays(apollo.vertices, apollo.faces)}
    visc = ViscousSettings()
    print(f"{'mesh':<18}{'faces':>7}{'conds':>7}{'compiled':>9}{'tw ms':>9}{'tw+visc':>9}"
          f"{'extra/tw':>9}{'tw cpu':>9}{'tw+visc':>9}{'extra/tw':>9}")
    for name, mesh in meshes.items():
        reference = Reference(0.5 if name.startswith("bundled") else 12.0, 1.0)
        for n in (1, 10, 100):
            conditions = corridor(n)
            repeat = args.repeat * (20 if n == 1 else 1)  # (one condition: tens of us a call)
            for compiled in (None, True):
                inviscid, viscous = best((
                    lambda: evaluate(mesh, conditions, "tangent-wedge", reference,
                                     compiled=compiled),
                    lambda: evaluate(mesh, conditions, "tangent-wedge", reference,
                                     viscous=visc, compiled=compiled)), repeat)
                cells = "".join(f"{a * 1e3:>9.3f}{b * 1e3:>9.3f}{(b - a) / a:>9.2f}"
                                for a, b in zip(inviscid, viscous))
                print(f"{name:<18}{mesh.n_faces:>7}{n:>7}{str(compiled):>9}{cells}")


if __name__ == "__main__":
    main()
