"""Type stubs of the native module `ahv._ahv` (checked against it by mypy.stubtest)."""

import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "LinearModel",
    "Model",
    "Trim",
    "Vehicle",
    "__version__",
    "get_num_threads",
    "mesh_sensitivity",
    "set_num_threads",
]

__version__: str

_FloatArray = npt.NDArray[np.float64]

def mesh_sensitivity(
    mesh: str | os.PathLike[str],
    vertex_sensitivities: str | os.PathLike[str],
    mach: float,
    alpha: float,
    ref_area: float,
    ref_length: float,
    moment_ref: tuple[float, float, float] = ...,
    windward: str = "tangent-wedge",
    leeward: str = "prandtl-meyer",
) -> Any: ...
def set_num_threads(n: int) -> None:
    """Bounds the threads every later analysis uses to `n` (1–1024); 0: one per core."""

def get_num_threads() -> int:
    """The number of threads analyses run on."""

@final
class Vehicle:
    """A validated vehicle description (the command line's TOML file)."""

    @staticmethod
    def default() -> Vehicle: ...
    @staticmethod
    def from_toml(source: str | os.PathLike[str]) -> Vehicle: ...
    @property
    def description(self) -> dict[str, Any]: ...
    def trim(self, mach: float, altitude: float, **physics: Any) -> Trim: ...
    def aero(
        self,
        mach: npt.ArrayLike,
        alpha: npt.ArrayLike,
        elevator: npt.ArrayLike | None = None,
        altitude: float = 25000.0,
        viscous: bool = True,
    ) -> dict[str, Any]: ...
    def engine(
        self, mach: float, altitude: float, alpha: float, fer: float, eta: float = 0.0
    ) -> dict[str, Any]: ...
    def geometric_sensitivity(
        self,
        mach: float,
        alpha: float,
        elevator: float = 0.0,
        altitude: float = 25000.0,
        viscous: bool = True,
        wall_temperature: float = 310.15,
        fer: float | None = None,
        parameters: Sequence[str] | None = None,
    ) -> Any: ...
    def trim_sensitivity(
        self,
        mach: float = 8.0,
        altitude: float = 25000.0,
        modes: int = 1,
        viscous: bool = True,
        structure_temperature: float = 310.15,
        engine_limits: bool = True,
        parameters: Sequence[str] | None = None,
    ) -> Any: ...
    def pole_sensitivity(
        self,
        mach: float = 8.0,
        altitude: float = 25000.0,
        modes: int = 1,
        viscous: bool = True,
        structure_temperature: float = 310.15,
        engine_limits: bool = True,
        parameters: Sequence[str] | None = None,
    ) -> Any: ...
    def design_step(
        self,
        mach: float = 8.0,
        altitude: float = 25000.0,
        step: float = 0.02,
        min_ratio: float = 2.5,
        modes: int = 1,
        viscous: bool = True,
        structure_temperature: float = 310.15,
        engine_limits: bool = True,
        parameters: Sequence[str] | None = None,
    ) -> dict[str, Any]: ...
    def structure(self, temperature: float = 310.15, modes: int = 4) -> dict[str, Any]: ...
    def trim_map(
        self,
        machs: Sequence[float],
        altitudes: Sequence[float],
        viscous: bool = True,
        structure_temperature: float = 310.15,
    ) -> dict[str, Any]: ...
    def design_lqr(
        self,
        mach: float = 8.0,
        altitude: float = 25000.0,
        weights: Mapping[str, float] | None = None,
        notch: bool = True,
        modes: int = 1,
        viscous: bool = True,
    ) -> dict[str, Any]: ...
    def fly(
        self,
        mach: float = 8.0,
        altitude: float = 25000.0,
        speed_step: float = 30.0,
        altitude_step: float = 0.0,
        at: float = 1.0,
        duration: float = 60.0,
        dt: float = 0.01,
        output_step: float = 0.05,
        weights: Mapping[str, float] | None = None,
        notch: bool = True,
        modes: int = 1,
        viscous: bool = True,
    ) -> dict[str, Any]: ...
    def pole_zero(
        self,
        swept: str,
        mach: float,
        altitude: float,
        values: Sequence[float],
        modes: int = 1,
        viscous: bool = True,
    ) -> dict[str, Any]: ...
    def database(
        self,
        grid: str = "table3",
        mach: float = 8.0,
        levels: int = 5,
        altitude: float = 25000.0,
        holdout: int = 1000,
        seed: int = 1,
        viscous: bool = True,
        structure_temperature: float = 310.15,
        frame: bool = False,
    ) -> Any: ...
    def report(self, out: str | os.PathLike[str], quick: bool = False) -> str: ...
    def to_toml(self) -> str: ...
    def fingerprint(self) -> str: ...
    def mesh(self) -> tuple[_FloatArray, npt.NDArray[np.uint32], list[str]]: ...
    def model(
        self,
        modes: int = 1,
        viscous: bool = True,
        structure_temperature: float = 310.15,
        round_earth: bool = False,
        deflection_incidence: bool = False,
        first_mode_hz: float | None = None,
        engine_limits: bool = True,
        fit: dict[str, Any] | str | os.PathLike[str] | None = None,
    ) -> Model: ...
    def fit(
        self,
        grid: str = "table3",
        mach: float = 8.0,
        levels: int = 5,
        altitude: float = 25000.0,
        holdout: int = 1000,
        seed: int = 1,
        viscous: bool = True,
        structure_temperature: float = 310.15,
        max_degree: int = 4,
        max_terms: int = 50,
        folds: int = 5,
    ) -> dict[str, Any]: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Model:
    """A flight model: the vehicle with its physics."""

    @property
    def vehicle(self) -> Vehicle: ...
    @property
    def modes(self) -> int: ...
    @property
    def states(self) -> list[str]: ...
    @property
    def inputs(self) -> list[str]: ...
    def physics_json(self) -> str: ...
    def derivatives(self, x: npt.ArrayLike, u: npt.ArrayLike) -> _FloatArray: ...
    def jacobian(self, x: npt.ArrayLike, u: npt.ArrayLike) -> tuple[_FloatArray, _FloatArray]: ...
    def outputs(self, x: npt.ArrayLike, u: npt.ArrayLike) -> dict[str, float]: ...
    def simulate(
        self,
        x0: npt.ArrayLike,
        u: npt.ArrayLike | None = None,
        controller: Callable[[float, _FloatArray], npt.ArrayLike] | None = None,
        duration: float = 10.0,
        dt: float = 0.01,
        adaptive: bool = False,
        step: float | None = None,
        dataset: bool = False,
    ) -> Any: ...
    def to_nlsys(self, trim: Trim) -> Any: ...
    def trim(self, mach: float, altitude: float) -> Trim: ...
    def linearize(self, trim: Trim) -> LinearModel: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...

