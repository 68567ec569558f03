"""Bundled STL meshes installed with the package (hipex_ros/data/meshes/<name>.stl)."""

from importlib import resources
import pathlib

from hipex_ros.errors import MeshError

DEFAULT_MESH = "generic-vehicle"

# The names match hipex_ros.geometry.generators.GENERATORS; scripts/make_meshes.py writes them.
_BUNDLED = ("sphere", "cylinder", "sharp-cone", "flat-plate", "wedge", "hemisphere-cylinder",
            "apollo-cm", "generic-vehicle")


def bundled_mesh_names():
    """Names of the bundled meshes, in the order of the generators (default mesh last)."""
    return list(_BUNDLED)


def bundled_mesh_path(name=DEFAULT_MESH):
    """Return the path of bundled STL ``name``; raise MeshError listing the names if unknown."""
    if name not in _BUNDLED:
        names = ", ".join(_BUNDLED)
        raise MeshError(f"unknown bundled mesh {name!r}; choose one of: {names}")
    path = pathlib.Path(str(resources.files("hipex_ros.data").joinpath("meshes", f"{name}.stl")))
    if not path.is_file():
        raise MeshError(f"bundled mesh file {path} is missing (regenerate it with "
                        "scripts/make_meshes.py)")
    return path
