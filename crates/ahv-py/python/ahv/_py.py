"""The parts of the Python face that belong to Python: broadcasting, python-control and
xarray hand-offs, pickling helpers. The native module calls into these."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def broadcast(limit: int, *arrays: Any) -> tuple[list[np.ndarray], tuple[int, ...]]:
    """Broadcasts the arguments to one shape of at most `limit` points, refused before
    any array of that shape is made; returns them flattened (float64, contiguous) and the
    shape."""
    from ._errors import OutOfRangeError

    a = [np.asarray(x, dtype=np.float64) for x in arrays]
    shape = np.broadcast_shapes(*(x.shape for x in a))
    size = math.prod(shape)
    if not 1 <= size <= limit:
        raise OutOfRangeError(
            f"aerodynamic conditions = {size} is outside the valid range: must be in [1, {limit}]",
            quantity="aerodynamic conditions",
            value=float(size),
            limit=f"in [1, {limit}]",
        )
    b = np.broadcast_arrays(*a)
    return [np.ascontiguousarray(x.ravel()) for x in b], shape


def reshape(columns: dict[str, np.ndarray], shape: tuple[int, ...]) -> dict[str, Any]:
    """Each column back to the broadcast shape (a 0-d input gives Python floats)."""
    out: dict[str, Any] = {}
    for key, value in columns.items():
        v = value.reshape(shape)
        out[key] = v[()] if shape == () else v
    return out


def model(toml: str, kwargs: dict[str, Any]):
    """Unpickles a `Model`: its vehicle from the TOML text, then the physics."""
    from . import _ahv

    return _ahv.Vehicle.from_toml(toml).model(**kwargs)


def trim(model: Any, mach: float, altitude: float):
    """Unpickles a `Trim` by trimming again (deterministic: the same bits)."""
    return model.trim(mach, altitude)


def linearize(trim: Any):
    """Unpickles a `LinearModel` by linearizing its trim again."""
    return trim.linearize()


def to_control(lin: Any):
    """`control.StateSpace` of a `LinearModel`, with its state, input and output names."""
    try:
        import control
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "LinearModel.to_control needs python-control: pip install control"
        ) from e
    return control.ss(
        lin.A,
        lin.B,
        lin.C,
        lin.D,
        states=list(lin.states),
        inputs=list(lin.inputs),
        outputs=list(lin.outputs),
        name="ahv_linear",
    )


def to_nlsys(model: Any, trim: Any):
    """`control.NonlinearIOSystem` whose right-hand side is the Rust model: states are
    the full state x, inputs u = [δe, δT], outputs the state; `trim.x`, `trim.u` is an
    equilibrium."""
    try:
        import control
    except ImportError as e:  # pragma: no cover
        raise ImportError("Model.to_nlsys needs python-control: pip install control") from e

    def updfcn(t, x, u, params):
        return model.derivatives(np.asarray(x, dtype=np.float64), np.asarray(u, dtype=np.float64))

    def outfcn(t, x, u, params):
        return np.asarray(x, dtype=np.float64)

    return control.nlsys(
        updfcn,
        outfcn,
        states=list(model.states),
        inputs=list(model.inputs),
        outputs=list(model.states),
        name="ahv_nonlinear",
    )


def simulation(
    model: Any,
    time: np.ndarray,
    states: np.ndarray,
    controls: np.ndarray,
    evaluations: int,
    dataset: bool,
):
    """The simulated trajectory as a dict of arrays, or an `xarray.Dataset` with units."""
    names = list(model.states)
    out: dict[str, Any] = {"time_s": time}
    for i, n in enumerate(names):
        out[n] = states[:, i]
    out["elevator_rad"] = controls[:, 0]
    out["fer"] = controls[:, 1]
    if not dataset:
        out["evaluations"] = evaluations
        return out
    try:
        import xarray as xr
    except ImportError as e:  # pragma: no cover
        raise ImportError("simulate(dataset=True) needs xarray: pip install xarray") from e
    variables = {
        k: ("time", v, {"units": _unit(k)}) for k, v in out.items() if k != "time_s"
    }
    return xr.Dataset(
        variables,
        coords={"time": ("time", time, {"units": "s"})},
        attrs={"evaluations": evaluations, "model": repr(model)},
    )


def _unit(name: str) -> str:
    for suffix, unit in [
        ("_m_s", "m/s"),
        ("_rad_s", "rad/s"),
        ("_per_s", "1/s"),
        ("_rad", "rad"),
        ("_m", "m"),
    ]:
        if name.endswith(suffix):
            return unit
    return "1"


def frame(rows: Any):
    """A list of row dicts as a `pandas.DataFrame`."""
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover
        raise ImportError("this needs pandas: pip install pandas") from e
    return pd.DataFrame(rows)


SENSITIVITY_COLUMNS = ("dCL", "dCD", "dCm", "dCA", "dCN", "dLD")


def sensitivity(result: dict[str, Any]):
    """`ahv sensitivity --geometry --json` as an xarray.DataArray over (parameter,
    coefficient; CT with a δT): NaN where a derivative does not exist (the reason in
    `attrs["not_differentiable"]`); the coefficients at the condition in `attrs`."""
    import xarray as xr

    rows = result["parameters"]
    columns = SENSITIVITY_COLUMNS + (("dCT",) if result.get("CT") is not None else ())
    data = np.array(
        [[np.nan if r.get(c) is None else r[c] for c in columns] for r in rows],
        dtype=float,
    ).reshape(len(rows), len(columns))
    attrs = {k: v for k, v in result.items() if k != "parameters"}
    attrs["not_differentiable"] = {
        r["key"]: r["not_differentiable"] for r in rows if r.get("not_differentiable")
    }
    return xr.DataArray(
        data,
        dims=("parameter", "coefficient"),
        coords={
            "parameter": [r["key"] for r in rows],
            "coefficient": [c[1:] for c in columns],
            "unit": ("parameter", [r["unit"] for r in rows]),
            "value": ("parameter", [r["value"] for r in rows]),
        },
        name="geometric_sensitivity",
        attrs=attrs,
    )


def trim_sensitivity(result: dict[str, Any]):
    """`ahv sensitivity --geometry --of trim --json` as an xarray.DataArray over (parameter,
    quantity) in SI: dα and dδe in radians per unit of the parameter, NaN where not given
    (the reason in `attrs["unavailable"]`); the trim in `attrs`."""
    import xarray as xr

    rows = result["parameters"]
    n = len(result["eta"])
    names = ["alpha", "elevator", "fer", *[f"eta{i + 1}" for i in range(n)], "LD"]

    def values(r: dict[str, Any]) -> list[float]:
        if r["dalpha_deg"] is None:
            return [np.nan] * len(names)
        return [
            math.radians(r["dalpha_deg"]),
            math.radians(r["delevator_deg"]),
            r["dfer"],
            *r["deta"],
            r["dLD"],
        ]

    data = np.array([values(r) for r in rows], dtype=float).reshape(len(rows), len(names))
    attrs = {k: v for k, v in result.items() if k != "parameters"}
    attrs["unavailable"] = {r["key"]: r["unavailable"] for r in rows if r.get("unavailable")}
    return xr.DataArray(
        data,
        dims=("parameter", "quantity"),
        coords={
            "parameter": [r["key"] for r in rows],
            "quantity": names,
            "unit": ("parameter", [r["unit"] for r in rows]),
            "value": ("parameter", [r["value"] for r in rows]),
        },
        name="trim_sensitivity",
        attrs=attrs,
    )


def pole_sensitivity(result: dict[str, Any]):
    """`ahv sensitivity --geometry --of poles --json` as a complex xarray.DataArray over
    (parameter, root): d(Re) + i d(Im) (1/s per unit of the parameter) of every pole, then
    every δe → γ zero, NaN where not given (the reason in `attrs["unavailable"]`); the roots'
    values in the coordinate `root_value`, the trim and its derivatives in `attrs["trim"]`."""
    import xarray as xr

    rows = result["parameters"]
    poles, zeros = result["poles"], result["zeros"]
    labels = [f"pole{i} {p['kind']}" for i, p in enumerate(poles)]
    labels += [f"zero{i}" for i in range(len(zeros))]
    width = len(labels)

    def values(r: dict[str, Any]) -> list[complex]:
        if r["dpoles"] is None:
            return [complex(np.nan, np.nan)] * width
        return [complex(d["dre"], d["dim"]) for d in r["dpoles"] + r["dzeros"]]

    data = np.array([values(r) for r in rows], dtype=complex).reshape(len(rows), width)
    attrs = {"trim": result["trim"]}
    attrs["unavailable"] = {r["key"]: r["unavailable"] for r in rows if r.get("unavailable")}
    return xr.DataArray(
        data,
        dims=("parameter", "root"),
        coords={
            "parameter": [r["key"] for r in rows],
            "root": labels,
            "root_kind": ("root", ["pole"] * len(poles) + ["zero"] * len(zeros)),
            "root_value": (
                "root",
                [complex(p["re"], p["im"]) for p in poles]
                + [complex(z["re"], z["im"]) for z in zeros],
            ),
            "unit": ("parameter", [r["unit"] for r in rows]),
            "value": ("parameter", [r["value"] for r in rows]),
        },
        name="pole_sensitivity",
        attrs=attrs,
    )


MESH_COLUMNS = ("dCL", "dCD", "dCm", "dCA", "dCN")


def mesh_sensitivity(result: dict[str, Any]):
    """`ahv aero --mesh … --vertex-sensitivities … --json` as an xarray.DataArray over
    (parameter, coefficient = CL CD Cm CA CN), per unit of each parameter; the coefficients in
    `attrs`."""
    import xarray as xr

    rows = result["parameters"]
    data = np.array([[r[c] for c in MESH_COLUMNS] for r in rows], dtype=float).reshape(
        len(rows), len(MESH_COLUMNS)
    )
    return xr.DataArray(
        data,
        dims=("parameter", "coefficient"),
        coords={
            "parameter": [r["name"] for r in rows],
            "coefficient": [c[1:] for c in MESH_COLUMNS],
        },
        name="mesh_sensitivity",
        attrs={k: v for k, v in result.items() if k != "parameters"},
    )
