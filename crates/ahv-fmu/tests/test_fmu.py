"""The FMU as an importer sees it, through FMPy: the archive validates, a doublet flown by
FMPy's co-simulation master is `ahv simulate`'s, a saved state rolls a step back bit for
bit, and every refusal or stop comes with a logged reason.

Run with `AHV_BIN=target/debug/ahv pytest crates/ahv-fmu/tests` after
`cargo build -p ahv-cli -p ahv-fmu` (the FMU library must sit next to the binary)."""

from __future__ import annotations

import io
import math
import os
import pathlib
import shutil
import subprocess
from ctypes import byref

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import (  # noqa: E402
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2LastSuccessfulTime,
    fmi2Terminated,
)
from fmpy.logging import addLoggerProxy  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[3]
DISCARD, ERROR = 2, 3


def ahv_bin() -> str:
    env = os.environ.get("AHV_BIN")
    if env:
        assert pathlib.Path(env).is_file(), f"AHV_BIN = {env} does not exist"
        return env
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "ahv"
        if p.is_file():
            return str(p)
    found = shutil.which("ahv")
    if found is None:
        pytest.skip("no `ahv` binary (cargo build -p ahv-cli -p ahv-fmu, or set AHV_BIN)")
    return found


@pytest.fixture(scope="module")
def fmu_path(tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("fmu") / "ahv.fmu"
    subprocess.run([ahv_bin(), "fmu", "--out", str(out)], check=True, capture_output=True)
    return out


@pytest.fixture(scope="module")
def md(fmu_path):
    return fmpy.read_model_description(str(fmu_path))


@pytest.fixture(scope="module")
def vr(md):
    return {v.name: v.valueReference for v in md.modelVariables}


# FMPy's logger proxy (it formats the variadic message in C) keeps the last Python logger
# in one global slot, which every later instance's messages reach: every logger made here
# stays alive to the end of the module.
_ALIVE: list = []


class Logged:
    """A callback table whose logger records (status, category, message)."""

    def __init__(self):
        _ALIVE.append(self)
        self.messages: list[tuple[int, str, str]] = []

        def logger(_env, _name, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        addLoggerProxy(byref(self.callbacks))


def slave(md, directory, log: Logged | None = None, name="ahv") -> FMU2Slave:
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(directory), modelIdentifier="ahv",
                    instanceName=name)
    fmu.instantiate(callbacks=None if log is None else log.callbacks)
    return fmu


def started(md, directory, vr, log=None, **parameters) -> FMU2Slave:
    fmu = slave(md, directory, log)
    fmu.setupExperiment(startTime=0.0)
    for k, v in parameters.items():
        fmu.setReal([vr[k]], [v])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu


def test_archive_validates(fmu_path, md):
    assert validate_fmu(str(fmu_path)) == []
    names = {v.name for v in md.modelVariables}
    for required in ("delta_e", "delta_T", "V", "alpha", "Q", "theta", "h", "gamma", "eta[1]",
                     "imu.alpha", "imu.Q", "imu.theta", "imu.n_z", "CT", "q_bar", "L_over_D",
                     "trim.Mach", "trim.altitude", "structure_temperature", "step"):
        assert required in names
    units = {v.name: v.unit for v in md.modelVariables}
    assert units["delta_e"] == "rad" and units["V"] == "m/s" and units["q_bar"] == "Pa"


def test_doublet_matches_ahv_simulate(fmu_path, tmp_path):
    """FMPy's master, 10 ms communication steps, a 1°/0.5 s doublet from t = 1 s from the trim
    at Mach 8 / 25 km, against `ahv simulate` on the same grid: every state to 1e-9 of its
    range (measured: ~1e-13, the CSV's degree conversions)."""
    r0 = fmpy.simulate_fmu(str(fmu_path), stop_time=0.01, step_size=0.01,
                           output=["trim.delta_e"])
    de0 = float(r0["trim.delta_e"][0])
    a = math.radians(1.0)
    signal = np.array(
        [(0.0, de0), (1.0, de0), (1.0, de0 + a), (1.5, de0 + a), (1.5, de0 - a),
         (2.0, de0 - a), (2.0, de0), (5.0, de0)],
        dtype=[("time", np.float64), ("delta_e", np.float64)])
    outputs = ["V", "alpha", "Q", "theta", "h", "eta[1]", "eta_dot[1]", "CT"]
    r = fmpy.simulate_fmu(str(fmu_path), stop_time=5.0, step_size=0.01, output_interval=0.01,
                          input=signal, output=outputs)
    csv = tmp_path / "sim.csv"
    subprocess.run([ahv_bin(), "simulate", "--mach", "8", "--altitude", "25000", "--from-trim",
                    "--elevator-doublet", "1:0.5", "--duration", "5", "--dt", "0.01",
                    "--out", str(csv)], check=True, capture_output=True)
    ref = np.genfromtxt(io.StringIO(csv.read_text()), delimiter=",", names=True)
    assert len(ref) == len(r) == 501
    np.testing.assert_array_equal(ref["time_s"], r["time"])
    deg = 180.0 / math.pi
    for column, name, scale in [("V_m_s", "V", 1), ("alpha_deg", "alpha", deg),
                                ("Q_deg_s", "Q", deg), ("theta_deg", "theta", deg),
                                ("altitude_m", "h", 1), ("eta1", "eta[1]", 1),
                                ("eta_dot1", "eta_dot[1]", 1), ("CT", "CT", 1)]:
        x, y = ref[column], r[name] * scale
        assert np.max(np.abs(x - y)) <= 1e-9 * np.max(np.abs(x)), name
    # The doublet moved the vehicle: the comparison is not of two constants.
    assert np.ptp(r["alpha"]) > 1e-3


def test_rollback_reproduces_a_step_bit_for_bit(fmu_path, md, vr, tmp_path):
    d = fmpy.extract(str(fmu_path), unzipdir=str(tmp_path / "x"))
    fmu = started(md, d, vr)
    outs = [vr[n] for n in ("V", "alpha", "Q", "theta", "h", "eta[1]", "eta_dot[1]", "imu.n_z")]
    de0 = fmu.getReal([vr["trim.delta_e"]])[0]
    fmu.doStep(0.0, 0.02)
    fmu.setReal([vr["delta_e"]], [de0 + 0.02])
    saved = fmu.getFMUstate()
    fmu.doStep(0.02, 0.05)
    first = fmu.getReal(outs)
    fmu.setFMUstate(saved)
    fmu.doStep(0.02, 0.05)
    assert fmu.getReal(outs) == first
    blob = fmu.serializeFMUstate(saved)
    again = fmu.deSerializeFMUstate(blob)
    fmu.setFMUstate(again)
    fmu.doStep(0.02, 0.05)
    assert fmu.getReal(outs) == first
    assert first[1] != fmu.getReal([vr["trim.alpha"]])[0]
    fmu.freeFMUstate(saved)
    fmu.freeFMUstate(again)
    fmu.terminate()
    fmu.freeInstance()


def test_leaving_the_envelope_discards_with_the_time(fmu_path, md, vr, tmp_path):
    """Trimmed at 23.5 km (q̄ = 144 kPa), pushed nose down: the dynamic pressure passes the
    engine's 150 kPa limit inside a step, which ends in fmi2Discard at the last good
    sub-step; a saved state rolls it back."""
    d = fmpy.extract(str(fmu_path), unzipdir=str(tmp_path / "x"))
    log = Logged()
    fmu = started(md, d, vr, log, **{"trim.altitude": 23_500.0})
    de0 = fmu.getReal([vr["trim.delta_e"]])[0]
    saved = fmu.getFMUstate()
    fmu.setReal([vr["delta_e"]], [de0 + 0.15])
    t = 0.0
    with pytest.raises(FMICallException) as stop:
        while t < 10.0:
            fmu.doStep(t, 0.5)
            t += 0.5
    assert stop.value.status == DISCARD
    last = fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert t < last < t + 0.5
    assert fmu.getBooleanStatus(fmi2Terminated)
    assert any(s == DISCARD and "dynamic pressure" in m for s, _, m in log.messages)
    with pytest.raises(FMICallException):
        fmu.doStep(last, 0.1)  # stopped: a rollback first
    fmu.setFMUstate(saved)
    assert not fmu.getBooleanStatus(fmi2Terminated)
    fmu.doStep(0.0, 0.1)
    fmu.freeFMUstate(saved)
    fmu.freeInstance()


def test_fmpy_run_ends_cleanly_where_the_engine_chokes(fmu_path):
    """A fuel ramp to δT = 1 chokes the combustor part-way: FMPy's own master sees the
    discard, reads every output at the last successful time (the forces from the last
    state the engine could take, with a warning) and returns the run up to there."""
    r0 = fmpy.simulate_fmu(str(fmu_path), stop_time=0.02, step_size=0.02,
                           output=["trim.delta_T"])
    fer0 = float(r0["trim.delta_T"][0])
    ramp = np.array([(0.0, fer0), (1.0, 1.0)],
                    dtype=[("time", np.float64), ("delta_T", np.float64)])
    r = fmpy.simulate_fmu(str(fmu_path), stop_time=1.0, step_size=0.02, input=ramp)
    assert 0.1 < r["time"][-1] < 1.0
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name])), name


