"""Tables round trip; VTK fields read back by an independent parser; PNG pictures and plots."""

import math
import xml.etree.ElementTree as ET

from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.pandas import column, data_frames
import matplotlib.image
import numpy as np
import pandas as pd
import pytest
import trimesh

from hipex_ros.errors import HipexError, MeshError, TableError
from hipex_ros.freestream import flight_conditions
from hipex_ros.geometry import mesh_from_arrays
from hipex_ros.integration import face_fields, POINT_KEYS
from hipex_ros.output import read_table, write_table
from hipex_ros.output.plots import plot_batch, plot_sweep, plot_trajectory
from hipex_ros.output.surface import write_surface_png
from hipex_ros.output.vtk import write_vtk

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def body():
    """Return a blunt body: icosphere stretched along x, 320 faces."""
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    return mesh_from_arrays(sphere.vertices * np.array([1.6, 0.6, 0.5]), sphere.faces)


@pytest.fixture(scope="module")
def fields(body):
    """Return the face fields of one condition (Mach 8 at 40 km, alpha 10, beta 4)."""
    fc = flight_conditions(40e3, mach=8.0, alpha_rad=math.radians(10.0),
                           beta_rad=math.radians(4.0))
    return face_fields(body, fc, "tangent-wedge")


def _sample_frame(n=7):
    rng = np.random.default_rng(3)
    frame = pd.DataFrame({key: rng.normal(size=n) * 10.0 ** rng.integers(-8, 8, size=n)
                          for key in POINT_KEYS if key not in ("method", "detached_faces")})
    frame.loc[2, "reynolds"] = np.nan  # an empty cell survives every format
    frame["detached_faces"] = rng.integers(0, 1000, size=n)
    frame["method"] = "tangent-wedge"
    frame.insert(0, "trajectory_index", np.arange(n))
    return frame


@pytest.mark.parametrize("suffix", [".xlsx", ".csv", ".parquet"])
def test_table_round_trip(tmp_path, suffix):
    frame = _sample_frame()
    path = write_table(frame, tmp_path / f"deep/dir/out{suffix}")
    back = read_table(path)
    assert list(back.columns) == list(frame.columns)
    pd.testing.assert_frame_equal(back, frame, check_dtype=False, rtol=1e-15, atol=0.0)


@settings(max_examples=25, deadline=None)
@given(frame=data_frames([column("altitude_m", dtype=float),
                          column("mach", elements=st.floats(1.0, 50.0)),
                          column("count", dtype=int)]),
       suffix=st.sampled_from([".csv", ".parquet"]))
def test_table_round_trip_property(tmp_path_factory, frame, suffix):
    frame = frame[np.isfinite(frame["altitude_m"])].reset_index(drop=True)
    path = write_table(frame, tmp_path_factory.mktemp("rt") / f"t{suffix}")
    back = read_table(path)
    assert len(back) == len(frame)
    if len(frame):
        np.testing.assert_array_equal(back["altitude_m"].to_numpy(float), frame["altitude_m"])
        np.testing.assert_array_equal(back["mach"].to_numpy(float), frame["mach"])
        np.testing.assert_array_equal(back["count"].to_numpy(), frame["count"])


def test_table_errors_name_file_and_column(tmp_path):
    with pytest.raises(TableError, match="missing.csv"):
        read_table(tmp_path / "missing.csv")
    path = write_table(pd.DataFrame({"a": [1.0]}), tmp_path / "t.xlsx")
    with pytest.raises(TableError) as info:
        read_table(path, required=("a", "mach"))
    assert str(path) in str(info.value) and "'mach'" in str(info.value)
    with pytest.raises(TableError, match=r"\.txt"):
        write_table(pd.DataFrame({"a": [1.0]}), tmp_path / "t.txt")
    broken = tmp_path / "broken.xlsx"
    broken.write_text("not a spreadsheet")
    with pytest.raises(TableError, match="broken.xlsx"):
        read_table(broken)
    assert issubclass(TableError, HipexError)


def _parse_legacy(path):
    """Parse a legacy ASCII POLYDATA file: (points, triangles, {name: values})."""
    tokens = path.read_text().split("\n", 3)[3].split()
    pos = 0
    points = faces = None
    data = {}
    n_cells = None
    while pos < len(tokens):
        word = tokens[pos]
        if word == "DATASET":
            assert tokens[pos + 1] == "POLYDATA"
            pos += 2
        elif word == "POINTS":
            n = int(tokens[pos + 1])
            points = np.array(tokens[pos + 3:pos + 3 + 3 * n], dtype=float).reshape(n, 3)
            pos += 3 + 3 * n
        elif word == "POLYGONS":
            n, size = int(tokens[pos + 1]), int(tokens[pos + 2])
            cells = np.array(tokens[pos + 3:pos + 3 + size], dtype=np.int64).reshape(n, 4)
            assert np.all(cells[:, 0] == 3)
            faces = cells[:, 1:]
            pos += 3 + size
        elif word == "CELL_DATA":
            n_cells = int(tokens[pos + 1])
            pos += 2
        elif word == "SCALARS":
            name, kind = tokens[pos + 1], tokens[pos + 2]
            assert tokens[pos + 4:pos + 6] == ["LOOKUP_TABLE", "default"]
            values = tokens[pos + 6:pos + 6 + n_cells]
            data[name] = np.array(values, dtype=float if kind == "double" else np.int64)
            pos += 6 + n_cells
        else:
            raise AssertionError(f"unexpected token {word!r}")
    return points, faces, data


