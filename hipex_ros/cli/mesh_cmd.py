"""`hipex mesh NAME -o FILE`: write a generated mesh (body frame FRD, metres) as a binary STL."""

import pathlib

from hipex_ros.cli.common import add_json_argument, print_json
from hipex_ros.errors import HipexError, MeshError
from hipex_ros.geometry.generators import GENERATORS, stl_bytes


def register(subparsers):
    """Add the `mesh` sub-command."""
    names = ", ".join(GENERATORS)
    parser = subparsers.add_parser(
        "mesh", help="write a generated mesh as a binary STL",
        description="Write one of the built-in meshes, with its default parameters, as a binary "
        f"STL in the body frame (x nose, y right, z down), metres. Names: {names}.")
    parser.add_argument("name", metavar="NAME", help=f"mesh name: {names}")
    parser.add_argument("-o", "--output", metavar="FILE", required=True, help="STL file to write")
    add_json_argument(parser)
    parser.set_defaults(func=run)


def run(args):
    """Generate the mesh, write it and print its faces, area and volume."""
    if args.name not in GENERATORS:
        names = ", ".join(GENERATORS)
        raise MeshError(f"unknown mesh {args.name!r}; choose one of: {names}")
    mesh = GENERATORS[args.name]()
    path = pathlib.Path(args.output)
    title = f"hipex_ros {args.name}: body frame FRD (x nose, y right, z down), metres"
    try:
        path.write_bytes(stl_bytes(mesh, title))
    except OSError as exc:
        raise HipexError(f"cannot write {path}: {exc.strerror or exc}") from None
    summary = {"name": args.name, "path": str(path.resolve()), "faces": int(len(mesh.faces)),
               "area_m2": float(mesh.area), "volume_m3": float(mesh.volume)}
    if args.json:
        print_json(summary)
    else:
        print(f"{args.name}: {summary['faces']} faces, area {summary['area_m2']:.6g} m^2, "
              f"volume {summary['volume_m3']:.6g} m^3 -> {summary['path']}")
    return 0
