"""Translate compiled cores into the typed IR: the subset of Python the cores are written in.

The source of each core is its Python function's (``inspect.getsource(fn.py_func)``),
parsed with :mod:`ast`. Calls of other compiled functions (``numerics.sign``, the
switching-gain helpers, a plant's force model, ...) are followed and translated
too, once per signature of argument types, as numba compiles them; module
constants become literals. Types are inferred as numba infers them, simply:
``int(...)``, ``len``, ``.size``, ``range`` counters and integer literals are
int64, comparisons are booleans, anything mixed with a float is a float, and a
variable has the union of the types assigned to it (found by repeating the
pass until the types settle).

The subset: assignments (also augmented and to tuples), ``if``/``elif``/``else``,
``for ... in range(...)`` with a literal step, ``while``, ``break``,
``continue``, ``return`` (of a value, a tuple of values, or nothing); arithmetic,
comparisons, ``and``/``or``/``not`` of booleans, ``x if c else y``; 1-D array
indexing, slicing and ``.size``; the functions of
:mod:`slidingmode.export.intrinsics`. Anything else is refused with an
:class:`UnsupportedCore` naming the construct, the file and the line.

A call of a function that writes an array must be a statement of its own, the
whole value of an assignment or ``return``, or the whole condition of an ``if``
or ``while``: C leaves the order of evaluation inside an expression open, Python
does not.
"""

from __future__ import annotations

import ast
import builtins
import inspect
import itertools
import math
import os
import textwrap
import types
from collections.abc import Callable, Iterable
from typing import Any, ClassVar, NoReturn

import numpy as np
from numba.core.registry import CPUDispatcher

from slidingmode.errors import BlockError
from slidingmode.export import intrinsics as fx
from slidingmode.export import ir
from slidingmode.export.ir import ARRAY, BOOL, FLOAT, INT, UNKNOWN, VOID, Type

MAX_PASSES = 12

# what the message calls a statement or expression that the subset leaves out
CONSTRUCTS = {
    ast.With: "a with statement", ast.Raise: "raise", ast.Try: "try", ast.Assert: "assert",
    ast.FunctionDef: "a nested function", ast.Lambda: "a lambda", ast.Global: "global",
    ast.Nonlocal: "nonlocal", ast.Delete: "del", ast.Import: "import",
    ast.ImportFrom: "import", ast.ListComp: "a list comprehension",
    ast.GeneratorExp: "a generator expression", ast.List: "a list", ast.Dict: "a dict",
    ast.Set: "a set", ast.JoinedStr: "an f-string", ast.NamedExpr: "an assignment expression",
    ast.Starred: "a starred expression", ast.Yield: "yield", ast.Await: "await",
    ast.ClassDef: "a class", ast.Match: "match", ast.DictComp: "a dict comprehension",
    ast.SetComp: "a set comprehension", ast.AsyncFunctionDef: "an async function",
}
ARITHMETIC = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.FloorDiv: "//",
              ast.Mod: "%", ast.Pow: "**"}
COMPARISONS = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==",
               ast.NotEq: "!="}


class UnsupportedCore(BlockError):
    """A core uses a construct that the C export does not translate.

    The message names the construct, the function, its file and line.
    """


def construct_name(node: ast.AST) -> str:
    """How a message names ``node``'s construct."""
    for kind, name in CONSTRUCTS.items():
        if isinstance(node, kind):
            return name
    return f"{type(node).__name__.lower()} `{ast.unparse(node)}`"


def shown_path(path: str) -> str:
    """``path`` relative to the working directory when it lies inside it."""
    rel = os.path.relpath(path)
    return path if rel.startswith("..") else rel


