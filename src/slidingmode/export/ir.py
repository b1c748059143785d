"""The typed intermediate form of translated cores: what a back end (C, a lock-step
ensemble engine) emits from, independent of Python's syntax.

Every value has one of five types: ``FLOAT`` (float64), ``INT`` (int64), ``BOOL``,
``ARRAY`` (a one-dimensional float64 view: a pointer and a length) and tuples of
scalars (a helper's several results). Operands are cast explicitly
(:class:`Cast`), so a back end never has to know numba's promotion rules; each
:class:`Function` is one specialisation of a Python function to the types of its
arguments, as numba compiles one per signature.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Type:
    """A value's type: ``kind`` is float, int, bool, array, void, tuple or unknown."""

    kind: str
    items: tuple[Type, ...] = ()

    def __str__(self) -> str:
        if self.kind == "tuple":
            return "tuple(" + ", ".join(map(str, self.items)) + ")"
        return self.kind

    @property
    def named(self) -> str:
        """The type with its article, for messages: ``an array``, ``a float``."""
        return f"{'an' if str(self)[0] in 'aeiou' else 'a'} {self}"

    @property
    def scalar(self) -> bool:
        return self.kind in ("float", "int", "bool")


FLOAT = Type("float")
INT = Type("int")
BOOL = Type("bool")
ARRAY = Type("array")
VOID = Type("void")
#: the type of a name read before the pass that assigns it (type inference runs to a fixpoint)
UNKNOWN = Type("unknown")

_RANK = {"bool": 0, "int": 1, "float": 2}


def tuple_of(items: tuple[Type, ...]) -> Type:
    """The tuple type of ``items`` (scalars)."""
    return Type("tuple", items)


def unify(a: Type, b: Type) -> Type | None:
    """numba's unification of two types: bool < int < float; None when they do not meet."""
    if a == UNKNOWN:
        return b
    if b == UNKNOWN or a == b:
        return a
    if a.scalar and b.scalar:
        return a if _RANK[a.kind] > _RANK[b.kind] else b
    if a.kind == b.kind == "tuple" and len(a.items) == len(b.items):
        items = tuple(unify(x, y) for x, y in zip(a.items, b.items, strict=True))
        return None if None in items else tuple_of(items)  # type: ignore[arg-type]
    return None


# ---------------------------------------------------------------- expressions


@dataclass(frozen=True)
class Expr:
    """Base of expressions; ``type`` is the value's type."""

    type: Type


@dataclass(frozen=True)
class Const(Expr):
    """A literal (a number in the source or a module constant)."""

    value: float | int | bool


@dataclass(frozen=True)
class Var(Expr):
    """A parameter or local variable."""

    name: str


@dataclass(frozen=True)
class Load(Expr):
    """``array[index]``; a negative index counts from the end, as numba's does."""

    array: Expr
    index: Expr


@dataclass(frozen=True)
class Slice(Expr):
    """``array[lo:hi]``, a view, with Python's clamping; None for an omitted bound."""

    array: Expr
    lo: Expr | None
    hi: Expr | None


@dataclass(frozen=True)
class Size(Expr):
    """``array.size`` (``len(array)``)."""

    array: Expr


@dataclass(frozen=True)
class Unary(Expr):
    """``neg``, ``pos`` or ``not`` of one operand."""

    op: str
    operand: Expr


@dataclass(frozen=True)
class Pair(Expr):
    """Base of the operators of two operands."""

    op: str
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Binary(Pair):
    """``+ - * / // % **`` on operands cast to a common type.

    The one exception is ``**`` of a float by an int, numba's exponentiation by
    squaring; ``/`` is always on floats, ``//`` and ``%`` follow Python's signs.
    """


@dataclass(frozen=True)
class Compare(Pair):
    """``< <= > >= == !=`` of operands cast to a common type (ordered: false with NaN,
    except ``!=``)."""


@dataclass(frozen=True)
class Logic(Pair):
    """Short-circuit ``and`` / ``or`` of two booleans."""


@dataclass(frozen=True)
class Select(Expr):
    """``then if cond else orelse``."""

    cond: Expr
    then: Expr
    orelse: Expr


@dataclass(frozen=True)
class Cast(Expr):
    """``value`` converted to ``type`` (float to int truncates, as ``int()`` does)."""

    value: Expr


@dataclass(frozen=True)
class Call(Expr):
    """A call of another translated function, by its unique name."""

    function: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Intrinsic(Expr):
    """A function of the language: ``math.*``, ``abs``, ``min``, ``max`` (see
    :mod:`slidingmode.export.intrinsics`)."""

    name: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class MakeTuple(Expr):
    """A tuple of scalars (a helper's several results)."""

    items: tuple[Expr, ...]


@dataclass(frozen=True)
class TupleItem(Expr):
    """Item ``index`` of a tuple value."""

    value: Expr
    index: int


# ---------------------------------------------------------------- statements


@dataclass(frozen=True)
class Stmt:
    """Base of statements; ``line`` is the source line it comes from."""

    line: int


