"""Types of mj_ilc, the DOB-ILC co-simulation on MuJoCo (docs/guide/python.md)."""

from os import PathLike
from typing import Any, Literal, Mapping, Protocol, Sequence, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "MUJOCO_VERSION",
    "Law",
    "Result",
    "Scenario",
    "__version__",
    "arm_info",
    "identify",
    "learn",
    "lifted",
    "run",
]

__version__: str
MUJOCO_VERSION: str
"""The MuJoCo library's version string, as `mj_versionString()` gives it."""

_Array = npt.NDArray[np.float64]
_Path = str | PathLike[str]

class Law(Protocol):
    """A learning law: any object with this method."""

    def update(self, k: int, e: _Array, de: _Array, dhat: _Array) -> npt.ArrayLike:
        """The next d̂, shape (N+1, n), from iteration `k`'s tracking error `e` and its rate
        `de` (rad, rad/s) and the d̂ it ran with (N·m), each (N+1, n), one row per sample.
        Called after every iteration, k = 1, 2, …; an exception raised here ends the run and
        is raised by `run`."""
        ...

@final
class Scenario:
    """A valid scenario: every parameter of a run. `Scenario()` is the paper's."""

    def __init__(self) -> None: ...
    @staticmethod
    def load(path: _Path) -> Scenario:
        """Reads a scenario file or a summary.json; `OSError` if it cannot be read,
        `ValueError` (the command line's message) if it is not valid."""
        ...
    def with_values(self, values: Mapping[str, Any]) -> Scenario:
        """A copy with dotted keys set (`{"gains.eta": 5.0}`); `None` clears an optional key.
        `ValueError` names a key no scenario has or a value it cannot take."""
        ...
    def to_dict(self) -> dict[str, Any]:
        """The scenario as a scenario file holds it."""
        ...
    def save(self, path: _Path) -> None:
        """Writes it as a scenario file (`mj_ilc --config PATH` runs it)."""
        ...
    def __eq__(self, other: object, /) -> bool: ...

@final
class Result:
    """What `run` gave."""

    @property
    def rms_error(self) -> _Array:
        """RMS tracking error per iteration, rad: shape (K,)."""
        ...
    @property
    def max_abs_error(self) -> _Array:
        """max |e| per iteration and joint, rad: shape (K, n)."""
        ...
    @property
    def status(self) -> Literal["completed", "diverging", "diverged"]: ...
    @property
    def recorded(self) -> list[int]:
        """The iterations whose traces were kept."""
        ...
    @property
    def warnings(self) -> list[str]:
        """What the run noticed that is not an error."""
        ...
    @property
    def defaults(self) -> dict[str, str]:
        """The values decided for the arm (key → where from)."""
        ...
    def summary(self) -> dict[str, Any]:
        """summary.json, as a dict."""
        ...
    def summary_json(self) -> str:
        """summary.json's text, byte for byte."""
        ...
    def trace(self, k: int) -> dict[str, _Array]:
        """Recorded iteration k: `t` (N+1,) and (N+1, n) arrays `q`, `q_d`, `qd`, `e`, `de`,
        `tau`, `demand`, `dhat`, `d`. `KeyError` for an iteration not recorded."""
        ...
    def write(self, out: _Path, plots: bool = True) -> _Path:
        """Writes the command line's result set for this run into the folder `out`."""
        ...

def run(
    scenario: Scenario,
    law: Law | None = None,
    *,
    trace_every: int | None = None,
    dhat_check: Literal["sparse", "every", "off"] = "sparse",
) -> Result:
    """Runs the scenario on its plant, as `mj_ilc --config FILE` does; with `law`, that law
    learns in place of the scenario's. The GIL is released while the loop runs."""
    ...

def arm_info(path: _Path) -> dict[str, Any]:
    """The arm of an MJCF or URDF file as the tool drives it."""
    ...

def lifted(
    scenario: Scenario,
    *,
    leads: Sequence[int] = ...,
    horizon: int = 1000,
    low: float = 0.1,
    high: float = 1000.0,
    tolerance: float = 0.01,
    points: int = 17,
    measure: bool = False,
) -> dict[str, Any]:
    """The lifted system's prediction, as `mj_ilc lifted` makes it (lifted.json's content)."""
    ...

def learn(
    scenario: Scenario,
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    dhat: npt.ArrayLike | None = None,
    carried: Any = None,
) -> dict[str, Any]:
    """One learning step from a trial's q and q̇, as `mj_ilc learn` makes it: `dhat` (the
    next feed-forward), `trial_rms_error`, `predicted`, `gate`, `limits`, `carried`,
    `notice`."""
    ...

def identify(
    model: _Path,
    logs: Sequence[_Path],
    *,
    validate: _Path | None = None,
    window: float = 0.05,
    out: _Path | None = None,
) -> dict[str, Any]:
    """The nominal model identified from trial logs, as `mj_ilc identify` does
    (identification.json's content); with `out`, the folder it writes."""
    ...
