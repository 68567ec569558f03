#!/usr/bin/env python3
"""Write every bundled mesh (binary STL, body frame FRD, metres) into hipex_ros/data/meshes/."""

import argparse
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hipex_ros.geometry.bundled import bundled_mesh_names  # noqa: E402
from hipex_ros.geometry.generators import GENERATORS, stl_bytes  # noqa: E402


def main(argv=None):
    """Generate each bundled mesh with its generator defaults and write <name>.stl."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("-o", "--output-dir", type=pathlib.Path,
                        default=ROOT / "hipex_ros" / "data" / "meshes",
                        help="directory to write (default: hipex_ros/data/meshes)")
    args = parser.parse_args(argv)
    args.output_dir.mkdir(parents=True, exist_ok=True)
    total = 0
    for name in bundled_mesh_names():
        mesh = GENERATORS[name]()
        data = stl_bytes(mesh, f"hipex_ros {name}: body frame FRD (x nose, y right, z down), "
                               "metres")
        path = args.output_dir / f"{name}.stl"
        path.write_bytes(data)
        total += len(data)
        print(f"{path}: {len(mesh.faces)} faces, area {mesh.area:.6g} m^2, "
              f"volume {mesh.volume:.6g} m^3, {len(data) / 1e3:.0f} kB")
    print(f"total {total / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
