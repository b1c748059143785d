"""The registry of blocks: controllers, differentiators, plants, references,
schemes and experiments, each keyed by the id used in configs and the CLI.

Modules register their classes with :func:`register`; importing
:mod:`slidingmode` imports every subpackage, so the registry is complete.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from types import ModuleType
from typing import Any, TypeVar

from slidingmode.errors import UnknownBlockError

KINDS = ("controller", "estimator", "plant", "reference", "scheme", "experiment")

_REGISTRY: dict[str, dict[str, Any]] = {kind: {} for kind in KINDS}

# Kinds whose package is imported on first look-up rather than with slidingmode:
# the experiments pull in matplotlib, which a simulation does not need.
_LAZY = {"experiment": "slidingmode.experiments"}


def _table(kind: str) -> dict[str, Any]:
    if kind in _LAZY:
        importlib.import_module(_LAZY.pop(kind))
    return _REGISTRY[kind]

T = TypeVar("T")


def register(kind: str, id: str) -> Callable[[T], T]:
    """Class (or function) decorator that registers ``obj`` as ``kind`` ``id``."""
    if kind not in _REGISTRY:
        raise ValueError(f"kind={kind!r} must be one of {KINDS}")

    def decorate(obj: T) -> T:
        table = _REGISTRY[kind]
        if id in table and table[id] is not obj:
            raise ValueError(f"{kind} id {id!r} is registered twice")
        table[id] = obj
        try:
            obj.id = id  # type: ignore[attr-defined]
        except (AttributeError, TypeError):
            pass
        return obj

    return decorate


def get(kind: str, id: str) -> Any:
    """Return the block registered as ``kind`` ``id``, or raise naming the known ids."""
    table = _table(kind)
    if id not in table:
        known = ", ".join(sorted(table)) or "none"
        raise UnknownBlockError(f"unknown {kind} {id!r}; known {kind}s: {known}")
    return table[id]


def ids(kind: str) -> list[str]:
    """Sorted ids registered under ``kind``."""
    return sorted(_table(kind))


def summary(obj: Any) -> str:
    """First paragraph of the docstring of a registered block, on one line."""
    doc = (obj.__doc__ or "").strip()
    return " ".join(doc.split("\n\n")[0].split())


def entries() -> list[tuple[str, str, str]]:
    """Every registered ``(kind, id, one-line summary)``."""
    return [(kind, i, summary(_table(kind)[i])) for kind in KINDS for i in ids(kind)]


def import_submodules(package: str) -> list[ModuleType]:
    """Import every module of ``package`` so that their blocks register themselves.

    Subpackages call this from their ``__init__``: adding a module is enough to
    add its blocks, with no list to keep in step.
    """
    pkg = importlib.import_module(package)
    return [importlib.import_module(f"{package}.{m.name}")
            for m in pkgutil.iter_modules(pkg.__path__) if not m.name.startswith("_")]
