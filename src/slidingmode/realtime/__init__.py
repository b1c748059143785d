"""Real time: a sampled controller against a clock, and a UDP link to a plant.

``run(controller, io, duration)`` (:mod:`.runner`) steps a controller on the
absolute deadlines of the monotonic clock and reports per-sample latency,
jitter and deadline misses (:class:`.timing.Timing`); ``io`` reads the
measurement and writes the command. :class:`.udp.UdpIO` is such an ``io``
over UDP, in the packets of :mod:`.packet`, and :class:`.serial_link.SerialIO`
over a serial line (pyserial), the packets framed on the stream (:mod:`.framing`);
both speak the lockstep of :mod:`.lockstep`; :class:`.plant_server.PlantServer`
is a simulated plant answering it in real time, for hardware-in-the-loop on
one host (:mod:`.hil`, ``slidingmode hil``).
"""

from slidingmode.realtime.runner import run, wait_until
from slidingmode.realtime.serial_link import SerialIO
from slidingmode.realtime.timing import Timing
from slidingmode.realtime.udp import UdpIO

__all__ = ["SerialIO", "Timing", "UdpIO", "run", "wait_until"]
