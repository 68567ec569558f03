"""
Benchmark of run_batch: 1000 trajectory points x 21 alpha on a ~10 k-face mesh, per method.

Usage: python benchmarks/bench_batch.py [--points 1000] [--alphas 21] [--faces 10000]
[--bundled] [--tables]. Prints one table row per method (target: < 10 s each) and, with
--tables, the time to write the result as CSV, Parquet and XLSX.
"""

import argparse
import os
import tempfile
import time

import numpy as np
import trimesh

from hipex_ros.geometry import mesh_from_arrays
from hipex_ros.integration import Reference
from hipex_ros.methods import METHODS
from hipex_ros.output.tables import write_table
from hipex_ros.trajectory import generate_trajectory, run_batch


def benchmark_mesh(faces, bundled=False):
    """Return a closed mesh of about `faces` faces: uv-sphere ellipsoid or bundled vehicle."""
    if bundled:
        from hipex_ros.geometry import load_mesh
        from hipex_ros.geometry.bundled import bundled_mesh_path
        mesh = load_mesh(bundled_mesh_path())
        vertices, tri = mesh.vertices, mesh.faces
        while len(tri) < faces:
            vertices, tri = trimesh.remesh.subdivide(vertices, tri)
        return mesh_from_arrays(vertices, tri, name="bundled vehicle, subdivided")
    count = max(8, int(round(np.sqrt(faces / 4.0))))  # a uv-sphere has about 4 count^2 faces
    sphere = trimesh.creation.uv_sphere(radius=1.0, count=[count, count])
    vertices = sphere.vertices * np.array([2.0, 0.6, 0.5])
    return mesh_from_arrays(vertices, sphere.faces, name="ellipsoid")


def main():
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000)
    parser.add_argument("--alphas", type=int, default=21)
    parser.add_argument("--faces", type=int, default=10000)
    parser.add_argument("--bundled", action="store_true", help="subdivide the bundled vehicle")
    parser.add_argument("--tables", action="store_true", help="also time the table writers")
    args = parser.parse_args()

    mesh = benchmark_mesh(args.faces, args.bundled)
    trajectory = generate_trajectory("constant-q", 5.0e4, 25e3, 60e3, args.points)
    alpha = np.linspace(-10.0, 30.0, args.alphas)
    reference = Reference(area_m2=1.0, length_m=2.0)
    conditions = args.points * args.alphas
    print(f"mesh: {mesh.name}, {mesh.n_faces} faces; {args.points} trajectory points x "
          f"{args.alphas} alpha = {conditions} conditions; {os.cpu_count()} CPUs")
    print(f"{'method':22s} {'time s':>8s} {'cond/s':>10s} {'face*cond/s':>12s}")
    frame = None
    for method in sorted(METHODS):
        run_batch(mesh, trajectory.iloc[:2], method, reference, alpha_deg=alpha[:2],
                  progress=False)  # warm-up
        start = time.perf_counter()
        frame = run_batch(mesh, trajectory, method, reference, alpha_deg=alpha, progress=False)
        elapsed = time.perf_counter() - start
        assert len(frame) == conditions
        print(f"{method:22s} {elapsed:8.2f} {conditions / elapsed:10.0f} "
              f"{conditions * mesh.n_faces / elapsed:12.3g}")
    if args.tables and frame is not None:
        with tempfile.TemporaryDirectory() as folder:
            for suffix in (".csv", ".parquet", ".xlsx"):
                start = time.perf_counter()
                write_table(frame, os.path.join(folder, "batch" + suffix))
                print(f"write {suffix:8s} {len(frame)} rows: {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
