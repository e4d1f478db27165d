"""The package and the command line run the same library: their results agree to the
last bit (JSON numbers are printed shortest-round-trip, so parsing gives the same f64)."""

import numpy as np


def test_trim_equals_the_cli(cli, design):
    assert design.to_dict() == cli("trim", "--mach", "8", "--altitude", "25000", "--json")


def test_linearize_equals_the_cli(cli, linear):
    theirs = cli("linearize", "--mach", "8", "--altitude", "25000", "--json")
    ours = linear.to_dict()
    assert ours == theirs
    np.testing.assert_array_equal(linear.A, np.array(theirs["A"]))
    np.testing.assert_array_equal(linear.B, np.array(theirs["B"]))


def test_aero_equals_the_cli(cli, vehicle):
    rows = cli(
        "aero", "--mach", "6:10:2", "--alpha", "-2:6:2", "--elevator", "0:5:5", "--viscous", "off", "--json"
    )
    mach = np.array([r["mach"] for r in rows])
    alpha = np.radians([r["alpha_deg"] for r in rows])
    elevator = np.radians([r["elevator_deg"] for r in rows])
    ours = vehicle.aero(mach, alpha, elevator, viscous=False)
    for key in ["CL", "CD", "Cm", "CA", "CN", "CD_inviscid", "lift_to_drag"]:
        np.testing.assert_array_equal(ours[key], [r[key] for r in rows], err_msg=key)


def test_viscous_aero_equals_the_cli(cli, vehicle):
    # Viscous is the default of both.
    rows = cli("aero", "--mach", "8", "--alpha", "0:4:2", "--json")
    alpha = np.radians([r["alpha_deg"] for r in rows])
    ours = vehicle.aero(8.0, alpha)
    for key in ["CL", "CD", "CD_viscous", "mean_wall_temperature_K"]:
        np.testing.assert_array_equal(ours[key], [r[key] for r in rows], err_msg=key)


def test_engine_and_structure_equal_the_cli(cli, vehicle):
    theirs = cli("engine", "--mach", "8", "--altitude", "25000", "--alpha", "3", "--fer", "0.3", "--json")
    ours = vehicle.engine(8.0, 25_000.0, np.radians(3.0), 0.3)
    assert ours == theirs
    assert vehicle.structure(310.15, 4) == cli("structure", "--temperature", "310.15", "--modes", "4", "--json")
