"""
Speed of offline bag processing (`hipex bag`): 100 k flight_state messages on an icosphere.

Writes a bag of N random valid flight_state messages (not timed), then times each phase of
hipex_ros.bag.process: reading and decoding the bag, checking and evaluating every message in
one batch, writing the output bag (6 N messages) and writing a table; prints messages per
second for each phase, for the whole job and for the bag handling alone (all but the physics).
Meshes: 10 000 faces (and 5 120, 20 480 unless --quick) of a unit-diameter icosphere.
Run: `.venv/bin/python benchmarks/bench_bag.py [--messages N] [--quick]`.
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

from hipex_ros.bag import process
from hipex_ros.bag.example import write_flight_state_bag
from hipex_ros.geometry import mesh_from_arrays

TARGET_MSG_PER_S = 50_000


def timed(function):
    """Return (result, wall seconds) of one call."""
    start = time.perf_counter()
    result = function()
    return result, time.perf_counter() - start


def flight_states(n, seed=1):
    """N valid random flight states: 20-60 km, 2-7 km/s, |alpha| < 20 deg, |beta| < 5 deg."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(20e3, 60e3, n), rng.uniform(2000.0, 7000.0, n),
                            np.radians(rng.uniform(-20.0, 20.0, n)),
                            np.radians(rng.uniform(-5.0, 5.0, n))])


def main():
    """Print the benchmark table."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--messages", type=int, default=100_000, help="flight_state messages")
    parser.add_argument("--method", default="modified-newtonian", help="inclination method")
    parser.add_argument("--quick", action="store_true", help="10 k messages, one mesh")
    args = parser.parse_args()
    n = 10_000 if args.quick else args.messages
    face_counts = (10_000,) if args.quick else (5_120, 10_000, 20_480)
    config = process.node_config(overrides={"method": args.method})
    print(f"{n} flight_state messages, method {args.method}; target "
          f">= {TARGET_MSG_PER_S} msg/s")
    print(f"{'storage':>8} {'faces':>6} {'read s':>7} {'eval s':>7} {'bag out s':>9} "
          f"{'parquet s':>9} {'csv s':>6} {'total msg/s':>11} {'eval msg/s':>10} "
          f"{'bag-only msg/s':>14}")
    with tempfile.TemporaryDirectory(prefix="hipex-bench-bag-") as tmp:
        tmp = Path(tmp)
        times_ns = 1_767_225_600 * 10 ** 9 + 10_000_000 * np.arange(n, dtype=np.int64)
        states = flight_states(n)
        for storage in ("mcap", "sqlite3"):
            bag = write_flight_state_bag(tmp / f"in-{storage}", times_ns, states, storage)
            for level in face_counts:
                tm = trimesh.creation.icosphere(subdivisions=5, radius=0.5)
                mesh = mesh_from_arrays(tm.vertices, tm.faces[:level], watertight=False,
                                        winding_consistent=True)
                process.process_inputs(process.read_bag_inputs(bag), config, mesh)  # warm-up
                inputs, t_read = timed(lambda: process.read_bag_inputs(bag))
                done, t_eval = timed(lambda: process.process_inputs(inputs, config, mesh))
                assert int(done.accepted.sum()) == n
                out = tmp / f"out-{storage}-{level}.{'mcap' if storage == 'mcap' else 'db3'}"
                _, t_bag = timed(lambda: process.write_output_bag(done, out))
                _, t_parquet = timed(lambda: process.write_output_table(
                    done, tmp / f"out-{level}.parquet"))
                _, t_csv = timed(lambda: process.write_output_table(done, tmp / "out.csv"))
                total = t_read + t_eval + t_bag
                print(f"{storage:>8} {mesh.n_faces:>6} {t_read:>7.2f} {t_eval:>7.2f} "
                      f"{t_bag:>9.2f} {t_parquet:>9.2f} {t_csv:>6.2f} {n / total:>11.0f} "
                      f"{n / t_eval:>10.0f} {n / (t_read + t_bag):>14.0f}")


if __name__ == "__main__":
    main()
