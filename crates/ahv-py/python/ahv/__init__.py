"""ahv — a control-oriented, multi-field model of an air-breathing hypersonic vehicle.

Aerodynamics, heating, structure and scramjet propulsion coupled in one set of
longitudinal flight equations, with the analyses a flight-control engineer runs on them:
trim, exact linearization, poles and zeros, simulation, envelopes, databases and the
paper's whole report. SI units and radians throughout unless a name says `_deg`.

    >>> import ahv
    >>> model = ahv.Vehicle.default().model()
    >>> trim = model.trim(mach=8.0, altitude=25_000.0)
    >>> lin = trim.linearize()
    >>> sys = lin.to_control()          # python-control StateSpace, named signals
"""

from ._ahv import (
    LinearModel,
    Model,
    Trim,
    Vehicle,
    __version__,
    get_num_threads,
    mesh_sensitivity,
    set_num_threads,
)
from . import _errors
from ._errors import *  # noqa: F403 - every exception class, listed in _errors.__all__

__all__ = [
    "Vehicle",
    "Model",
    "Trim",
    "LinearModel",
    "set_num_threads",
    "mesh_sensitivity",
    "get_num_threads",
    "__version__",
    *_errors.__all__,
]
