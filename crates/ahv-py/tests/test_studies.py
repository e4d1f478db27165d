"""The study calls: database rows equal to the CLI's file, trim map and envelope, pole-zero
sweep, a simulation as arrays (and as an xarray Dataset), the report written whole."""

import csv
import io
import math
import pathlib
import subprocess

import numpy as np
import pytest

from conftest import cli_path


def test_database_rows_equal_the_clis_csv(vehicle, tmp_path):
    path = cli_path()
    if path is None:
        pytest.skip("no `ahv` binary")
    out = tmp_path / "db.csv"
    subprocess.run(
        [path, "database", "--grid", "trim", "--levels", "2", "--holdout", "0", "--out", str(out)],
        check=True,
        capture_output=True,
    )
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    ours = vehicle.database(grid="trim", levels=2, holdout=0)
    assert len(ours["CL"]) == len(rows) == 2**6
    for k, r in enumerate(rows):
        # The CSV prints shortest-round-trip numbers; angles in degrees there.
        assert math.degrees(ours["alpha_rad"][k]) == float(r["alpha_deg"])
        assert ours["CL"][k] == float(r["cl"]) and ours["CD"][k] == float(r["cd"])
        assert ours["Cm"][k] == float(r["cm"]) and ours["CN"][k] == float(r["cn"])
        ct = float(r["ct"]) if r["ct"] else math.nan
        assert ours["CT"][k] == ct or (math.isnan(ct) and math.isnan(ours["CT"][k]))
        assert ours["status"][k] == r["status"]


def test_trim_map_has_cells_and_an_envelope(vehicle):
    out = vehicle.trim_map([7.0, 8.0], [25_000.0], viscous=False)
    assert len(out["cells"]) == 2 and "envelope" in out
    assert all(c["alpha_deg"] is not None for c in out["cells"])


def test_pole_zero_sweep(vehicle):
    out = vehicle.pole_zero("altitude", 8.0, 25_000.0, [24_000.0, 26_000.0], viscous=False)
    assert out["swept"] == "altitude" and not out["skipped"]
    assert {r["altitude_m"] for r in out["rows"]} == {24_000.0, 26_000.0}
    poles = [r for r in out["rows"] if r["kind"] == "pole" and r["altitude_m"] == 24_000.0]
    assert len(poles) == 7 and any(r["re"] > 0 for r in poles)
    with pytest.raises(ValueError):
        vehicle.pole_zero("speed", 8.0, 25_000.0, [1.0])


def test_simulation_from_trim_stays_there(model, design):
    sim = model.simulate(design.x, u=design.u, duration=0.5, dt=0.05)
    assert sim["time_s"].shape == (11,)
    assert np.abs(sim["alpha_rad"] - design.alpha).max() < 1e-6
    np.testing.assert_array_equal(sim["elevator_rad"], design.elevator)


def test_simulation_as_a_dataset(model, design):
    xr = pytest.importorskip("xarray")
    ds = model.simulate(design.x, u=design.u, duration=0.2, dt=0.05, dataset=True)
    assert isinstance(ds, xr.Dataset)
    assert ds["V_m_s"].attrs["units"] == "m/s" and ds["alpha_rad"].attrs["units"] == "rad"
    assert ds.sizes["time"] == 5


def test_the_report_is_written_whole(vehicle, tmp_path):
    out = tmp_path / "report"
    page = pathlib.Path(vehicle.report(out, quick=True))
    assert page == out / "index.html" and page.stat().st_size > 100_000
    assert (out / "data" / "db.csv").is_file()
    # No temporary folder is left beside it.
    assert [p.name for p in tmp_path.iterdir()] == ["report"]


def test_a_fit_flies_and_pickles(vehicle, design):
    import pickle

    fit = vehicle.fit(grid="trim", levels=3, holdout=50, viscous=False, max_terms=30)
    quality = {q["coefficient"]: q for q in fit["quality"]}
    assert set(quality) == {"cl", "cd", "cm", "ct", "cn"}
    assert quality["cl"]["re_holdout_percent"] < 5.0
    fitted = vehicle.model(fit=fit, viscous=False)
    assert "fitted" in repr(fitted)
    t = fitted.trim(8.0, 25_000.0)
    # A fit around this trim trims near it (the full model's trim is viscous; the fit's
    # database is inviscid: the α differ by the friction's share of the balance).
    assert abs(t.alpha - design.alpha) < 0.02
    back = pickle.loads(pickle.dumps(fitted))
    assert back.trim(8.0, 25_000.0).to_dict() == t.to_dict()
    paper = vehicle.model(fit="paper")
    assert "paper" in repr(paper)


