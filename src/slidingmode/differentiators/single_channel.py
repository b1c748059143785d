"""Differentiators of one measured channel: the shared naming and channel handling.

A differentiator of order ``n`` reads channel ``c`` of the measurement vector
``y`` and writes ``z = (z_0, z_1, ..., z_n, y)``: the estimates of the signal
and of its ``n`` derivatives, named ``<name>_d0 ... <name>_dn`` after the
measured channel, followed by every measured channel unchanged, the
differentiated one included, so that a scheme reads the measurement itself
where it needs the signal (a sensor's position, say) and the estimates for its
derivatives. Every core of this package keeps the channel index in
``params[0]``.
"""

from __future__ import annotations

from typing import Any

from numpy.typing import ArrayLike

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.differentiators.base import Estimator
from slidingmode.errors import ParameterError

CHANNEL = 0  # params[CHANNEL] is the index of the differentiated channel


@compiled
def copy_measurements(y, z, first):
    """Write every channel of ``y`` into ``z[first:]``, in order."""
    for c in range(y.size):
        if first + c < z.size:
            z[first + c] = y[c]


class Differentiator(Estimator):
    """Base of the differentiators: order ``n``, differentiated ``channel``, output names.

    Parameters
    ----------
    order : int
        Number of derivatives estimated; ``z[i]`` estimates ``y^(i)``, ``i = 0..order``.
    channel : int
        Index of the measured channel that is differentiated.
    params : array_like
        The core's parameters; ``params[0]`` must be the channel.
    state_size : int
        Length of the core's state array.
    """

    def __init__(self, *, order: int, channel: int, params: ArrayLike, state_size: int,
                 **config: Any) -> None:
        super().__init__(params=params, state_size=state_size, order=order, channel=channel,
                         **config)
        self.order = order
        self.channel = channel
        # the scalar design API: one signal "y" (channels y0, y1, ... when channel > 0)
        self.bind(("y",) if channel == 0 else tuple(f"y{c}" for c in range(channel + 1)))

    @staticmethod
    def check_channel(channel: object) -> int:
        """``channel`` as a non-negative int, or raise naming it."""
        return validation.integer("channel", channel, minimum=0)

    def bind(self, measured: tuple[str, ...]) -> tuple[str, ...]:
        """Names ``(y_d0, y_d1, ..., y_dn, *measured)`` for the measured names ``measured``
        (``y`` the differentiated channel's name)."""
        if self.channel >= len(measured):
            raise ParameterError(
                f"channel={self.channel} must be < {len(measured)}, the number of measured "
                f"channels ({', '.join(measured)})")
        name = measured[self.channel]
        estimates = tuple(f"{name}_d{i}" for i in range(self.order + 1))
        self.output_names = (*estimates, *measured)
        return self.output_names