def _parse_xml(path):
    """Parse an XML .vtp / .vtu file: (points, triangles, {name: values})."""
    root = ET.parse(path).getroot()
    piece = root.find(f"{root.get('type')}/Piece")

    def array(element):
        dtype = float if element.get("type").startswith("Float") else np.int64
        return np.array(element.text.split(), dtype=dtype)

    points = array(piece.find("Points/DataArray")).reshape(-1, 3)
    cells = piece.find("Cells") if root.get("type") == "UnstructuredGrid" else piece.find("Polys")
    by_name = {a.get("Name"): array(a) for a in cells.findall("DataArray")}
    offsets = by_name["offsets"]
    np.testing.assert_array_equal(offsets, 3 * np.arange(1, len(offsets) + 1))
    if "types" in by_name:
        assert np.all(by_name["types"] == 5)  # VTK_TRIANGLE
    faces = by_name["connectivity"].reshape(-1, 3)
    data = {a.get("Name"): array(a) for a in piece.findall("CellData/DataArray")}
    return points, faces, data


@pytest.mark.parametrize("suffix", [".vtk", ".vtp", ".vtu"])
def test_vtk_fields_read_back(tmp_path, body, fields, suffix):
    path = write_vtk(tmp_path / f"surface{suffix}", body, fields)
    parse = _parse_legacy if suffix == ".vtk" else _parse_xml
    points, faces, data = parse(path)
    np.testing.assert_array_equal(points, body.vertices)
    np.testing.assert_array_equal(faces, body.faces)
    assert {"theta_deg", "cp", "pressure_pa", "temperature_k", "detached"} <= set(data)
    np.testing.assert_array_equal(data["theta_deg"], np.degrees(fields["theta_rad"]))
    for name in ("cp", "pressure_pa", "temperature_k"):
        np.testing.assert_array_equal(data[name], fields[name])
    np.testing.assert_array_equal(data["detached"], fields["detached"].astype(int))
    # windward faces carry Cp > 0 and a flow temperature above the freestream one
    assert np.all(data["cp"][data["theta_deg"] > 0.5] > 0)
    assert np.all(data["cp"][data["theta_deg"] <= 0] == 0)


def test_vtk_bad_input(tmp_path, body):
    with pytest.raises(MeshError, match="faces"):
        write_vtk(tmp_path / "s.vtk", body, {"cp": np.zeros(3)})
    with pytest.raises(MeshError, match="suffix"):
        write_vtk(tmp_path / "s.stl", body, {"cp": np.zeros(len(body.faces))})
    with pytest.raises(MeshError, match="name"):
        write_vtk(tmp_path / "s.vtk", body, {"c p": np.zeros(len(body.faces))})


def _image(path):
    assert path.read_bytes()[:8] == PNG_MAGIC
    return matplotlib.image.imread(path)


@pytest.mark.parametrize("quantity", ["temperature_k", ("cp", "temperature_k")])
def test_surface_png(tmp_path, body, fields, quantity):
    path = write_surface_png(tmp_path / "s.png", body, fields, quantity=quantity,
                             title="test body")
    image = _image(path)
    rows = 1 if isinstance(quantity, str) else 2
    assert image.shape[0] >= 300 * rows and image.shape[1] > 1000
    rgb = (image[..., :3] * 255).round().astype(np.int64)
    packed = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
    assert np.unique(packed).size > 50  # many colours: the field was drawn, not a blank page


def test_surface_png_bad_input(tmp_path, body, fields):
    with pytest.raises(MeshError, match="quantity"):
        write_surface_png(tmp_path / "s.png", body, fields, quantity="heat")
    with pytest.raises(MeshError, match="PNG"):
        write_surface_png(tmp_path / "s.jpg", body, fields)


def test_plots(tmp_path):
    from hipex_ros.trajectory import generate_trajectory
    trajectory = generate_trajectory("constant-q", 4e4, 20e3, 50e3, 12)
    _image(plot_trajectory(trajectory, tmp_path / "t.png"))
    batch = pd.DataFrame([{"trajectory_index": t, "altitude_m": h, "mach": 5 + t,
                           "alpha_deg": a, "beta_deg": 0.0, "CD": 1 + a / 10, "CL": a / 20,
                           "Cm": -a / 100, "method": "newtonian"}
                          for t, h in enumerate(np.linspace(20e3, 50e3, 12))
                          for a in (0.0, 5.0, 10.0)])
    _image(plot_batch(batch, tmp_path / "b.png"))
    _image(plot_sweep(batch.assign(beta_deg=np.tile([0.0, 1.0, 0.0], 12)),
                      tmp_path / "s.png"))
    with pytest.raises(TableError, match="'CD'"):
        plot_batch(batch.drop(columns="CD"), tmp_path / "x.png")
