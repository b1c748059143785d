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

from slidingmode.compiled import compiled
from slidingmode.differentiators.base import Estimator
from slidingmode.errors import ParameterError
from slidingmode.params import Param, positive, whole

CHANNEL = 0  # params[CHANNEL] is the index of the differentiated channel


@compiled
def copy_measurements(y, z, first):
    """Write every channel of ``y`` into ``z[first:]``, in order."""
    for c in range(y.size):
        if first + c < z.size:
            z[first + c] = y[c]


class Differentiator(Estimator, abstract=True):
    """Base of the differentiators: order ``n``, differentiated ``channel``, output names.

    ``z[i]`` estimates ``y^(i)`` for ``i = 0..order``; the core's ``params[0]``
    must be the channel.
    """

    Te = Param("sampling period", unit="s", check=positive)
    order = Param("number of derivatives n estimated", default=1, check=whole(1))
    channel = Param("index of the measured channel that is differentiated", default=0,
                    check=whole(0))

    def __init__(self, **values: Any) -> None:
        super().__init__(**values)
        # the scalar design API: one signal "y" (channels y0, y1, ... when channel > 0)
        self.bind(("y",) if self.channel == 0 else tuple(f"y{c}" for c in range(self.channel + 1)))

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
