"""Write a module of user blocks into a temporary folder and import it, as a user's file."""

from __future__ import annotations

import importlib
import itertools
import sys
import textwrap
from pathlib import Path
from types import ModuleType

_COUNTER = itertools.count()

HEADER = """
import math

import numpy as np

from slidingmode.compiled import compiled
from slidingmode.controllers.base import Controller
from slidingmode.params import Param, positive, real
from slidingmode.plants.base import Plant
"""


#: a controller that keeps memory outside its state (a module global): not deterministic
HIDDEN_MEMORY = """
CALLS = [0.0]


def counting(t, s, p, st, info, u):
    CALLS[0] += 1.0
    u[0] = -s[0] * CALLS[0]


class Counting(Controller):
    core = staticmethod(counting)
"""


def user_module(folder: Path, body: str) -> ModuleType:
    """Import ``body`` (after the common imports) as a fresh module file in ``folder``."""
    name = f"user_blocks_{next(_COUNTER)}_{folder.name}".replace("-", "_")
    (folder / f"{name}.py").write_text(HEADER + textwrap.dedent(body))
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))
    importlib.invalidate_caches()
    return importlib.import_module(name)
