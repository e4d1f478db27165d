"""The linear model against python-control: the same poles and zeros from its own
eigen-solvers, named signals, and exact Jacobians."""

import numpy as np
import pytest

control = pytest.importorskip("control")


def assert_same_roots(ours, theirs, atol):
    """Each root of `ours` has its own match in `theirs` within `atol` (greedy nearest:
    the roots are well separated), so a pair's order does not matter."""
    ours, theirs = list(np.asarray(ours, complex)), list(np.asarray(theirs, complex))
    assert len(ours) == len(theirs), (ours, theirs)
    for z in ours:
        k = int(np.argmin([abs(z - w) for w in theirs]))
        assert abs(z - theirs[k]) <= atol, (z, theirs)
        theirs.pop(k)


def test_poles_equal_python_controls(linear):
    sys = linear.to_control()
    ours = linear.poles()
    theirs = control.poles(sys)
    # LAPACK's QR and faer's agree to round-off of the balanced matrix.
    assert_same_roots(ours, theirs, 1e-9 * np.abs(ours).max())


@pytest.mark.parametrize("inp,out", [("elevator", "gamma"), ("fer", "V"), ("elevator", "Q")])
def test_zeros_equal_python_controls(linear, inp, out):
    sys = linear.to_control()
    i = ["elevator", "fer"].index(inp)
    o = [n.split("_")[0] for n in linear.outputs].index(out)
    theirs = control.zeros(sys[o, i])
    ours = linear.zeros(inp, out)
    # Two QZ codes (faer's on our reduced pencil, LAPACK's through python-control) on a
    # system whose states span 1e-4 … 1e4 in scale: agreement to 1e-6 of the largest zero.
    assert_same_roots(ours, theirs, 1e-6 * max(1.0, np.abs(theirs).max()))


def test_the_state_space_carries_names_and_units(linear):
    sys = linear.to_control()
    assert sys.state_labels == ["V_m_s", "alpha_rad", "Q_rad_s", "theta_rad", "h_m", "eta1", "eta_dot1_per_s"]
    assert sys.input_labels == ["elevator_rad", "fer"]
    assert sys.output_labels[:2] == ["gamma_rad", "V_m_s"]
    assert linear.A.shape == (7, 7) and linear.B.shape == (7, 2)


def test_the_design_point_has_the_papers_unstable_short_period(linear):
    # Paper §5, Table 4: the rigid short-period pair splits into a real unstable pole
    # (≈ +1.5/s) and a stable one; the aeroelastic pair sits near 19.7 rad/s.
    table = linear.pole_table()
    short = [p for p in table if p["kind"] == "short period"]
    assert any(p["re"] > 1.0 for p in short) and any(p["re"] < -1.0 for p in short)
    flex = [p for p in table if p["kind"] == "aeroelastic"]
    assert flex and abs(flex[0]["frequency_rad_s"] - 19.7) < 0.5
    part = linear.participation()
    np.testing.assert_allclose(part.sum(axis=1), 1.0, atol=1e-12)


def test_jacobian_is_exact(model, design, linear):
    a, b = model.jacobian(design.x, design.u)
    np.testing.assert_array_equal(a, linear.A)
    np.testing.assert_array_equal(b, linear.B)
    # Against central differences of ẋ, column by column.
    x, u = design.x.copy(), design.u.copy()
    for j in range(len(x)):
        h = 1e-6 * max(1.0, abs(x[j]))
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        fd = (model.derivatives(xp, u) - model.derivatives(xm, u)) / (2 * h)
        scale = max(np.abs(a[:, j]).max(), 1e-12)
        assert np.abs(fd - a[:, j]).max() / scale < 1e-5, j


def test_nonlinear_system_has_the_trim_as_equilibrium(model, design):
    sys = model.to_nlsys(design)
    dx = sys._rhs(0.0, design.x, design.u)
    assert np.abs(dx[:5]).max() < 1e-6