class Translator:
    """Translates compiled functions into one :class:`~slidingmode.export.ir.Program`,
    each once per signature of argument types."""

    def __init__(self) -> None:
        self.program = ir.Program()
        self._done: dict[tuple[Any, tuple[Type, ...]], str] = {}
        self._busy: set[tuple[Any, tuple[Type, ...]]] = set()
        self._used_names: set[str] = set()

    def entry(self, role: str, fn: Callable[..., Any], arg_types: tuple[Type, ...]) -> ir.Function:
        """Translate the core ``fn`` (a compiled function) for the slot ``role``."""
        if not isinstance(fn, CPUDispatcher):
            raise UnsupportedCore(f"the {role} core {fx.describe(fn)} is not a compiled "
                                  "function: only numba-compiled cores export to C")
        func = self.specialize(fn, arg_types, None)
        self.program.entries[role] = func.name
        return func

    def specialize(self, fn: CPUDispatcher, arg_types: tuple[Type, ...],
                   site: str | None) -> ir.Function:
        """The translation of ``fn`` for ``arg_types`` (translated on first use)."""
        if fn.targetoptions.get("fastmath"):
            raise UnsupportedCore(f"{fx.describe(fn.py_func)} is compiled with fastmath, which "
                                  "lets LLVM reorder and contract its arithmetic: the C export "
                                  "reproduces IEEE arithmetic only (and so does the "
                                  "simulator's pure-Python path)")
        key = (fn, arg_types)
        if key in self._done:
            return self.program.functions[self._done[key]]
        if key in self._busy:
            raise UnsupportedCore(f"{site}: a recursive call of {fx.describe(fn.py_func)} is "
                                  "outside the subset the C export translates")
        self._busy.add(key)
        try:
            func = FunctionTranslator(self, fn, arg_types).translate()
        finally:
            self._busy.discard(key)
        self._done[key] = func.name
        self.program.functions[func.name] = func  # after its callees
        return func

    def unique_name(self, base: str) -> str:
        """``f_<base>``, numbered when taken (another signature, another module)."""
        name = f"f_{base.strip('_') or 'core'}"
        candidate, n = name, 1
        while candidate in self._used_names:
            n += 1
            candidate = f"{name}_{n}"
        self._used_names.add(candidate)
        return candidate


def _assigned_names(fdef: ast.FunctionDef) -> set[str]:
    """Every name a function assigns: its locals, as Python's scoping decides."""
    out: set[str] = set()

    def targets(node: ast.AST) -> Iterable[ast.AST]:
        if isinstance(node, ast.Tuple | ast.List):
            for elt in node.elts:
                yield from targets(elt)
        else:
            yield node

    for node in ast.walk(fdef):
        found: list[ast.AST] = []
        if isinstance(node, ast.Assign):
            found = [t for tgt in node.targets for t in targets(tgt)]
        elif isinstance(node, ast.AugAssign | ast.AnnAssign | ast.For):
            found = list(targets(node.target))
        out.update(t.id for t in found if isinstance(t, ast.Name))
    return out


