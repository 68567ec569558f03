"""
Speed of the oblique-shock solvers on the array shapes of the tangent-wedge method.

Prints ns per element (best wall time, and best process CPU time, which is less affected by
other load on the machine) of `weak_shock_angle` and `oblique_pressure_ratio` for 1e6 and 1e7
elements: Mach numbers (C, 1) broadcast against local inclinations theta (C, F), a quarter of
the faces in shadow (theta < 0) and a few percent detached, as on a blunt vehicle.
Run: python benchmarks/bench_gasdynamics.py [--repeat N]
"""

import argparse
import time

import numpy as np

from hipex_ros.gasdynamics import oblique_pressure_ratio, theta_max, weak_shock_angle


def _inputs(n_elements, n_conditions, rng):
    """Mach (C, 1) in [2, 30] and theta (C, F) with shadow, attached and detached faces."""
    faces = n_elements // n_conditions
    mach = rng.uniform(2.0, 30.0, (n_conditions, 1))
    t_max, _ = theta_max(mach)
    fraction = rng.uniform(-0.3, 1.05, (n_conditions, faces))
    return mach, fraction * t_max


def _best_time(func, args, repeat):
    """Smallest wall time and smallest process CPU time of `repeat` calls, s."""
    wall = cpu = np.inf
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        func(*args)
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    return wall, cpu


def main():
    """Print the timings."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="calls per case (best is kept)")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    print(f"{'function':<24}{'elements':>10}{'shape':>16}{'ns/element':>12}{'cpu ns/el':>12}")
    for n_elements, n_conditions in ((10**6, 10), (10**7, 10)):
        mach, theta = _inputs(n_elements, n_conditions, rng)
        for func in (weak_shock_angle, oblique_pressure_ratio):
            wall, cpu = _best_time(func, (mach, theta), args.repeat)
            print(f"{func.__name__:<24}{theta.size:>10.0e}{str(theta.shape):>16}"
                  f"{wall / theta.size * 1e9:>12.1f}{cpu / theta.size * 1e9:>12.1f}")


if __name__ == "__main__":
    main()