def test_bad_vehicle_gives_null_with_the_reason(fmu_path, md, tmp_path):
    d = pathlib.Path(fmpy.extract(str(fmu_path), unzipdir=str(tmp_path / "x")))
    vehicle = d / "resources" / "vehicle.toml"
    text = vehicle.read_text()
    assert "\nL = 30.48\n" in text
    vehicle.write_text(text.replace("\nL = 30.48\n", "\nL = -5.0\n", 1))
    log = Logged()
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave(md, d, log)
    assert any(s == ERROR and "vehicle.toml" in m and "body.L" in m
               for s, _, m in log.messages), log.messages


def test_foreign_guid_gives_null(fmu_path, md, tmp_path):
    d = fmpy.extract(str(fmu_path), unzipdir=str(tmp_path / "x"))
    log = Logged()
    fmu = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=d,
                    modelIdentifier="ahv", instanceName="x")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=log.callbacks)
    assert any("GUID" in m for _, _, m in log.messages)


def test_refusals_name_the_value_and_limit(fmu_path, md, vr, tmp_path):
    d = fmpy.extract(str(fmu_path), unzipdir=str(tmp_path / "x"))
    log = Logged()
    fmu = started(md, d, vr, log)
    with pytest.raises(FMICallException) as e:
        fmu.setReal([vr["delta_e"]], [1.0])
    assert e.value.status == ERROR
    assert "delta_e = 1" in log.messages[-1][2] and "limits" in log.messages[-1][2]
    with pytest.raises(FMICallException):
        fmu.setReal([vr["trim.Mach"]], [9.0])  # fixed after the initialisation
    assert "fixed parameter" in log.messages[-1][2]
    with pytest.raises(FMICallException):
        fmu.doStep(1.0, 0.01)  # not the FMU's time
    assert "communication point" in log.messages[-1][2]
    with pytest.raises(FMICallException):
        fmu.setReal([999], [0.0])
    assert "value reference 999" in log.messages[-1][2]
    fmu.freeInstance()
