"""
Output: result tables (XLSX/CSV/Parquet), line plots, VTK files and surface pictures.

`read_table`, `write_table` (tables.py) load at once; `write_vtk` (vtk.py),
`write_surface_png` (surface.py) and the plot functions (plots.py) import matplotlib only
when first used.
"""

from importlib import import_module

from hipex_ros.output.tables import read_table, require_columns, write_table

_LAZY = {
    "write_vtk": "vtk", "write_surface_png": "surface", "plot_trajectory": "plots",
    "plot_batch": "plots", "plot_sweep": "plots",
}

__all__ = ["plot_batch", "plot_sweep", "plot_trajectory", "read_table", "require_columns",
           "write_surface_png", "write_table", "write_vtk"]


def __getattr__(name):
    """Import the plotting and VTK functions on first use (PEP 562)."""
    if name in _LAZY:
        return getattr(import_module(f"hipex_ros.output.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
