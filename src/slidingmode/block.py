"""The shape shared by every block of the loop: declared parameters, packed arrays, cores.

A block keeps its numbers in two float64 arrays, ``params`` (packed once from
the declared parameters, :mod:`slidingmode.params`) and ``state`` (changed by
each step), and its mathematics in compiled functions over those arrays, its
*cores*. The Python methods of a block call the same cores, so the simulator,
a real-time loop on hardware and the tests all run one source of the
mathematics.

Construction is one path for every block::

    Block(**values)  ->  validate each declared Param  ->  setup()  ->  params = pack()

``setup`` is where a subclass checks relations between parameters, warns about
a theorem's unmet condition and computes derived values; ``pack`` lays out the
array the cores read. Blocks are immutable: ``replace(**changes)`` builds a
changed copy through the same path.

Every kind of block (plant, controller, ...) names the cores it requires with
their arity in :attr:`Block.cores`; a concrete subclass is checked when it is
created (:meth:`Block.check_class`). Intermediate classes say ``abstract=True``
in their class statement.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np
from numba.core.registry import CPUDispatcher

from slidingmode.errors import BlockError, ParameterError
from slidingmode.params import RESERVED, Param, signal_schema, to_json


def as_params(values: Any) -> np.ndarray:
    """A contiguous float64 copy of ``values`` (the layout the cores read)."""
    return np.ascontiguousarray(np.asarray(values, dtype=np.float64).ravel())


def is_compiled(fn: Callable[..., Any]) -> bool:
    """True when ``fn`` is a numba ``@njit`` function that the compiled loop can call."""
    return isinstance(fn, CPUDispatcher)


def python_version(fn: Callable[..., Any]) -> Callable[..., Any]:
    """The plain-Python function behind ``fn`` (itself when it is not compiled)."""
    return fn.py_func if is_compiled(fn) else fn


def core_of(cls: type, name: str) -> Callable[..., Any] | None:
    """The core ``name`` of the block class ``cls``: the one rule for looking cores up.

    A core is a class attribute, given as ``staticmethod(fn)``, as a compiled
    function, or as a plain function defined in the class body (none of them
    takes ``self``). Returns None when the class has no such attribute.
    """
    for klass in cls.__mro__:
        if name in vars(klass):
            attr = vars(klass)[name]
            return attr.__func__ if isinstance(attr, staticmethod) else attr
    return None


def _arity(fn: Callable[..., Any]) -> int | None:
    try:
        sig = inspect.signature(python_version(fn))
    except (TypeError, ValueError):
        return None
    kinds = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
    return sum(1 for p in sig.parameters.values() if p.kind in kinds)


class Block:
    """Base of every block: declared parameters, an id, and the cores of its kind.

    Class attributes
    ----------------
    id : str
        The registered id ("" for a block that is not registered).
    parameters : mapping of str to Param
        Every declared parameter, in declaration order (base classes first).
    cores : mapping of str to int
        The cores a concrete block of this kind must have, with their number of
        arguments (set by each kind's base class).
    """

    id: ClassVar[str] = ""
    parameters: ClassVar[Mapping[str, Param]] = MappingProxyType({})
    cores: ClassVar[Mapping[str, int]] = MappingProxyType({})
    abstract: ClassVar[bool] = True

    def __init_subclass__(cls, *, abstract: bool = False, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        declared: dict[str, Param] = {}
        for klass in reversed(cls.__mro__):
            declared.update({n: v for n, v in vars(klass).items() if isinstance(v, Param)})
        clash = sorted(set(declared) & RESERVED)
        if clash:
            raise BlockError(f"{cls.__qualname__}.{clash[0]}: a parameter cannot be named "
                             f"{clash[0]!r} (reserved: {', '.join(sorted(RESERVED))})")
        cls.parameters = MappingProxyType(declared)
        cls.abstract = abstract
        cls.__signature__ = inspect.Signature([  # type: ignore[attr-defined]
            inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY,
                              default=inspect.Parameter.empty if p.required else p.default)
            for n, p in declared.items()])
        if not abstract:
            cls.check_class()

    @classmethod
    def check_class(cls) -> None:
        """Refuse a concrete block class without the cores of its kind at the right arity.

        Subclasses of each kind extend it with the names they need (a plant's
        states, ...). Raises :class:`~slidingmode.errors.BlockError`.
        """
        for name, n_args in cls.cores.items():
            fn = core_of(cls, name)
            if fn is None:
                raise BlockError(f"{cls.__qualname__} has no {name}: a {cls.kind()} needs "
                                 f"{name} with {n_args} arguments (see docs/extending.md)")
            if not callable(fn):
                raise BlockError(f"{cls.__qualname__}.{name}={fn!r} must be a function of "
                                 f"{n_args} arguments")
            got = _arity(fn)
            if got is not None and got != n_args:
                raise BlockError(f"{cls.__qualname__}.{name} takes {got} arguments; a "
                                 f"{cls.kind()}'s {name} takes {n_args}: "
                                 f"{cls.core_signature(name)}")

    @classmethod
    def kind(cls) -> str:
        """The kind of block (``"plant"``, ``"controller"``, ...): the first base below Block."""
        for klass in cls.__mro__:
            if Block in klass.__bases__:
                return klass.__name__.lower()
        return "block"

    @classmethod
    def core_signature(cls, name: str) -> str:
        """``name(arguments)`` as the kind's base class documents it."""
        return f"{name}{cls.core_arguments.get(name, '(...)')}"

    #: each core's arguments, for messages (set by the kinds)
    core_arguments: ClassVar[Mapping[str, str]] = MappingProxyType({})

    def __init__(self, **values: Any) -> None:
        cls = type(self)
        if cls.abstract:
            raise TypeError(f"{cls.__qualname__} is an abstract block class; subclass it")
        unknown = [n for n in values if n not in cls.parameters]
        if unknown:
            raise ParameterError(
                f"{cls.__qualname__} has no parameter {', '.join(map(repr, unknown))}; it "
                f"accepts {', '.join(cls.parameters) or 'none'}")
        bound: dict[str, Any] = {}
        for name, decl in cls.parameters.items():
            if name in values:
                bound[name] = decl.validate(values[name])
            elif decl.required:
                raise ParameterError(f"{name} is required: {decl.meaning}"
                                     + (f" ({decl.check.text})" if decl.check.text else ""))
            else:
                bound[name] = decl.default
        self._values = bound
        self.setup()
        self.params = as_params(self.pack())

    def setup(self) -> None:
        """Check relations between parameters and compute derived values (optional).

        Called once the declared values are validated, before :meth:`pack`.
        Raise :class:`~slidingmode.errors.ParameterError` naming the parameters;
        warn with :func:`slidingmode.validation.sufficient` for a theorem's
        condition; normalise a value with :meth:`settle`.
        """

    def settle(self, **values: Any) -> None:
        """Replace declared values by their normal form, from :meth:`setup` only
        (a named gain set by its numbers, say): ``config`` then holds them."""
        for name, value in values.items():
            if name not in type(self).parameters:
                raise KeyError(name)
            self._values[name] = value

    def pack(self) -> Any:
        """The float64 array the cores read, as a sequence of numbers.

        The default packs every declared parameter in order: numbers as they
        are, booleans as 0/1, a choice (:func:`~slidingmode.params.one_of`) as
        the index of its option and None as NaN. Override it for other layouts.
        """
        out: list[float] = []
        for name, decl in type(self).parameters.items():
            value = self._values[name]
            if value is None:
                out.append(float("nan"))
            elif isinstance(value, str) and value in decl.check.options:
                out.append(float(decl.check.options.index(value)))
            elif isinstance(value, bool | int | float | np.number):
                out.append(float(value))
            else:
                raise BlockError(f"{type(self).__qualname__}.pack: parameter {name}={value!r} "
                                 "is not a number; override pack() to lay it out")
        return out

    @property
    def config(self) -> Mapping[str, Any]:
        """Every declared parameter's value, as JSON data: ``type(block)(**config)``
        rebuilds the block (stored in result sidecars)."""
        return {n: to_json(v) for n, v in self._values.items()}

    def replace(self, **changes: Any) -> Block:
        """A copy with ``changes`` applied, validated and packed like a new block."""
        return type(self)(**{**self._values, **changes})

    @classmethod
    def schema(cls) -> dict[str, dict[str, Any]]:
        """Each parameter's declaration as JSON: meaning, unit, constraint, default."""
        return {n: p.schema() for n, p in cls.parameters.items()}

    #: the class attributes that name this kind's signals (a plant's states, ...)
    signal_groups: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def signals(cls) -> dict[str, list[dict[str, str]]]:
        """Each group of named signals (``state_names``, ``info_names``, ...) as JSON:
        every name with its meaning and unit (:class:`~slidingmode.params.Signal`)."""
        return {group: [signal_schema(n) for n in getattr(cls, group)]
                for group in cls.signal_groups}

    def __repr__(self) -> str:
        shown = {n: v for n, v in self._values.items()
                 if type(self).parameters[n].required or v != type(self).parameters[n].default}
        args = ", ".join(f"{k}={v!r}" for k, v in shown.items())
        return f"{type(self).__qualname__}({args})"
