"""Real time: a sampled controller against a clock, and a UDP link to a plant.

``run(controller, io, duration)`` (:mod:`.runner`) steps a controller on the
absolute deadlines of the monotonic clock and reports per-sample latency,
jitter and deadline misses (:class:`.timing.Timing`); ``io`` reads the
measurement and writes the command. :class:`.udp.UdpIO` is such an ``io``
over UDP, in the packets of :mod:`.packet`; :class:`.plant_server.PlantServer`
is a simulated plant answering it in real time, for hardware-in-the-loop on
one host (:mod:`.hil`, ``slidingmode hil``).
"""

from slidingmode.realtime.runner import run, wait_until
from slidingmode.realtime.timing import Timing
from slidingmode.realtime.udp import UdpIO

__all__ = ["Timing", "UdpIO", "run", "wait_until"]