class FunctionTranslator:
    """One function for one signature: repeated passes over its body until the types
    of its variables and its result settle, then the IR of the last pass."""

    #: the expression kinds translated by one method of their own (set below the class)
    HANDLERS: ClassVar[dict[type, Callable[..., ir.Expr]]]

    def __init__(self, translator: Translator, fn: CPUDispatcher,
                 arg_types: tuple[Type, ...]) -> None:
        self.translator = translator
        self.py = fn.py_func
        self.qualname = f"{self.py.__module__}.{self.py.__qualname__}"
        self.file = shown_path(inspect.getsourcefile(self.py) or "<unknown>")
        try:
            lines, start = inspect.getsourcelines(self.py)
        except (OSError, TypeError) as exc:
            raise UnsupportedCore(f"{self.qualname}: its source cannot be read ({exc}); the C "
                                  "export translates the Python source of each core") from None
        self.offset = start - 1
        tree = ast.parse(textwrap.dedent("".join(lines)))
        fdef = tree.body[0]
        if not isinstance(fdef, ast.FunctionDef):
            raise UnsupportedCore(f"{self.file}:{start}: {self.qualname} is not a plain "
                                  "function definition")
        self.fdef = fdef
        self.arg_types = arg_types
        self.locals_assigned = _assigned_names(fdef)
        self.var_types: dict[str, Type] = {}
        self.returns = UNKNOWN
        self.temp_count = 0

    # ------------------------------------------------------------ messages

    def where(self, node: ast.AST) -> str:
        return f"{self.file}:{self.offset + getattr(node, 'lineno', 1)}"

    def refuse(self, node: ast.AST, what: str, hint: str = "") -> NoReturn:
        raise UnsupportedCore(f"{self.where(node)}: {what} in {self.qualname} is outside the "
                              "subset the C export translates" + (f"; {hint}" if hint else ""))

    # ------------------------------------------------------------ the passes

    def translate(self) -> ir.Function:
        args = self.fdef.args
        if args.vararg or args.kwarg or args.kwonlyargs or args.defaults or args.posonlyargs:
            self.refuse(self.fdef, "a signature with defaults, *args, keyword-only or "
                                   "positional-only arguments")
        names = [a.arg for a in args.args]
        if len(names) != len(self.arg_types):
            self.refuse(self.fdef, f"a call with {len(self.arg_types)} arguments of a "
                                   f"function of {len(names)}")
        self.params = dict(zip(names, self.arg_types, strict=True))
        body: tuple[ir.Stmt, ...] = ()
        for _ in range(MAX_PASSES):
            self.var_types = {**self.params, **{n: t for n, t in self.var_types.items()
                                                if n not in self.params}}
            self.changed = False
            self.unknown: ast.AST | None = None
            self.bare_return: ast.AST | None = None
            self.temp_count = 0
            self.temps: dict[str, Type] = {}
            body = self.block(self.fdef.body)
            if not self.changed:
                break
        else:
            self.refuse(self.fdef, "variable types that do not settle")
        if self.unknown is not None:
            self.refuse(self.unknown, f"the name `{ast.unparse(self.unknown)}` read before "
                                      "any assignment gives it a type")
        returns = VOID if self.returns == UNKNOWN else self.returns
        if returns != VOID and (self.bare_return is not None or not _ends(body)):
            self.refuse(self.bare_return or self.fdef,
                        "a function that returns a value on one path and None on another")
        params = tuple(ir.Var(t, n) for n, t in self.params.items())
        local_vars = tuple(ir.Var(t, n) for n, t in {**self.var_types, **self.temps}.items()
                           if n not in self.params)
        func = ir.Function(
            name=self.translator.unique_name(self.py.__name__),
            origin=f"{self.file}:{self.offset + self.fdef.lineno} {self.qualname}",
            params=params, locals=local_vars, returns=returns, body=body)
        func.writes = ir.written_params(func, self.translator.program)
        return func

    def bind(self, name: str, t: Type, node: ast.AST) -> Type:
        """Give the variable ``name`` the union of its types so far and ``t``."""
        old = self.var_types.get(name, UNKNOWN)
        new = ir.unify(old, t)
        if new is None:
            self.refuse(node, f"the variable {name} assigned both {old.named} and {t.named}")
        if name in self.params and new != self.params[name]:
            # its C parameter has the argument's type
            self.refuse(node, f"the {self.params[name]} parameter {name} assigned {t.named}")
        if new != old:
            self.var_types[name] = new
            self.changed = True
        return new

    def temp(self, t: Type) -> ir.Var:
        self.temp_count += 1
        var = ir.Var(t, f"${self.temp_count}")  # no Python name has a $
        self.temps[var.name] = t
        return var

    # ------------------------------------------------------------ statements

    def block(self, stmts: list[ast.stmt]) -> tuple[ir.Stmt, ...]:
        out: list[ir.Stmt] = []
        for stmt in stmts:
            out.extend(self.statement(stmt))
        return tuple(out)

    def statement(self, node: ast.stmt) -> list[ir.Stmt]:
        line = self.offset + node.lineno
        if isinstance(node, ast.Expr):
            if isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
                return []  # a docstring
            if not isinstance(node.value, ast.Call):
                self.refuse(node, f"the expression statement `{ast.unparse(node)}`",
                            "a statement is an assignment, a call or control flow")
            return [ir.ExprStmt(line, self.expr(node.value, top=True))]
        if isinstance(node, ast.Assign):
            if len(node.targets) != 1:
                self.refuse(node, "a chained assignment", "assign one target at a time")
            return self.assign(node.targets[0], node.value, line)
        if isinstance(node, ast.AnnAssign):
            if node.value is None:
                return []
            return self.assign(node.target, node.value, line)
        if isinstance(node, ast.AugAssign):
            return [self.augassign(node, line)]
        if isinstance(node, ast.If):
            return [ir.If(line, self.condition(node.test), self.block(node.body),
                          self.block(node.orelse))]
        if isinstance(node, ast.While):
            if node.orelse:
                self.refuse(node, "while ... else")
            return [ir.While(line, self.condition(node.test), self.block(node.body))]
        if isinstance(node, ast.For):
            return [self.for_range(node, line)]
        if isinstance(node, ast.Return):
            return [self.return_(node, line)]
        if isinstance(node, ast.Pass):
            return []
        if isinstance(node, ast.Break):
            return [ir.Break(line)]
        if isinstance(node, ast.Continue):
            return [ir.Continue(line)]
        self.refuse(node, construct_name(node))

    def assign(self, target: ast.expr, value: ast.expr, line: int) -> list[ir.Stmt]:
        if isinstance(target, ast.Tuple):
            return self.assign_tuple(target, value, line)
        rhs = self.expr(value, top=True)
        if isinstance(target, ast.Name):
            t = self.bind(target.id, rhs.type, target)
            return [ir.Assign(line, ir.Var(t, target.id), self.cast(rhs, t))]
        store = self.store_target(target)
        if _writes_through(rhs, self.translator.program):
            # Python evaluates the value before the target's index; C leaves it open
            tmp = self.temp(FLOAT)
            return [ir.Assign(line, tmp, self.cast(rhs, FLOAT)), ir.Assign(line, store, tmp)]
        return [ir.Assign(line, store, self.cast(rhs, FLOAT))]

    def assign_tuple(self, target: ast.Tuple, value: ast.expr, line: int) -> list[ir.Stmt]:
        if isinstance(value, ast.Tuple):
            if len(value.elts) != len(target.elts):
                self.refuse(target, f"unpacking {len(value.elts)} values into "
                                    f"{len(target.elts)} names")
            items = [self.expr(v) for v in value.elts]
            read = {n.id for v in value.elts for n in ast.walk(v) if isinstance(n, ast.Name)}
            names = [t.id for t in target.elts if isinstance(t, ast.Name)]
            if len(names) == len(target.elts) and len(set(names)) == len(names) and not (
                    read & set(names)):
                # nothing assigned is read on the right: one assignment after the other
                out: list[ir.Stmt] = []
                for tgt, item in zip(target.elts, items, strict=True):
                    if tgt.id != "_":  # type: ignore[attr-defined]
                        out.extend(self.assign_value(tgt, item, line))
                return out
            if not all(i.type.scalar or i.type == UNKNOWN for i in items):
                self.refuse(target, "swapping arrays in one assignment")
            rhs: ir.Expr = ir.MakeTuple(ir.tuple_of(tuple(i.type for i in items)), tuple(items))
        else:
            rhs = self.expr(value, top=True)
        if rhs.type == UNKNOWN:
            return []
        if rhs.type.kind != "tuple" or len(rhs.type.items) != len(target.elts):
            self.refuse(target, f"unpacking {rhs.type.named} into {len(target.elts)} names")
        targets: list[ir.Var | ir.Load | None] = []
        for tgt, t in zip(target.elts, rhs.type.items, strict=True):
            if isinstance(tgt, ast.Name):
                targets.append(None if tgt.id == "_" else ir.Var(self.bind(tgt.id, t, tgt), tgt.id))
            elif isinstance(tgt, ast.Subscript):
                targets.append(self.store_target(tgt))
            else:
                self.refuse(tgt, f"the assignment target {construct_name(tgt)}")
        return [ir.Unpack(line, tuple(targets), rhs)]

    def assign_value(self, target: ast.expr, value: ir.Expr, line: int) -> list[ir.Stmt]:
        """``target = value`` for an already translated value."""
        if isinstance(target, ast.Name):
            t = self.bind(target.id, value.type, target)
            return [ir.Assign(line, ir.Var(t, target.id), self.cast(value, t))]
        return [ir.Assign(line, self.store_target(target), self.cast(value, FLOAT))]

    def store_target(self, target: ast.expr) -> ir.Load:
        if not isinstance(target, ast.Subscript):
            self.refuse(target, f"the assignment target {construct_name(target)}")
        array = self.expr(target.value)
        if array.type not in (ARRAY, UNKNOWN):
            self.refuse(target, f"an assignment into {array.type.named}")
        if isinstance(target.slice, ast.Slice):
            self.refuse(target, "an assignment to a slice", "assign the elements in a loop")
        return ir.Load(FLOAT, array, self.index(target.slice))

    def augassign(self, node: ast.AugAssign, line: int) -> ir.Stmt:
        op = self.arith_op(node, node.op)
        value = self.expr(node.value)
        if isinstance(node.target, ast.Name):
            current = self.name(node.target)
            t = self.bind(node.target.id, self.binary(node, op, current, value).type, node)
            target: ir.Var | ir.Load = ir.Var(t, node.target.id)
            current = ir.Var(t, node.target.id)
        else:
            target = self.store_target(node.target)
            current = target
        result = self.binary(node, op, current, value)
        if op in ("//", "%", "**"):
            return ir.Assign(line, target, self.cast(result, target.type))
        # the C operator converts as Python does once the types agree
        return ir.AugAssign(line, target, op, self.cast(value, result.type))

    def condition(self, test: ast.expr) -> ir.Expr:
        cond = self.expr(test, top=True)
        if not (cond.type.scalar or cond.type == UNKNOWN):
            self.refuse(test, f"the truth of {cond.type.named}")
        return self.cast(cond, BOOL)

    def for_range(self, node: ast.For, line: int) -> ir.Stmt:
        if node.orelse:
            self.refuse(node, "for ... else")
        call = node.iter
        if not (isinstance(call, ast.Call) and self.resolve_callee(call.func) is builtins.range):
            self.refuse(node, f"a loop over `{ast.unparse(node.iter)}`",
                        "loops run over range(...)")
        if not isinstance(node.target, ast.Name):
            self.refuse(node, "a loop target that is not a name")
        if call.keywords or not 1 <= len(call.args) <= 3:
            self.refuse(node, f"`{ast.unparse(call)}`")
        bounds = [self.cast(self.integer(a), INT) for a in call.args[:2]]
        start, stop = (ir.Const(INT, 0), bounds[0]) if len(bounds) == 1 else bounds
        step = 1
        if len(call.args) == 3:
            step_expr = self.integer(call.args[2])
            if not isinstance(step_expr, ir.Const) or step_expr.value == 0:
                self.refuse(call.args[2], "a range step that is not a non-zero literal")
            step = int(step_expr.value)
        var_type = self.bind(node.target.id, INT, node.target)
        return ir.ForRange(line, ir.Var(var_type, node.target.id), start, stop, step,
                           self.block(node.body))

    def return_(self, node: ast.Return, line: int) -> ir.Stmt:
        if node.value is None or (isinstance(node.value, ast.Constant)
                                  and node.value.value is None):
            self.bare_return = self.bare_return or node
            return ir.Return(line, None)
        if isinstance(node.value, ast.Tuple):
            items = tuple(self.expr(v) for v in node.value.elts)
            if not all(i.type.scalar or i.type == UNKNOWN for i in items):
                self.refuse(node, "returning a tuple that holds an array")
            value: ir.Expr = ir.MakeTuple(ir.tuple_of(tuple(i.type for i in items)), items)
        else:
            value = self.expr(node.value, top=True)
        if value.type == ARRAY:
            self.refuse(node, "returning an array", "write it into an output array")
        if value.type != UNKNOWN:
            new = ir.unify(self.returns, value.type)
            if new is None:
                self.refuse(node, f"returning both {self.returns.named} and "
                                  f"{value.type.named}")
            if new != self.returns:
                self.returns = new
                self.changed = True
        return ir.Return(line, value)

    # ------------------------------------------------------------ expressions

    def expr(self, node: ast.expr, top: bool = False) -> ir.Expr:
        """The IR of ``node``; ``top`` when it is a whole statement, value or condition
        (where a call that writes arrays may stand)."""
        if isinstance(node, ast.Call):
            return self.call(node, top)
        if isinstance(node, ast.Constant):
            return self.constant(node.value, node)
        if isinstance(node, ast.BinOp):
            left, right = self.expr(node.left), self.expr(node.right)
            return self.binary(node, self.arith_op(node, node.op), left, right)
        if isinstance(node, ast.Tuple):
            self.refuse(node, "a tuple value", "tuples are returned or unpacked at once")
        handler = self.HANDLERS.get(type(node))
        if handler is None:
            self.refuse(node, construct_name(node))
        return handler(self, node)  # type: ignore[no-any-return]

    def constant(self, value: Any, node: ast.AST) -> ir.Expr:
        if isinstance(value, bool | np.bool_):
            return ir.Const(BOOL, bool(value))
        if isinstance(value, int | np.integer):
            if not -(2**63) <= int(value) < 2**63:
                self.refuse(node, f"the integer {value} beyond int64")
            return ir.Const(INT, int(value))
        if isinstance(value, float | np.floating):
            return ir.Const(FLOAT, float(value))
        self.refuse(node, f"the constant {value!r} ({type(value).__name__})",
                    "numbers are the only constants")

    def name(self, node: ast.Name) -> ir.Expr:
        if node.id in self.params or node.id in self.locals_assigned:
            t = self.var_types.get(node.id, UNKNOWN)
            if t == UNKNOWN:
                self.unknown = self.unknown or node
            return ir.Var(t, node.id)
        return self.global_value(self.resolve_global(node.id, node), node)

    def resolve_global(self, name: str, node: ast.AST) -> Any:
        closure = dict(zip(self.py.__code__.co_freevars,
                           (c.cell_contents for c in self.py.__closure__ or ()), strict=True))
        for scope in (closure, self.py.__globals__, vars(builtins)):
            if name in scope:
                return scope[name]
        self.refuse(node, f"the undefined name {name}")

    def global_value(self, value: Any, node: ast.AST) -> ir.Expr:
        if isinstance(value, bool | int | float | np.number):
            return self.constant(value, node)
        self.refuse(node, f"the global `{ast.unparse(node)}`, a {type(value).__name__}",
                    "a core reads numbers, modules' numeric constants and its arrays")

    def resolve_callee(self, func: ast.expr) -> Any:
        """The object a call names (a global, a module's attribute), or None for a local."""
        if isinstance(func, ast.Name):
            if func.id in self.params or func.id in self.locals_assigned:
                return None
            return self.resolve_global(func.id, func)
        if isinstance(func, ast.Attribute):
            owner = self.resolve_callee(func.value)
            if isinstance(owner, types.ModuleType):
                if not hasattr(owner, func.attr):
                    self.refuse(func, f"the undefined name {ast.unparse(func)}")
                return getattr(owner, func.attr)
        return None

    def attribute(self, node: ast.Attribute) -> ir.Expr:
        owner = self.resolve_callee(node.value)
        if isinstance(owner, types.ModuleType):
            return self.global_value(self.resolve_callee(node), node)
        value = self.expr(node.value)
        if value.type in (ARRAY, UNKNOWN) and node.attr == "size":
            return ir.Size(INT, value)
        self.refuse(node, f"the attribute `{ast.unparse(node)}`",
                    "arrays offer .size (and .shape[0])")

    def subscript(self, node: ast.Subscript) -> ir.Expr:
        if (isinstance(node.value, ast.Attribute) and node.value.attr == "shape"
                and isinstance(node.slice, ast.Constant) and node.slice.value == 0):
            array = self.expr(node.value.value)
            if array.type in (ARRAY, UNKNOWN):
                return ir.Size(INT, array)
        value = self.expr(node.value)
        if value.type.kind == "tuple":
            index = self.expr(node.slice)
            if not isinstance(index, ir.Const) or not -len(value.type.items) <= int(
                    index.value) < len(value.type.items):
                self.refuse(node, "a tuple indexed by a non-literal or out of range")
            i = int(index.value) % len(value.type.items)
            return ir.TupleItem(value.type.items[i], value, i)
        if value.type not in (ARRAY, UNKNOWN):
            self.refuse(node, f"indexing {value.type.named}")
        if isinstance(node.slice, ast.Slice):
            if node.slice.step is not None:
                self.refuse(node, "a slice with a step")
            lo = None if node.slice.lower is None else self.cast(self.integer(node.slice.lower),
                                                                 INT)
            hi = None if node.slice.upper is None else self.cast(self.integer(node.slice.upper),
                                                                 INT)
            return ir.Slice(ARRAY, value, lo, hi)
        return ir.Load(FLOAT, value, self.index(node.slice))

    def index(self, node: ast.expr) -> ir.Expr:
        if isinstance(node, ast.Tuple):
            self.refuse(node, "a multi-dimensional index", "cores work on 1-D arrays")
        return self.cast(self.integer(node), INT)

    def integer(self, node: ast.expr) -> ir.Expr:
        value = self.expr(node)
        if value.type not in (INT, BOOL, UNKNOWN):
            self.refuse(node, f"the {value.type} `{ast.unparse(node)}` used as an integer",
                        "convert it with int(...)")
        return value

    def arith_op(self, node: ast.AST, op: ast.operator) -> str:
        for kind, symbol in ARITHMETIC.items():
            if isinstance(op, kind):
                return symbol
        self.refuse(node, f"the operator {type(op).__name__}")

    def binary(self, node: ast.AST, op: str, left: ir.Expr, right: ir.Expr) -> ir.Expr:
        if UNKNOWN in (left.type, right.type):
            return ir.Const(UNKNOWN, 0)
        if not (left.type.scalar and right.type.scalar):
            self.refuse(node, f"`{ast.unparse(node)}` on {left.type.named} and "
                              f"{right.type.named}",
                        "arithmetic is on numbers; index arrays element by element")
        if op == "/":
            return ir.Binary(FLOAT, op, self.cast(left, FLOAT), self.cast(right, FLOAT))
        if op == "**":
            if right.type != FLOAT:
                if left.type != FLOAT:
                    self.refuse(node, "an integer power of an integer", "write the product")
                # numba: exponentiation by squaring
                return ir.Binary(FLOAT, op, left, self.cast(right, INT))
            return fold(ir.Binary(FLOAT, op, self.cast(left, FLOAT), right), math.pow)
        t = ir.unify(ir.unify(left.type, right.type) or FLOAT, INT)  # bool arithmetic is int
        assert t is not None
        return ir.Binary(t, op, self.cast(left, t), self.cast(right, t))

    def unary(self, node: ast.UnaryOp) -> ir.Expr:
        operand = self.expr(node.operand)
        if operand.type == UNKNOWN:
            return operand
        if not operand.type.scalar:
            self.refuse(node, f"`{ast.unparse(node)}` on {operand.type.named}")
        if isinstance(node.op, ast.Not):
            return ir.Unary(BOOL, "not", operand)
        if isinstance(node.op, ast.Invert):
            self.refuse(node, "the operator ~")
        t = FLOAT if operand.type == FLOAT else INT
        if isinstance(node.op, ast.USub) and isinstance(operand, ir.Const):
            return ir.Const(t, -operand.value)
        return ir.Unary(t, "neg" if isinstance(node.op, ast.USub) else "pos",
                        self.cast(operand, t))

    def boolop(self, node: ast.BoolOp) -> ir.Expr:
        values = [self.expr(v) for v in node.values]
        for v, src in zip(values, node.values, strict=True):
            if v.type not in (BOOL, UNKNOWN):
                self.refuse(src, f"`{ast.unparse(node)}` on the {v.type} `{ast.unparse(src)}`",
                            "and/or of non-booleans returns an operand: compare explicitly")
        op = "and" if isinstance(node.op, ast.And) else "or"
        out = values[0]
        for v in values[1:]:
            out = ir.Logic(BOOL, op, out, v)
        return out

    def compare(self, node: ast.Compare) -> ir.Expr:
        operands = [node.left, *node.comparators]
        for middle in operands[1:-1]:
            if any(isinstance(n, ast.Call) for n in ast.walk(middle)):
                self.refuse(node, "a chained comparison around a call",
                            "assign the middle value first")
        values = [self.expr(v) for v in operands]
        out: ir.Expr | None = None
        for op, (a, b) in zip(node.ops, itertools.pairwise(values), strict=True):
            symbol = next((s for k, s in COMPARISONS.items() if isinstance(op, k)), None)
            if symbol is None:
                self.refuse(node, f"the comparison {type(op).__name__}")
            if UNKNOWN in (a.type, b.type):
                pair: ir.Expr = ir.Const(UNKNOWN, 0)
            else:
                if not (a.type.scalar and b.type.scalar):
                    self.refuse(node, f"comparing {a.type.named} and {b.type.named}")
                t = ir.unify(a.type, b.type)
                assert t is not None
                pair = ir.Compare(BOOL, symbol, self.cast(a, t), self.cast(b, t))
            out = pair if out is None else ir.Logic(BOOL, "and", out, pair)
        assert out is not None
        return out

    def ifexp(self, node: ast.IfExp) -> ir.Expr:
        cond = self.condition(node.test)
        then, orelse = self.expr(node.body), self.expr(node.orelse)
        t = ir.unify(then.type, orelse.type)
        if t is None:
            self.refuse(node, f"`{ast.unparse(node)}` choosing between {then.type.named} and "
                              f"{orelse.type.named}")
        return ir.Select(t, cond, self.cast(then, t), self.cast(orelse, t))

    # ------------------------------------------------------------ calls

    def call(self, node: ast.Call, top: bool) -> ir.Expr:
        shown = ast.unparse(node.func)
        if node.keywords or any(isinstance(a, ast.Starred) for a in node.args):
            self.refuse(node, f"a call of {shown} with keyword or starred arguments")
        callee = self.resolve_callee(node.func)
        if callee is None:
            self.refuse(node, f"the call `{ast.unparse(node)}`",
                        "a core calls compiled functions, math.* and abs/min/max/int/float/"
                        "bool/len")
        if isinstance(callee, CPUDispatcher):
            return self.call_compiled(node, callee, top)
        args = [self.expr(a) for a in node.args]
        if any(a.type == UNKNOWN for a in args):
            return ir.Const(UNKNOWN, 0)
        out = self.call_intrinsic(node, callee, args)
        if out is None:
            what = (f"{shown}, a plain Python function" if inspect.isfunction(callee)
                    else f"{shown} ({fx.describe(callee)})")
            self.refuse(node, f"the call of {what}",
                        "a core calls functions decorated with @compiled, math.* and "
                        "abs/min/max/int/float/bool/len")
        return out

    def call_compiled(self, node: ast.Call, callee: CPUDispatcher, top: bool) -> ir.Expr:
        args = tuple(self.expr(a) for a in node.args)
        if any(a.type == UNKNOWN for a in args):
            return ir.Const(UNKNOWN, 0)
        func = self.translator.specialize(callee, tuple(a.type for a in args), self.where(node))
        if func.writes and not top:
            self.refuse(node, f"the call of {ast.unparse(node.func)}, which writes an array, "
                              "inside a larger expression",
                        "make it a statement or assign its result first (C does not fix the "
                        "order in which an expression's operands are evaluated)")
        return ir.Call(func.returns, func.name, args)

    def call_intrinsic(self, node: ast.Call, callee: Any,
                       args: list[ir.Expr]) -> ir.Expr | None:
        def arity(n: int) -> None:
            if len(args) != n:
                self.refuse(node, f"{ast.unparse(node.func)} with {len(args)} arguments")
            for a, src in zip(args, node.args, strict=True):
                if not a.type.scalar:
                    self.refuse(src, f"{ast.unparse(node.func)} of {a.type.named}")

        try:
            hash(callee)
        except TypeError:
            return None
        if callee in fx.FLOAT_FUNCTIONS:
            arity(1)
            return fold(ir.Intrinsic(FLOAT, fx.FLOAT_FUNCTIONS[callee],
                                     (self.cast(args[0], FLOAT),)), callee)
        if callee in fx.BINARY_FUNCTIONS:
            arity(2)
            return fold(ir.Intrinsic(FLOAT, fx.BINARY_FUNCTIONS[callee],
                                     tuple(self.cast(a, FLOAT) for a in args)), callee)
        if callee in fx.TO_INT_FUNCTIONS:
            arity(1)
            if args[0].type != FLOAT:
                return self.cast(args[0], INT)
            return ir.Cast(INT, ir.Intrinsic(FLOAT, fx.TO_INT_FUNCTIONS[callee], (args[0],)))
        if callee in fx.PREDICATES:
            arity(1)
            return ir.Intrinsic(BOOL, fx.PREDICATES[callee], (self.cast(args[0], FLOAT),))
        if callee in fx.SCALINGS:
            arity(1)
            return ir.Binary(FLOAT, "*", self.cast(args[0], FLOAT),
                             ir.Const(FLOAT, fx.SCALINGS[callee]))
        if callee in fx.POWERS:
            arity(2)
            return self.binary(node, "**", args[0], args[1])
        kind = fx.BUILTINS.get(callee)
        if kind == "len":
            if len(args) != 1 or args[0].type != ARRAY:
                self.refuse(node, f"`{ast.unparse(node)}`", "len() of an array")
            return ir.Size(INT, args[0])
        if kind in ("int", "float", "bool"):
            arity(1)
            return self.cast(args[0], {"int": INT, "float": FLOAT, "bool": BOOL}[kind],
                             explicit=True)
        if kind == "abs":
            arity(1)
            t = FLOAT if args[0].type == FLOAT else INT
            return ir.Intrinsic(t, "fabs" if t == FLOAT else "abs", (self.cast(args[0], t),))
        if kind in ("min", "max"):
            if len(args) < 2:
                self.refuse(node, f"{kind}() of one argument", "give it the numbers")
            arity(len(args))
            out = args[0]
            for a in args[1:]:  # numba folds from the left, unifying as it goes
                t = ir.unify(out.type, a.type)
                assert t is not None
                out = ir.Intrinsic(t, kind, (self.cast(out, t), self.cast(a, t)))
            return out
        if kind == "range":
            self.refuse(node, "range() outside a for loop")
        return None

    def cast(self, value: ir.Expr, t: Type, explicit: bool = False) -> ir.Expr:
        """``value`` as a ``t``; widening implicitly, narrowing only for ``explicit``
        conversions (``int(x)``)."""
        if value.type in (t, UNKNOWN):
            return value
        if not (value.type.scalar and t.scalar):
            raise AssertionError(f"cast of {value.type} to {t}")
        if isinstance(value, ir.Const) and (explicit or ir.unify(value.type, t) == t):
            converted = {"int": int, "float": float, "bool": bool}[t.kind](value.value)
            return ir.Const(t, converted)
        return ir.Cast(t, value)


