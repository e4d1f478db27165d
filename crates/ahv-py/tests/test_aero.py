"""The vectorised `aero`: numpy broadcasting, shapes kept, scalars in → floats out."""

import numpy as np

import ahv


def test_broadcasting_keeps_the_shape(vehicle):
    mach = np.array([6.0, 8.0, 10.0])[:, None]
    alpha = np.radians(np.linspace(0, 6, 4))[None, :]
    out = vehicle.aero(mach, alpha, viscous=False)
    assert out["CL"].shape == (3, 4)
    # Each entry equals the point evaluated alone.
    one = vehicle.aero(8.0, np.radians(4.0), viscous=False)
    assert isinstance(one["CL"], float)
    assert out["CL"][1, 2] == one["CL"]


def test_lift_rises_with_alpha_and_friction_adds_drag(vehicle):
    alpha = np.radians(np.linspace(0, 8, 9))
    inv = vehicle.aero(8.0, alpha, viscous=False)
    visc = vehicle.aero(8.0, alpha)
    assert np.all(np.diff(inv["CL"]) > 0)
    assert np.all(visc["CD"] > inv["CD"])
    assert np.all(visc["mean_wall_temperature_K"] > 300.0)


def test_out_of_range_conditions_raise(vehicle):
    import pytest

    with pytest.raises(ahv.OutOfRangeError):
        vehicle.aero([8.0, 0.5], 0.0)