@final
class Trim:
    """A trimmed level-flight condition."""

    @property
    def mach(self) -> float: ...
    @property
    def altitude(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def elevator(self) -> float: ...
    @property
    def fer(self) -> float: ...
    @property
    def eta(self) -> _FloatArray: ...
    @property
    def x(self) -> _FloatArray: ...
    @property
    def u(self) -> _FloatArray: ...
    @property
    def residual(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def lift_to_drag(self) -> float: ...
    @property
    def model(self) -> Model: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self) -> str: ...
    def linearize(self) -> LinearModel: ...
    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]: ...
    def _repr_html_(self) -> str: ...

@final
class LinearModel:
    """The linear model at a trim."""

    @property
    def A(self) -> _FloatArray: ...
    @property
    def B(self) -> _FloatArray: ...
    @property
    def C(self) -> _FloatArray: ...
    @property
    def D(self) -> _FloatArray: ...
    @property
    def states(self) -> list[str]: ...
    @property
    def inputs(self) -> list[str]: ...
    @property
    def outputs(self) -> list[str]: ...
    @property
    def trim(self) -> Trim: ...
    @property
    def derivative_check(self) -> float: ...
    def poles(self) -> npt.NDArray[np.complex128]: ...
    def pole_table(self) -> list[dict[str, Any]]: ...
    def zeros(self, input: str | int, output: str | int) -> npt.NDArray[np.complex128]: ...
    def participation(self) -> _FloatArray: ...
    def to_control(self) -> Any: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self) -> str: ...
    def __reduce__(self) -> tuple[Any, tuple[Trim]]: ...
    def _repr_html_(self) -> str: ...
