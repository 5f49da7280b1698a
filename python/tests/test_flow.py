"""heliswim.flow: arrays in and out, equal to the CLI's numbers, inside
points as NaN rows, bad input as ConfigError."""

import numpy as np
import pytest

import heliswim as hs
from conftest import assert_same_numbers, cli


def test_flow_equals_cli_and_marks_inside_points(tmp_path):
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.8, 0.0], [0.0, 50.0, 0.0]])
    d = hs.flow("base-case", pts, phase=0.3, free_space=True)
    assert d["velocity"].shape == (3, 3) and d["points"].shape == (3, 3)
    assert np.all(np.isnan(d["velocity"][0])) and d["inside"] == ["body", None, None]
    csv = tmp_path / "p.csv"
    csv.write_text("x,y,z\n" + "\n".join(",".join(str(v) for v in p) for p in pts) + "\n")
    c = cli("flow", "--preset", "base-case", "--free-space", "--phase", "0.3", "--points", str(csv), "--json")
    for k in (1, 2):
        assert_same_numbers(d["velocity"][k], c["velocity"][k], rel=1e-12)
    # The swimmer frame subtracts the body's translation.
    s = hs.flow("base-case", pts, phase=0.3, free_space=True, flow_frame="swimmer")
    np.testing.assert_allclose(s["velocity"][2], d["velocity"][2] - np.array(d["body_velocity"]), rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(points=np.zeros((2, 2))), "points"),
        (dict(points=np.zeros((1, 3)), flow_frame="body"), "flow_frame"),
        (dict(points=np.zeros((0, 3))), "`points`"),
        (dict(points=np.array([[np.nan, 0.0, 0.0]])), "`points (row 1)`"),
    ],
)
def test_flow_bad_input(kwargs, field):
    with pytest.raises(hs.ConfigError) as e:
        hs.flow("base-case", **kwargs)
    assert field in str(e.value)


def test_plane_arrays_and_vtk_files_read_back_with_meshio(tmp_path):
    import meshio

    vtk = tmp_path / "xy.vtu"
    d = hs.flow(
        "base-case",
        plane="xy",
        extent=[-1.0, 3.0, -1.0, 1.0],
        resolution=41,
        tail_rotating=False,
        free_space=True,
        vtk=vtk,
        plot=tmp_path / "xy.png",
    )
    na, nb = d["grid"]["na"], d["grid"]["nb"]
    assert (na, nb) == (41, 21) and d["velocity_grid"].shape == (21, 41, 3)
    # velocity_grid[j, i] sits at (a[i], b[j]).
    np.testing.assert_allclose(d["points"][5 * na + 7], [d["a"][7], d["b"][5], 0.0], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(d["velocity_grid"][5, 7], d["velocity"][5 * na + 7])
    m = meshio.read(vtk)
    assert m.points.shape == (na * nb, 3)
    np.testing.assert_allclose(m.points, d["points"], rtol=1e-15)
    u = m.point_data["velocity"]
    inside = np.isnan(d["velocity"][:, 0])
    assert inside.any() and np.array_equal(np.isnan(u[:, 0]), inside)
    np.testing.assert_allclose(u[~inside], d["velocity"][~inside], rtol=1e-15)
    np.testing.assert_allclose(m.point_data["speed"].ravel()[~inside], np.linalg.norm(u[~inside], axis=1), rtol=1e-14)
    assert len(m.cells_dict["quad"]) == (na - 1) * (nb - 1)
    s = meshio.read(tmp_path / "xy.surface.vtu")
    area = s.cell_data["area"][0].ravel()
    quads = s.points[s.cells_dict["quad"]]
    flat = 0.5 * np.linalg.norm(np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1]), axis=1)
    # The quadrilaterals drawn are the curved panels' chords: the surface
    # they show is smaller by O(h²) (measured 0.967 of the panels' area).
    assert 0.95 < flat.sum() / area.sum() <= 1.0
    # The dragged swimmer carries a force: the densities (force per area on
    # the fluid) times the panel areas sum to minus the fluid's force on it,
    # the same discrete sum the resistance matrix makes (bar 1e-9 relative:
    # the dense solve's round-off).
    f = -(s.cell_data["density"][0] * area[:, None]).sum(axis=0)
    np.testing.assert_allclose(f, d["net_force"], rtol=1e-9, atol=1e-9 * np.linalg.norm(d["net_force"]))
    part = s.cell_data["part"][0].ravel()
    assert set(np.unique(part)) == {1.0, 2.0}
    assert (tmp_path / "xy.png").stat().st_size > 10_000


def test_plane_bad_input():
    with pytest.raises(hs.ConfigError) as e:
        hs.flow("base-case", plane="xw")
    assert "plane" in str(e.value)
    with pytest.raises(hs.ConfigError) as e:
        hs.flow("base-case", plane="xy", extent=[0, 1, 0])
    assert "extent" in str(e.value)
    with pytest.raises(hs.ConfigError) as e:
        hs.flow("base-case", np.zeros((1, 3)), plane="xy")
    assert "plane" in str(e.value)
