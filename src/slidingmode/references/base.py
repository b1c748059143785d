"""The reference interface: a signal r(t) and its first three derivatives.

A reference writes ``r = (r, r', r'', r''')`` at time ``t`` through its compiled
``core(t, p, r)``; schemes subtract it from the estimates to form tracking errors.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import numpy as np

from slidingmode.block import Block, as_params

N_DERIVATIVES = 4  # r and three derivatives: enough for relative degree 3


class Reference(Block):
    """Base class of references."""

    core: ClassVar[Callable[..., None]]

    def __init__(self, *, params: Sequence[float], **config: Any) -> None:
        super().__init__(**config)
        self.params = as_params(params)

    def __call__(self, t: float) -> np.ndarray:
        """``(r, r', r'', r''')`` at time ``t``."""
        r = np.zeros(N_DERIVATIVES)
        type(self).core(float(t), self.params, r)
        return r
