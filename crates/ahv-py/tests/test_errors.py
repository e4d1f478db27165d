"""Every library error reaches Python as its own class with its parts as attributes."""

import pickle

import numpy as np
import pytest

import ahv


def test_out_of_range_names_quantity_value_and_limit(model):
    with pytest.raises(ahv.OutOfRangeError) as e:
        model.trim(0.5, 25_000.0)
    assert e.value.quantity == "Mach number" and e.value.value == 0.5
    assert e.value.limit == "> 1"
    assert isinstance(e.value, ValueError) and isinstance(e.value, ahv.Error)
    with pytest.raises(ahv.OutOfRangeError) as e:
        model.trim(8.0, 90_000.0)
    assert "altitude" in e.value.quantity and e.value.value == 90_000.0


def test_a_trim_the_combustor_cannot_fuel_says_which_limit(model):
    with pytest.raises(ahv.TrimError) as e:
        model.trim(6.5, 31_000.0)
    err = e.value
    assert err.limit["quantity"] == "fuel equivalence ratio"
    assert err.limit["bound"] == "thermal-choking"
    assert 0.0 < err.limit["value"] < 1.0
    assert len(err.residuals) >= 2 and all(b <= a for a, b in zip(err.residuals, err.residuals[1:]))
    assert err.mach == 6.5 and err.altitude == 31_000.0
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is ahv.TrimError and back.limit == err.limit and str(back) == str(err)


def test_vehicle_file_errors(tmp_path, vehicle):
    with pytest.raises(ahv.VehicleFileError) as e:
        ahv.Vehicle.from_toml("[body]\nL = 'long'\n")
    assert "line" in e.value.detail
    text = vehicle.to_toml().replace("first_mode_frequency = 19.6", "first_mode_frequency = -1.0")
    with pytest.raises(ahv.InvalidVehicleError) as e:
        ahv.Vehicle.from_toml(text)
    assert e.value.key == "structure.first_mode_frequency" and e.value.value == -1.0
    with pytest.raises(ahv.FileError) as e:
        ahv.Vehicle.from_toml(tmp_path / "missing.toml")
    assert e.value.path.endswith("missing.toml")
    path = tmp_path / "v.toml"
    path.write_text(vehicle.to_toml())
    assert ahv.Vehicle.from_toml(path) == vehicle
    assert ahv.Vehicle.from_toml(str(path)) == vehicle


def test_bad_arrays_are_value_errors(model, design):
    with pytest.raises(ValueError, match="state length"):
        model.derivatives(np.zeros(3), design.u)
    with pytest.raises(ValueError, match="controls length"):
        model.derivatives(design.x, np.zeros(3))
    x = design.x.copy()
    x[1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        model.jacobian(x, design.u)


def test_a_failing_controller_raises_its_own_exception(model, design):
    class Boom(Exception):
        pass

    def controller(t, x):
        if t > 0.05:
            raise Boom("stop")
        return design.u

    with pytest.raises(Boom):
        model.simulate(design.x, controller=controller, duration=0.2, dt=0.01)


def test_a_simulation_leaving_the_model_says_when(model, design):
    # Full nose-down elevator and no fuel: the vehicle dives out of the atmosphere model's
    # range or the engine's, and the error carries the time.
    with pytest.raises(ahv.SimulationError) as e:
        model.simulate(design.x, u=np.array([0.3, 0.0]), duration=600.0, dt=0.5)
    assert e.value.time > 0.0 and isinstance(e.value.cause, ahv.Error)


def test_work_is_bounded_before_it_starts(vehicle, model, design):
    import time

    t0 = time.perf_counter()
    with pytest.raises(ahv.OutOfRangeError) as e:
        vehicle.aero(np.ones((100_000, 1)), np.zeros((1, 100_000)))  # 1e10 points
    assert e.value.quantity == "aerodynamic conditions" and e.value.value == 1e10
    with pytest.raises(ahv.OutOfRangeError):
        vehicle.aero(8.0, np.zeros(0))
    for kwargs in [dict(duration=1e12, dt=0.01), dict(duration=10.0, dt=1e-9), dict(duration=0.1, dt=0.01, step=1e-9)]:
        with pytest.raises(ahv.OutOfRangeError):
            model.simulate(design.x, u=design.u, **kwargs)
    assert time.perf_counter() - t0 < 2.0
    with pytest.raises(ValueError, match="step"):
        model.simulate(design.x, u=design.u, duration=1.0, adaptive=True, step=0.5)


def test_integer_arguments_name_their_range(vehicle):
    for call in [lambda: vehicle.model(modes=-1), lambda: ahv.set_num_threads(-1), lambda: vehicle.database(levels=-3)]:
        with pytest.raises(ValueError, match="valid range"):
            call()


def test_array_likes_are_accepted(model, design):
    dx = model.derivatives(list(design.x), tuple(design.u))
    np.testing.assert_array_equal(dx, model.derivatives(design.x, design.u))
    strided = np.repeat(design.x, 2)[::2]
    np.testing.assert_array_equal(model.derivatives(strided, design.u), dx)


def test_a_trim_of_another_vehicle_is_refused(vehicle, model, design):
    heavier = ahv.Vehicle.from_toml(vehicle.to_toml().replace("[reference]", "[[mass.point]]\nmass = 5000.0\nx = 0.6\nz = 0.0\n\n[reference]", 1))
    other = heavier.model().trim(8.0, 25_000.0)
    with pytest.raises(ValueError, match="another vehicle"):
        model.linearize(other)
    with pytest.raises(ValueError):
        model.linearize(vehicle.model(viscous=False).trim(8.0, 25_000.0))


def test_a_path_with_an_equals_sign_is_a_path(tmp_path, vehicle):
    folder = tmp_path / "run=1"
    folder.mkdir()
    (folder / "v.toml").write_text(vehicle.to_toml())
    assert ahv.Vehicle.from_toml(str(folder / "v.toml")) == vehicle
    with pytest.raises(ahv.FileError, match="regular file"):
        ahv.Vehicle.from_toml(tmp_path)


def test_a_report_never_replaces_what_is_not_a_report(vehicle, tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("x")
    with pytest.raises(ahv.FileError, match="holds no report"):
        vehicle.report(mine, quick=True)
    assert (mine / "thesis.tex").read_text() == "x"
    (tmp_path / "notes.txt").write_text("y")
    with pytest.raises(ahv.FileError, match="is a file"):
        vehicle.report(tmp_path / "notes.txt", quick=True)
