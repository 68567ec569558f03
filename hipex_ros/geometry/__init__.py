"""Geometry: STL import, body-frame meshes and their properties, shape generators."""

from hipex_ros.geometry.mesh import load_mesh, Mesh, mesh_from_arrays, UNITS

__all__ = ["load_mesh", "Mesh", "mesh_from_arrays", "UNITS"]