@dataclass(frozen=True)
class Assign(Stmt):
    """``target = value``; the target is a variable or an array element."""

    target: Var | Load
    value: Expr


@dataclass(frozen=True)
class AugAssign(Stmt):
    """``target op= value``."""

    target: Var | Load
    op: str
    value: Expr


@dataclass(frozen=True)
class Unpack(Stmt):
    """``a, b, ... = value`` for a tuple value; a None target is ``_`` (ignored)."""

    targets: tuple[Var | Load | None, ...]
    value: Expr


@dataclass(frozen=True)
class If(Stmt):
    cond: Expr
    body: tuple[Stmt, ...]
    orelse: tuple[Stmt, ...]


@dataclass(frozen=True)
class ForRange(Stmt):
    """``for var in range(start, stop, step)``; ``step`` is a literal, the bounds
    are evaluated once, and assigning ``var`` in the body does not change the
    iteration (Python's semantics)."""

    var: Var
    start: Expr
    stop: Expr
    step: int
    body: tuple[Stmt, ...]


@dataclass(frozen=True)
class While(Stmt):
    cond: Expr
    body: tuple[Stmt, ...]


@dataclass(frozen=True)
class Return(Stmt):
    value: Expr | None


@dataclass(frozen=True)
class Break(Stmt):
    pass


@dataclass(frozen=True)
class Continue(Stmt):
    pass


@dataclass(frozen=True)
class ExprStmt(Stmt):
    """An expression evaluated for its effect (a call)."""

    value: Expr


# ---------------------------------------------------------------- functions


@dataclass
class Function:
    """One specialisation of a compiled Python function to its argument types.

    ``writes`` holds the indices of the array parameters the function writes,
    itself or through the functions it calls; ``origin`` is ``file:line
    module.qualname`` for comments and messages.
    """

    name: str
    origin: str
    params: tuple[Var, ...]
    locals: tuple[Var, ...]
    returns: Type
    body: tuple[Stmt, ...]
    writes: frozenset[int] = frozenset()


@dataclass
class Program:
    """Translated functions, callees before callers, and the entry points by role."""

    functions: dict[str, Function] = field(default_factory=dict)
    entries: dict[str, str] = field(default_factory=dict)

    def entry(self, role: str) -> Function:
        return self.functions[self.entries[role]]


# ---------------------------------------------------------------- analyses


def statements(body: tuple[Stmt, ...]) -> list[Stmt]:
    """Every statement of ``body``, nested ones included, in source order."""
    out: list[Stmt] = []
    for stmt in body:
        out.append(stmt)
        if isinstance(stmt, If):
            out += statements(stmt.body) + statements(stmt.orelse)
        elif isinstance(stmt, ForRange | While):
            out += statements(stmt.body)
    return out


def expressions(expr: Expr) -> list[Expr]:
    """``expr`` and every expression inside it."""
    out = [expr]
    for value in vars(expr).values():
        if isinstance(value, Expr):
            out += expressions(value)
        elif isinstance(value, tuple):
            for item in value:
                if isinstance(item, Expr):
                    out += expressions(item)
    return out


def statement_expressions(stmt: Stmt) -> list[Expr]:
    """The expressions a statement evaluates (targets included), not those of nested
    statements."""
    out: list[Expr] = []
    for name, value in vars(stmt).items():
        if name in ("body", "orelse"):
            continue
        items = value if isinstance(value, tuple) else (value,)
        for item in items:
            if isinstance(item, Expr):
                out += expressions(item)
    return out


def written_params(func: Function, program: Program) -> frozenset[int]:
    """Indices of the array parameters ``func`` writes: by storing into them or into a
    view of them, or by passing them to a function that writes that parameter."""
    index = {p.name: i for i, p in enumerate(func.params) if p.type == ARRAY}
    views: dict[str, set[int]] = {name: {i} for name, i in index.items()}

    def roots(expr: Expr) -> set[int]:
        if isinstance(expr, Var):
            return views.get(expr.name, set())
        if isinstance(expr, Slice):
            return roots(expr.array)
        if isinstance(expr, Select):
            return roots(expr.then) | roots(expr.orelse)
        return set()

    every = statements(func.body)
    for _ in range(len(every) + 1):  # views of views: until nothing is added
        grown = False
        for stmt in every:
            if (isinstance(stmt, Assign) and isinstance(stmt.target, Var)
                    and stmt.target.type == ARRAY):
                new = roots(stmt.value) - views.setdefault(stmt.target.name, set())
                if new:
                    views[stmt.target.name] |= new
                    grown = True
        if not grown:
            break
    written: set[int] = set()
    for stmt in every:
        if isinstance(stmt, Assign | AugAssign) and isinstance(stmt.target, Load):
            written |= roots(stmt.target.array)
        if isinstance(stmt, Unpack):
            for target in stmt.targets:
                if isinstance(target, Load):
                    written |= roots(target.array)
        for expr in statement_expressions(stmt):
            if isinstance(expr, Call):
                callee = program.functions[expr.function]
                for i in callee.writes:
                    written |= roots(expr.args[i])
    return frozenset(written)
