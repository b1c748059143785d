"""The reference interface: a signal r(t) and its first three derivatives.

A reference writes ``r = (r, r', r'', r''')`` at time ``t`` through its compiled
``core(t, p, r)``; schemes subtract it from the estimates to form tracking errors.
"""

from __future__ import annotations

from collections.abc import Callable
from types import MappingProxyType
from typing import ClassVar

import numpy as np

from slidingmode.block import Block

N_DERIVATIVES = 4  # r and three derivatives: enough for relative degree 3


class Reference(Block, abstract=True):
    """Base class of references; subclasses declare their parameters and ``core``."""

    core: ClassVar[Callable[..., None]]
    cores = MappingProxyType({"core": 3})
    core_arguments = MappingProxyType({"core": "(t, p, r)"})

    def __call__(self, t: float) -> np.ndarray:
        """``(r, r', r'', r''')`` at time ``t``."""
        r = np.zeros(N_DERIVATIVES)
        type(self).core(float(t), self.params, r)
        return r
