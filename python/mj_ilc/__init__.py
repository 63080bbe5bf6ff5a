"""mj_ilc: the DOB-ILC co-simulation on MuJoCo, from Python.

Run the paper's scenario, or any scenario file, at the speed of the command line, and write a
learning law in numpy::

    import mj_ilc
    result = mj_ilc.run(mj_ilc.Scenario())
    result.rms_error            # numpy array, one value per iteration

See docs/guide/python.md.
"""

from typing import Any, Protocol

from ._mj_ilc import (
    MUJOCO_VERSION,
    Result,
    Scenario,
    __version__,
    arm_info,
    identify,
    learn,
    lifted,
    run,
)



class Law(Protocol):
    """A learning law: any object with `update(k, e, de, dhat)` returning the next d̂ as an
    (N+1, n) array. `run(scenario, law=...)` calls it after every iteration k = 1, 2, …, with
    that iteration's tracking error `e` and its rate `de` (rad, rad/s) and the d̂ it ran with
    (N·m), each (N+1, n), one row per sample; an exception raised in it ends the run and is
    raised by `run`. Subclassing it is optional: any object with the method is a law."""

    def update(self, k: int, e: Any, de: Any, dhat: Any) -> Any:
        """The next d̂, shape (N+1, n)."""
        ...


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
