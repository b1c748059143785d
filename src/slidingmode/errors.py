"""Exceptions and warnings shared by every part of the package."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from slidingmode.sim.result import SimResult


class SlidingModeError(Exception):
    """Base class of every error raised on purpose by slidingmode."""


class ParameterError(SlidingModeError, ValueError):
    """A parameter breaks a hard constraint (a gain that is not positive, ...).

    The message names the parameter, its value and the condition it breaks.
    """


class ConfigError(SlidingModeError, ValueError):
    """A run configuration (TOML) is malformed or names an unknown block."""


class BlockError(SlidingModeError, TypeError):
    """A block is written wrongly: a missing core, a core of the wrong arity, or a
    core that reads or writes outside its arrays, leaves an output unwritten,
    returns a value, differs between its compiled and Python versions or fails
    to compile.

    The message names the block, the core, the array and the index.
    """


class UnknownBlockError(ConfigError, KeyError):
    """A registry lookup for an id that is not registered."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class TheoremConditionWarning(UserWarning):
    """Gains break a theorem's sufficient condition: convergence is not guaranteed."""


class SimulationDiverged(SlidingModeError, RuntimeError):
    """A state became non-finite or left its divergence limit.

    Attributes
    ----------
    time : float
        Time of the integration step at which the state left its limit.
    state : str
        Name of the offending state.
    value : float
        Its value at that step.
    limit : float
        The divergence limit on ``|state|`` (inf when none was set).
    result : SimResult
        The trajectory recorded up to the divergence.
    """

    def __init__(self, time: float, state: str, value: float, limit: float,
                 result: SimResult | Any) -> None:
        self.time = time
        self.state = state
        self.value = value
        self.limit = limit
        self.result = result
        if value != value or abs(value) == float("inf"):
            why = f"became non-finite ({value})"
        else:
            why = f"={value:.6g} left its limit |{state}| <= {limit:.6g}"
        super().__init__(
            f"simulation diverged at t={time:.6g} s: state {state} {why}; "
            "the partial result is in .result"
        )
