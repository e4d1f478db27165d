"""The exceptions of ahv: one class per kind of library error, each carrying the quantity,
value and limit (or what else names the failure) as attributes. Every class derives from
`ahv.Error`; those about a value a caller gave also derive from `ValueError`."""

from __future__ import annotations

from typing import Any

__all__ = [
    "Error",
    "OutOfRangeError",
    "DetachedShockError",
    "ThermalChokingError",
    "VehicleFileError",
    "InvalidVehicleError",
    "MeshFileError",
    "InletUnstartError",
    "TrimError",
    "SimulationError",
    "NonFiniteError",
    "UnsupportedError",
    "FileError",
    "ConvergenceError",
]


class Error(Exception):
    """An error of the ahv library. `str(e)` is the library's one-line message; the
    attributes named by the subclass hold its parts."""

    def __init__(self, message: str, **attributes: Any) -> None:
        super().__init__(message)
        self.message = message
        for key, value in attributes.items():
            setattr(self, key, value)

    def __reduce__(self):  # picklable with its attributes (multiprocessing, Dask)
        attributes = {k: v for k, v in self.__dict__.items() if k != "message"}
        return (_rebuild, (type(self), self.message, attributes))


def _rebuild(cls, message, attributes):
    return cls(message, **attributes)


class OutOfRangeError(Error, ValueError):
    """An input outside the range where the method is valid: `quantity` (with its unit),
    `value`, `limit` (text, e.g. "in [0, 86000]")."""


class DetachedShockError(Error):
    """A deflection beyond the largest an attached shock turns: `geometry` ("wedge" or
    "cone"), `mach`, `deflection_deg`, `max_deflection_deg`."""


class ThermalChokingError(Error):
    """Heat addition beyond what brings the combustor flow to Mach 1: `mach` (entry),
    `ratio` (total-temperature ratio asked), `max_ratio` (the choking limit)."""


class VehicleFileError(Error, ValueError):
    """A vehicle file that is not valid TOML or has a missing, unknown or mistyped key:
    `detail` (with line and column)."""


class InvalidVehicleError(Error, ValueError):
    """A vehicle parameter outside its physical range or inconsistent with another: `key`
    (section.name), `value`, `constraint`."""


class MeshFileError(Error, ValueError):
    """A mesh file that cannot be read: `detail`."""


class InletUnstartError(Error):
    """The inlet cannot swallow its flow: `mach` (inlet), `contraction`, `needed` (mass
    flux over the largest possible)."""


class TrimError(Error):
    """No trimmed level flight within the control limits: `mach`, `altitude` (m),
    `reason`, `limit` (None, or a dict with `quantity`, `bound` — "lower", "upper" or
    "thermal-choking" — and `value` in rad or δT), `residuals` (the scaled residual of
    every iteration)."""


class SimulationError(Error):
    """A simulation left the model's validity: `time` (s) and `cause` (the error there)."""


class NonFiniteError(Error):
    """A result came out non-finite for accepted inputs (a defect: please report it):
    `quantity`."""


class UnsupportedError(Error):
    """A model does not provide what was asked: `what`."""


class FileError(Error, OSError):
    """A database, fit, grid or mesh file that cannot be read or is not what it claims:
    `path`, `detail`."""


class ConvergenceError(Error):
    """An iterative solver did not converge (a defect: please report it): `solver`,
    `iterations`."""