FunctionTranslator.HANDLERS = {
    ast.Name: FunctionTranslator.name, ast.Attribute: FunctionTranslator.attribute,
    ast.Subscript: FunctionTranslator.subscript, ast.UnaryOp: FunctionTranslator.unary,
    ast.BoolOp: FunctionTranslator.boolop, ast.Compare: FunctionTranslator.compare,
    ast.IfExp: FunctionTranslator.ifexp}


def fold(expr: ir.Intrinsic | ir.Binary, fn: Callable[..., float]) -> ir.Expr:
    """``expr`` computed now when its arguments are literals, by ``fn`` (Python's
    ``math``, which calls the C library): LLVM folds such calls with the host's C
    library, where a C compiler may fold them correctly rounded."""
    args = expr.args if isinstance(expr, ir.Intrinsic) else (expr.left, expr.right)
    if not all(isinstance(a, ir.Const) for a in args):
        return expr
    try:
        return ir.Const(FLOAT, float(fn(*(a.value for a in args))))  # type: ignore[union-attr]
    except (ValueError, OverflowError):  # C returns nan or inf: left to run time
        return expr


def _ends(body: tuple[ir.Stmt, ...]) -> bool:
    """True when ``body`` cannot complete without a return (every path returns)."""
    if not body:
        return False
    last = body[-1]
    if isinstance(last, ir.Return):
        return True
    if isinstance(last, ir.If):
        return _ends(last.body) and _ends(last.orelse)
    return False


def _writes_through(value: ir.Expr, program: ir.Program) -> bool:
    """True when ``value`` is a call of a function that writes an array."""
    return isinstance(value, ir.Call) and bool(program.functions[value.function].writes)

