"""hipex_ros: hypersonic aerodynamics of STL meshes by local surface inclination methods."""

__version__ = "0.1.0"
