"""References r(t) with their first three derivatives (base.Reference).

Every module here is imported on package import, so its blocks register themselves.
"""

from slidingmode.references.base import N_DERIVATIVES, Reference
from slidingmode.references.electropneumatic_benchmark import ElectropneumaticBenchmark
from slidingmode.references.sines import Sines
from slidingmode.references.square import Square
from slidingmode.registry import import_submodules

import_submodules(__name__)

__all__ = ["N_DERIVATIVES", "ElectropneumaticBenchmark", "Reference", "Sines", "Square"]
