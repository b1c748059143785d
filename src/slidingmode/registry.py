"""The registry of blocks: controllers, estimators, plants, references,
schemes and experiments, each keyed by the id used in configs and the CLI.

An id is one of

- a registered id (``"twisting"``): modules register their classes with
  :func:`register`; importing :mod:`slidingmode` imports every subpackage, so
  the package's blocks are all there;
- the name of an entry point of the group ``slidingmode.blocks`` (an installed
  package's ``pyproject.toml``: ``[project.entry-points."slidingmode.blocks"]``
  ``duffing = "mypkg.plants:Duffing"``); the kind follows from the class's base.
  Entry points are loaded on the first look-up of an id that is not registered,
  and by :func:`ids` and :func:`entries`;
- ``"package.module:ClassName"``: the module is imported (as Python's
  ``import`` would, from ``sys.path`` as it is) and the class must subclass the
  kind's base class. Naming a module runs its code, as importing it would.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import pkgutil
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any, TypeVar

from slidingmode.errors import UnknownBlockError

KINDS = ("controller", "estimator", "plant", "reference", "scheme", "experiment")

#: the base class every block of a kind subclasses, as "module:Class"
BASES = {
    "controller": "slidingmode.controllers.base:Controller",
    "estimator": "slidingmode.differentiators.base:Estimator",
    "plant": "slidingmode.plants.base:Plant",
    "reference": "slidingmode.references.base:Reference",
    "scheme": "slidingmode.schemes.base:Scheme",
}

ENTRY_POINT_GROUP = "slidingmode.blocks"

_REGISTRY: dict[str, dict[str, Any]] = {kind: {} for kind in KINDS}

# Kinds whose package is imported on first look-up rather than with slidingmode:
# the experiments pull in matplotlib, which a simulation does not need.
_LAZY = {"experiment": "slidingmode.experiments"}

# entry points are read once per process; the names of those that failed to load,
# with the reason, answer a later look-up of that name
_entry_points_loaded = False
_BROKEN: dict[str, str] = {}

T = TypeVar("T")


def _table(kind: str) -> dict[str, Any]:
    if kind not in _REGISTRY:
        raise UnknownBlockError(f"kind={kind!r} must be one of {', '.join(KINDS)}")
    if kind in _LAZY:
        importlib.import_module(_LAZY.pop(kind))
    return _REGISTRY[kind]


def _qualified(obj: Any) -> str:
    return f"{obj.__module__}:{obj.__qualname__}"


def register(kind: str, id: str) -> Callable[[T], T]:
    """Class (or function) decorator that registers ``obj`` as ``kind`` ``id``.

    Registering a class again under its id is allowed: a class of the same module
    and qualified name (a notebook cell run twice) replaces the one registered.
    A different class under a registered id raises ``ValueError`` naming both.
    """
    if kind not in _REGISTRY:
        raise ValueError(f"kind={kind!r} must be one of {KINDS}")

    def decorate(obj: T) -> T:
        table = _REGISTRY[kind]
        held = table.get(id)
        if held is not None and held is not obj and _qualified(held) != _qualified(obj):
            raise ValueError(f"{kind} id {id!r} is registered to {_qualified(held)}; "
                             f"cannot register {_qualified(obj)} under it (choose another id)")
        table[id] = obj
        try:
            obj.id = id  # type: ignore[attr-defined]
        except (AttributeError, TypeError):
            pass
        return obj

    return decorate


def base_class(kind: str) -> type:
    """The class every block of ``kind`` subclasses (:data:`BASES`)."""
    if kind not in BASES:
        raise UnknownBlockError(f"kind={kind!r} has no base class; block kinds are "
                                f"{', '.join(BASES)}")
    module, name = BASES[kind].split(":")
    return getattr(importlib.import_module(module), name)


def search_folder(folder: str | Path) -> None:
    """Let ``"module:Class"`` ids find the modules in ``folder``, a run file's folder.

    Python runs a script with the script's folder first on ``sys.path``; a run
    file that names ``"duffing_blocks:Duffing"`` finds ``duffing_blocks.py``
    beside it the same way. The folder is added once, first.
    """
    entry = str(Path(folder).resolve())
    if entry not in sys.path:
        sys.path.insert(0, entry)


def import_class(kind: str, path: str) -> type:
    """The class named ``"package.module:ClassName"``, checked to be a ``kind`` block.

    Raises :class:`~slidingmode.errors.UnknownBlockError` naming the id when the
    module cannot be imported, has no such class, or the class is not a ``kind``.
    """
    module_name, _, qualname = path.partition(":")
    if not module_name or not qualname:
        raise UnknownBlockError(f"{kind} id {path!r} must be 'package.module:ClassName'")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise UnknownBlockError(f"{kind} id {path!r}: cannot import module {module_name!r} "
                                f"({exc}); it is looked up beside the run file, then on "
                                "sys.path as Python's import does: install its package or "
                                "add its folder to PYTHONPATH") from None
    obj: Any = module
    for part in qualname.split("."):
        if not hasattr(obj, part):
            raise UnknownBlockError(f"{kind} id {path!r}: module {module_name!r} has no "
                                    f"{qualname!r} (a class must be defined at the top level "
                                    "of its module to be named)")
        obj = getattr(obj, part)
    base = base_class(kind)
    if not (isinstance(obj, type) and issubclass(obj, base)):
        what = _kind_of(obj) or ("class" if isinstance(obj, type) else type(obj).__name__)
        raise UnknownBlockError(f"{kind} id {path!r}: {qualname} is a {what}, not a {kind} "
                                f"(a {kind} subclasses {base.__module__}.{base.__qualname__})")
    return obj


def _kind_of(cls: Any) -> str | None:
    """The block kind whose base class ``cls`` subclasses, or None."""
    if isinstance(cls, type):
        for kind in BASES:
            if issubclass(cls, base_class(kind)):
                return kind
    return None


def load_entry_points() -> None:
    """Register the blocks of the entry-point group ``slidingmode.blocks``, once.

    An entry point ``name = "module:Class"`` registers ``Class`` as ``name``
    under the kind of its base class. One that cannot be loaded, is not a
    block, or names a registered id of another class is skipped with a warning;
    a look-up of its name then raises with the reason.
    """
    global _entry_points_loaded
    if _entry_points_loaded:
        return
    _entry_points_loaded = True
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        dist = getattr(ep.dist, "name", "an unknown distribution")
        where = f"entry point {ep.name} = {ep.value!r} of {dist}"
        try:
            cls = ep.load()
        except Exception as exc:  # any error of a third-party import is reported, not fatal
            _BROKEN[ep.name] = f"{where} cannot be loaded ({type(exc).__name__}: {exc})"
        else:
            kind = _kind_of(cls)
            if kind is None:
                _BROKEN[ep.name] = (f"{where} is not a block class: it must subclass one of "
                                    f"{', '.join(v.replace(':', '.') for v in BASES.values())}")
            else:
                try:
                    register(kind, ep.name)(cls)
                except ValueError as exc:
                    _BROKEN[ep.name] = f"{where}: {exc}"
        if ep.name in _BROKEN:
            warnings.warn(_BROKEN[ep.name] + "; skipped", stacklevel=2)


def get(kind: str, id: str) -> Any:
    """Return the block ``kind`` ``id``: a registered id, an entry point or "module:Class".

    Raises :class:`~slidingmode.errors.UnknownBlockError` naming the known ids
    (or, for "module:Class", the module or the class that is wrong).
    """
    if ":" in id and kind in BASES:
        return import_class(kind, id)
    table = _table(kind)
    if id not in table:
        load_entry_points()
    if id not in table:
        known = ", ".join(sorted(table)) or "none"
        why = f"; {_BROKEN[id]}" if id in _BROKEN else ""
        or_path = " (or 'package.module:ClassName')" if kind in BASES else ""
        raise UnknownBlockError(f"unknown {kind} {id!r}{why}; known {kind}s: {known}{or_path}")
    return table[id]


def id_of(kind: str, cls: type) -> str:
    """The id that names ``cls`` in a run file and a result's sidecar.

    A block of this package registered under ``cls.id`` keeps that id; any other
    class (a user's block, registered or not) is named ``"module:QualifiedName"``,
    which :func:`get` imports in any process where the module can be imported.
    """
    registered = getattr(cls, "id", "")
    inside = cls.__module__ == "slidingmode" or cls.__module__.startswith("slidingmode.")
    if inside and registered and _REGISTRY[kind].get(registered) is cls:
        return registered
    return _qualified(cls)


def ids(kind: str) -> list[str]:
    """Sorted ids registered under ``kind``, entry points included."""
    load_entry_points()
    return sorted(_table(kind))


def summary(obj: Any) -> str:
    """First paragraph of the docstring of a registered block, on one line."""
    doc = (obj.__doc__ or "").strip()
    return " ".join(doc.split("\n\n")[0].split())


def entries() -> list[tuple[str, str, str]]:
    """Every registered ``(kind, id, one-line summary)``, entry points included."""
    return [(kind, i, summary(_table(kind)[i])) for kind in KINDS for i in ids(kind)]


def import_submodules(package: str) -> list[ModuleType]:
    """Import every module of ``package`` so that their blocks register themselves.

    Subpackages call this from their ``__init__``: adding a module is enough to
    add its blocks, with no list to keep in step.
    """
    pkg = importlib.import_module(package)
    return [importlib.import_module(f"{package}.{m.name}")
            for m in pkgutil.iter_modules(pkg.__path__) if not m.name.startswith("_")]
