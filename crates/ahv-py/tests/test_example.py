"""The notebook-style example runs: trim, linearize, LQR with python-control, a step
response plotted, the gain flown on the nonlinear model."""

import importlib.util
import pathlib

import pytest

pytest.importorskip("control")

EXAMPLE = pathlib.Path(__file__).resolve().parents[3] / "examples" / "python" / "lqr_step.py"


def test_the_lqr_example_runs_and_stabilises(tmp_path):
    spec = importlib.util.spec_from_file_location("lqr_step", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    plot = None
    if importlib.util.find_spec("matplotlib") is not None:
        plot = str(tmp_path / "step.png")
    out = module.main(plot=plot, quick=True)
    assert abs(out["alpha_error_final_deg"]) < 0.05
    if plot:
        assert pathlib.Path(plot).stat().st_size > 10_000
