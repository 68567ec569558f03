"""
Surface fields to VTK files for ParaView, written by hand (no VTK library needed).

By suffix: `.vtk` legacy ASCII POLYDATA (file format version 3.0), `.vtp` XML PolyData,
`.vtu` XML UnstructuredGrid (triangles). Face values go to CELL_DATA / CellData; a field
named `theta_rad` is written as `theta_deg`, booleans as 0/1 integers, (F, 3) arrays as vectors.
Floats are written with 17 significant digits so they read back exactly.
"""

import io
from pathlib import Path
import re

import numpy as np

from hipex_ros.errors import MeshError

VTK_SUFFIXES = (".vtk", ".vtp", ".vtu")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_VTK_TRIANGLE = 5


def _text(array, fmt, columns):
    """Format a 2-D (or 1-D) numeric array as whitespace-separated ASCII, vectorized."""
    buffer = io.StringIO()
    np.savetxt(buffer, np.asarray(array).reshape(-1, columns), fmt=fmt, delimiter=" ")
    return buffer.getvalue()


def cell_fields(mesh, fields):
    """
    Return the fields as written to a VTK file: name -> (kind, (F,) or (F, 3) array).

    kind is "float" or "int"; theta_rad becomes theta_deg; MeshError for a field whose
    length is not the mesh's face count or whose name has spaces or odd characters.
    """
    n_faces = len(mesh.faces)
    out = {}
    for name, values in fields.items():
        values = np.asarray(values)
        if name == "theta_rad":
            name, values = "theta_deg", np.degrees(values.astype(float))
        if not _NAME.match(name):
            raise MeshError(f"field name {name!r} is not a valid VTK array name")
        if values.shape not in ((n_faces,), (n_faces, 3)):
            raise MeshError(f"field {name!r} has shape {values.shape}, "
                            f"the mesh has {n_faces} faces")
        if values.dtype == bool or np.issubdtype(values.dtype, np.integer):
            out[name] = ("int", values.astype(np.int64))
        else:
            out[name] = ("float", values.astype(np.float64))
    return out


def _legacy(mesh, data):
    """Legacy ASCII POLYDATA text."""
    vertices = np.asarray(mesh.vertices, dtype=float)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    n_faces = len(faces)
    parts = ["# vtk DataFile Version 3.0\n", "hipex_ros surface fields\n", "ASCII\n",
             "DATASET POLYDATA\n", f"POINTS {len(vertices)} double\n",
             _text(vertices, "%.17g", 3),
             f"POLYGONS {n_faces} {4 * n_faces}\n",
             _text(np.column_stack([np.full(n_faces, 3), faces]), "%d", 4)]
    if data:
        parts.append(f"CELL_DATA {n_faces}\n")
    for name, (kind, values) in data.items():
        fmt = "%.17g" if kind == "float" else "%d"
        vtk_type = "double" if kind == "float" else "int"
        if values.ndim == 2:
            parts += [f"VECTORS {name} {vtk_type}\n", _text(values, fmt, 3)]
        else:
            parts += [f"SCALARS {name} {vtk_type} 1\n", "LOOKUP_TABLE default\n",
                      _text(values, fmt, 1)]
    return "".join(parts)


def _data_array(name, kind, values, components=1, extra=""):
    """One XML DataArray element in ASCII format."""
    vtk_type = {"float": "Float64", "int": "Int64", "uint8": "UInt8"}[kind]
    fmt = "%.17g" if kind == "float" else "%d"
    name_attr = f' Name="{name}"' if name else ""
    comp_attr = f' NumberOfComponents="{components}"' if components > 1 else ""
    return (f'        <DataArray type="{vtk_type}"{name_attr}{comp_attr}{extra} format="ascii">\n'
            + _text(values, fmt, components) + "        </DataArray>\n")


def _xml(mesh, data, unstructured):
    """XML PolyData (.vtp) or UnstructuredGrid (.vtu) text in ASCII format."""
    vertices = np.asarray(mesh.vertices, dtype=float)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    n_faces = len(faces)
    grid = "UnstructuredGrid" if unstructured else "PolyData"
    cells_tag = "Cells" if unstructured else "Polys"
    count = "NumberOfCells" if unstructured else "NumberOfPolys"
    offsets = 3 * np.arange(1, n_faces + 1, dtype=np.int64)
    parts = ['<?xml version="1.0"?>\n',
             f'<VTKFile type="{grid}" version="0.1" byte_order="LittleEndian">\n',
             f"  <{grid}>\n",
             f'    <Piece NumberOfPoints="{len(vertices)}" {count}="{n_faces}">\n',
             "      <Points>\n", _data_array("", "float", vertices, 3), "      </Points>\n",
             f"      <{cells_tag}>\n",
             _data_array("connectivity", "int", faces, 3),
             _data_array("offsets", "int", offsets)]
    if unstructured:
        parts.append(_data_array("types", "uint8", np.full(n_faces, _VTK_TRIANGLE)))
    parts.append(f"      </{cells_tag}>\n")
    if data:
        scalars = next((n for n, (_, v) in data.items() if v.ndim == 1), None)
        attr = f' Scalars="{scalars}"' if scalars else ""
        parts.append(f"      <CellData{attr}>\n")
        for name, (kind, values) in data.items():
            parts.append(_data_array(name, kind, values, 3 if values.ndim == 2 else 1))
        parts.append("      </CellData>\n")
    parts += ["    </Piece>\n", f"  </{grid}>\n", "</VTKFile>\n"]
    return "".join(parts)


def write_vtk(path, mesh, fields):
    """
    Write `mesh` with per-face `fields` (name -> (F,) or (F, 3) array) to a VTK file.

    The format follows the suffix (.vtk legacy ASCII, .vtp XML PolyData, .vtu XML
    UnstructuredGrid); typical fields are those of hipex_ros.integration.face_fields
    (theta_rad written as theta_deg, cp, pressure_pa, temperature_k, detached). Returns the Path.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in VTK_SUFFIXES:
        raise MeshError(f"{path}: unsupported VTK suffix '{suffix}' "
                        f"(use one of {', '.join(VTK_SUFFIXES)})")
    data = cell_fields(mesh, fields)
    text = _legacy(mesh, data) if suffix == ".vtk" else _xml(mesh, data, suffix == ".vtu")
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        path.write_text(text, encoding="ascii")
    except OSError as exc:
        raise MeshError(f"{path}: cannot write VTK file ({exc})") from exc
    return path
