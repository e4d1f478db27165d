"""Trim the default vehicle at Mach 8, 25 km; linearize it; design an LQR with
python-control; check it on the linear model (step response) and on the nonlinear Rust
model (a sampled-data controller flying back to trim from a disturbed state).

    python examples/python/lqr_step.py [--plot step.png]

Needs `pip install ./crates/ahv-py control` (and matplotlib for --plot).
"""

from __future__ import annotations

import argparse

import control
import numpy as np

import ahv


def main(plot: str | None = None, quick: bool = False) -> dict[str, float]:
    # Viscous, one bending mode, 310.15 K; `quick` (the tests) drops skin friction and
    # flies 5 s instead of 10.
    model = ahv.Vehicle.default().model(viscous=not quick)
    trim = model.trim(mach=8.0, altitude=25_000.0)
    print(trim)
    lin = trim.linearize()
    print(lin)
    unstable = [p for p in lin.pole_table() if p["re"] > 0]
    print("open-loop unstable poles:", [f"{p['re']:+.4f} ({p['kind']})" for p in unstable])

    # Bryson's rule: each state and input weighted by the inverse square of what it may
    # reach — 10 m/s, 1°, 5°/s, 2°, 100 m, and the bending mode's own scale.
    x_max = np.array([10.0, np.radians(1), np.radians(5), np.radians(2), 100.0, 1.0, 10.0])
    u_max = np.array([np.radians(5), 0.1])
    Q = np.diag(1 / x_max**2)
    R = np.diag(1 / u_max**2)
    sys = lin.to_control()
    K, _, closed_poles = control.lqr(sys, Q, R)
    assert np.all(np.real(closed_poles) < 0), closed_poles
    print("closed-loop poles:", np.sort_complex(closed_poles))

    # The linear closed loop's response to a 1° step of the elevator command on top of
    # the feedback: γ, α and V settle (integral-free LQR: a steady offset remains).
    closed = control.ss(lin.A - lin.B @ K, lin.B[:, :1], lin.C, np.zeros((lin.C.shape[0], 1)))
    t = np.linspace(0.0, 20.0, 2001)
    response = control.step_response(closed * np.radians(1.0), T=t)
    y = np.squeeze(response.outputs)
    gamma, speed = y[0], y[1]
    print(f"step of 1° in δe command: γ settles at {np.degrees(gamma[-1]):+.4f}°, "
          f"V at {speed[-1]:+.3f} m/s")

    # The same gain on the nonlinear model, sampled at 100 Hz: from a 0.5° α disturbance
    # back to trim.
    x0 = trim.x.copy()
    x0[1] += np.radians(0.5)
    x0[3] += np.radians(0.5)

    def controller(time: float, x: np.ndarray) -> np.ndarray:
        return trim.u - K @ (x - trim.x)

    duration = 5.0 if quick else 10.0
    sim = model.simulate(x0, controller=controller, duration=duration, dt=0.01)
    alpha_error = np.degrees(sim["alpha_rad"] - trim.alpha)
    print(f"nonlinear, LQR at 100 Hz: α error {alpha_error[0]:+.3f}° → {alpha_error[-1]:+.5f}° "
          f"after {duration:g} s ({sim['evaluations']} model evaluations)")
    assert abs(alpha_error[-1]) < 0.1 * abs(alpha_error[0])

    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=False)
        ax[0].plot(t, np.degrees(gamma), label="γ (deg)")
        ax[0].plot(t, np.degrees(y[3]), label="α (deg)")
        ax[0].set_xlabel("time (s)")
        ax[0].set_title("Linear closed loop: 1° elevator-command step")
        ax[0].legend()
        ax[1].plot(sim["time_s"], alpha_error)
        ax[1].set_xlabel("time (s)")
        ax[1].set_ylabel("α − α_trim (deg)")
        ax[1].set_title("Nonlinear model, LQR sampled at 100 Hz")
        fig.tight_layout()
        fig.savefig(plot, dpi=100)
        print("wrote", plot)
    return {
        "gamma_final_deg": float(np.degrees(gamma[-1])),
        "alpha_error_final_deg": float(alpha_error[-1]),
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", metavar="FILE.png")
    parser.add_argument("--quick", action="store_true", help="inviscid, 5 s (the tests)")
    args = parser.parse_args()
    main(args.plot, args.quick)