def test_geometric_sensitivity_is_a_labelled_array_equal_to_the_cli(vehicle):
    s = vehicle.geometric_sensitivity(
        mach=8.0, alpha=math.radians(3.0), elevator=math.radians(2.0), viscous=False
    )
    assert s.dims == ("parameter", "coefficient")
    assert list(s.coefficient.values) == ["CL", "CD", "Cm", "CA", "CN", "LD"]
    assert "body.L" in s.parameter.values and s.sel(parameter="body.L").unit == "m"
    # The trailing edge on the base: a NaN row, and the reason.
    assert np.isnan(s.sel(parameter="wing.x_te")).all()
    assert "one-sided" in s.attrs["not_differentiable"]["wing.x_te"]
    # A larger reference area divides the coefficients: dCL/dS = −CL/S exactly.
    area = float(s.sel(parameter="reference.area").value)
    assert float(s.sel(parameter="reference.area", coefficient="CL")) == pytest.approx(
        -s.attrs["CL"] / area, rel=1e-12
    )
    path = cli_path()
    if path is None:
        pytest.skip("no `ahv` binary")
    out = subprocess.run(
        [path, "sensitivity", "--geometry", "--viscous", "off", "--alpha", "3",
         "--elevator", "2", "--csv"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    rows = {r["key"]: r for r in csv.DictReader(io.StringIO(out))}
    for key in ("body.L", "wing.C_W", "body.D_1F"):
        for c in ("CL", "CD", "Cm"):
            assert float(rows[key]["d" + c]) == pytest.approx(
                float(s.sel(parameter=key, coefficient=c)), rel=1e-6
            )
    # Some parameters, in the order asked; C_T with a δT.
    few = vehicle.geometric_sensitivity(8.0, 0.05, fer=0.3, parameters=["wing.C_W", "body.L"])
    assert list(few.parameter.values) == ["wing.C_W", "body.L"]
    assert list(few.coefficient.values)[-1] == "CT" and few.attrs["CT"] > 0
    assert np.isfinite(few.sel(coefficient="CT")).all()


def test_trim_sensitivity_is_a_labelled_array_and_moves_the_trim_as_predicted(vehicle):
    s = vehicle.trim_sensitivity(mach=8.0, altitude=25_000.0, viscous=False,
                                 parameters=["wing.C_W", "body.D_1F", "mass.taper"])
    assert s.dims == ("parameter", "quantity")
    assert list(s.quantity.values) == ["alpha", "elevator", "fer", "eta1", "LD"]
    assert np.isnan(s.sel(parameter="mass.taper")).all()
    assert "not built" in s.attrs["unavailable"]["mass.taper"]
    # A first-order prediction of a 1 % change against trimming the changed vehicle: right
    # to second order (within 2 % of the change).
    import ahv
    toml = vehicle.to_toml().replace("C_W = 0.03", "C_W = 0.0303")
    assert toml != vehicle.to_toml()
    moved = ahv.Vehicle.from_toml(toml).model(viscous=False).trim(mach=8.0, altitude=25_000.0)
    base = vehicle.model(viscous=False).trim(mach=8.0, altitude=25_000.0)
    predicted = base.alpha + float(s.sel(parameter="wing.C_W", quantity="alpha")) * 0.0003
    assert moved.alpha != base.alpha
    assert abs(moved.alpha - predicted) < 0.02 * abs(moved.alpha - base.alpha)


def test_pole_sensitivity_is_a_complex_labelled_array_and_moves_the_poles_as_predicted(vehicle):
    s = vehicle.pole_sensitivity(mach=8.0, altitude=25_000.0, viscous=False,
                                 parameters=["wing.C_W", "mass.taper"])
    assert s.dims == ("parameter", "root")
    assert s.dtype == complex
    assert np.isnan(s.sel(parameter="mass.taper")).all()
    assert "not built" in s.attrs["unavailable"]["mass.taper"]
    kinds = list(s.root_kind.values)
    assert "pole" in kinds and "zero" in kinds
    values = s.root_value.values
    unstable = [i for i, r in enumerate(s.root.values)
                if r.endswith("short period") and values[i].real > 0]
    assert len(unstable) == 1
    k = unstable[0]
    # Against linearizing the vehicle changed by ±0.5 % at its own trims: the central
    # difference agrees to second order (within 1 % of the change).
    import ahv

    def unstable_pole(c_w: str) -> float:
        toml = vehicle.to_toml().replace("C_W = 0.03", f"C_W = {c_w}")
        assert toml != vehicle.to_toml()
        model = ahv.Vehicle.from_toml(toml).model(viscous=False)
        poles = model.linearize(model.trim(mach=8.0, altitude=25_000.0)).poles()
        return max(p.real for p in poles
                   if abs(p.imag) < 1e-12 and abs(p.real - values[k].real) < 0.5)

    up, down = unstable_pole("0.03015"), unstable_pole("0.02985")
    exact = float(s.sel(parameter="wing.C_W").values[k].real)
    central = (up - down) / 0.0003
    assert up != down
    assert abs(central - exact) < 0.01 * abs(exact)


def test_design_step_returns_the_moved_vehicle(vehicle):
    s = vehicle.design_step(viscous=False, parameters=["body.H", "wing.C_W"])
    assert [m["key"] for m in s["moves"]] == ["body.H", "wing.C_W"]
    assert s["after"]["lift_to_drag"] > s["before"]["lift_to_drag"]
    moved = s["vehicle"]
    trim = moved.model(viscous=False).trim(mach=8.0, altitude=25_000.0)
    assert trim.lift_to_drag == s["after"]["lift_to_drag"]
    with pytest.raises(ValueError, match="design step"):
        vehicle.design_step(step=0.5)


def test_mesh_sensitivity_from_vertex_derivatives():
    import ahv

    data = pathlib.Path(__file__).resolve().parents[2] / "ahv" / "tests" / "data" / "pysagas_wedge"
    s = ahv.mesh_sensitivity(data / "wedge.stl", data / "wedge_sensitivity.csv", mach=6.0,
                             alpha=math.radians(3.0), ref_area=1.0, ref_length=1.0)
    assert s.dims == ("parameter", "coefficient")
    assert list(s.parameter.values) == ["thickness", "chord", "wingspan"]
    # The span scales the wedge: dC/d(span) = C with the reference fixed.
    assert abs(float(s.sel(parameter="wingspan", coefficient="CL")) / s.attrs["CL"] - 1) < 1e-6
    with pytest.raises(ValueError, match="pressure method"):
        ahv.mesh_sensitivity(data / "wedge.stl", data / "wedge_sensitivity.csv", 6.0, 0.05,
                             1.0, 1.0, windward="no-such-method")
    with pytest.raises(ahv.MeshFileError, match="vertex sensitivities"):
        ahv.mesh_sensitivity(data / "wedge.stl", data / "generate.py", 6.0, 0.05, 1.0, 1.0)
