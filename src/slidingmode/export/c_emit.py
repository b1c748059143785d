"""C99 from the IR: a static function per translated function, and the small runtime
helpers they use, each emitted only when used (so ``-Wall -Wextra -Werror`` stays quiet).

An array is an ``sm_vec`` (a pointer and a length) passed by value, so a view
``a[lo:hi]`` costs no copy; indices count from the end when negative and slices
clamp, as in numba. The helpers reproduce numba's arithmetic where C's differs:
``max(a, b)`` is ``b > a ? b : a``; ``x ** n`` for an integer ``n`` is exponentiation
by squaring; ``//`` and ``%`` follow Python's signs; ``x ** 0.5``, ``x ** 2.0``,
``x ** -1.0`` and ``2.0 ** x`` with literal constants are what LLVM turns them into
(a square root with numba's sign and infinity rules, a product, a reciprocal,
``exp2``), since those can differ from the C library's ``pow`` in the last bit.
Everything else is a plain C operator or a call of the C library's function of
the same name (:mod:`slidingmode.export.intrinsics`).
"""

from __future__ import annotations

import math

from slidingmode.export import ir
from slidingmode.export.ir import BOOL, FLOAT, INT, VOID, Type

PRELUDE = """\
typedef long long sm_int;

/* a float64 array view: data and length (numba's 1-D array) */
typedef struct {
    double *d;
    sm_int n;
} sm_vec;
"""

#: runtime helpers: C text and the helpers each needs
RUNTIME: dict[str, tuple[tuple[str, ...], str]] = {
    "sm_wrap": ((), """\
/* a negative index counts from the end */
static sm_int sm_wrap(sm_int i, sm_int n)
{
    return i < 0 ? i + n : i;
}
"""),
    "sm_bound": ((), """\
/* a slice bound clamped into [0, n], as Python's */
static sm_int sm_bound(sm_int i, sm_int n)
{
    if (i < 0) {
        i += n;
        return i < 0 ? 0 : i;
    }
    return i > n ? n : i;
}
"""),
    "sm_slice": (("sm_bound",), """\
static sm_vec sm_slice(sm_vec a, sm_int lo, sm_int hi)
{
    sm_vec v;
    lo = sm_bound(lo, a.n);
    hi = sm_bound(hi, a.n);
    v.d = a.d + lo;
    v.n = hi > lo ? hi - lo : 0;
    return v;
}
"""),
    "sm_abs_i": ((), """\
static sm_int sm_abs_i(sm_int a)
{
    return a < 0 ? -a : a;
}
"""),
    "sm_powi": ((), """\
/* x ** n for an integer n: numba's exponentiation by squaring */
static double sm_powi(double a, sm_int b)
{
    double r = 1.0;
    sm_int e = b < 0 ? -b : b;
    if (e > 0x10000) {
        return pow(a, (double)b);
    }
    while (e != 0) {
        if (e & 1) {
            r *= a;
        }
        e >>= 1;
        a *= a;
    }
    return b < 0 ? 1.0 / r : r;
}
"""),
    "sm_pow_half": ((), """\
/* x ** 0.5 as LLVM compiles it: the square root, +0 for -0, +inf for -inf */
static double sm_pow_half(double x)
{
    return x == -INFINITY ? INFINITY : fabs(sqrt(x));
}
"""),
    "sm_divmod_f": ((), """\
/* Python's float divmod, as numba computes it; returns the quotient */
static double sm_divmod_f(double vx, double wx, double *mod_out)
{
    double mod, div, floordiv;
    if (wx == 0.0) {
        *mod_out = fmod(vx, wx);
        return vx / wx;
    }
    mod = fmod(vx, wx);
    div = (vx - mod) / wx;
    if (mod != 0.0) {
        if ((wx < 0.0) != (mod < 0.0)) {
            div = div - 1.0;
            mod = mod + wx;
        }
    } else {
        mod = wx < 0.0 ? -0.0 : 0.0;
    }
    if (div != 0.0 && div == div) {
        floordiv = floor(div);
        if (div - floordiv > 0.5) {
            floordiv = floordiv + 1.0;
        }
    } else {
        div = div * div;
        floordiv = div * vx / wx;
    }
    *mod_out = mod;
    return floordiv;
}
"""),
    "sm_divmod_i": ((), """\
/* Python's integer divmod; 0, 0 for a zero divisor (numpy's error model) */
static sm_int sm_divmod_i(sm_int x, sm_int y, sm_int *mod_out)
{
    sm_int d, m;
    if (y == 0 || (y == -1 && x == -9223372036854775807LL - 1)) {
        *mod_out = 0;
        return 0;
    }
    d = x / y;
    m = x % y;
    if (m != 0 && ((y ^ m) < 0)) {
        m += y;
        d -= 1;
    }
    *mod_out = m;
    return d;
}
"""),
}


def _min_max(name: str, ctype: str, op: str) -> str:
    return f"""\
static {ctype} {name}({ctype} a, {ctype} b)
{{
    return b {op} a ? b : a;
}}
"""


def _quotient_or_remainder(name: str, ctype: str, kind: str) -> str:
    """``//`` (the divmod's value) or ``%`` (its remainder) of the divmod of ``kind``."""
    value = ("return sm_divmod_{k}(x, y, &mod);" if name == "floordiv"
             else "(void)sm_divmod_{k}(x, y, &mod);\n    return mod;").format(k=kind)
    return f"""\
static {ctype} sm_{name}_{kind}({ctype} x, {ctype} y)
{{
    {ctype} mod;
    {value}
}}
"""


RUNTIME |= {f"sm_{name}_{k}": ((f"sm_divmod_{k}",), _quotient_or_remainder(name, ctype, k))
            for name in ("floordiv", "mod") for k, ctype in (("f", "double"), ("i", "sm_int"))}
# max(a, b) keeps a unless b > a, so a NaN b never wins: Python's and numba's order
RUNTIME |= {f"sm_{fn}_{k}": ((), _min_max(f"sm_{fn}_{k}", ctype, op))
            for fn, op in (("min", "<"), ("max", ">"))
            for k, ctype in (("f", "double"), ("i", "sm_int"))}

C_KEYWORDS = frozenset("""
auto break case char const continue default do double else enum extern float for goto if
inline int long register restrict return short signed sizeof static struct switch typedef
union unsigned void volatile while _Bool _Complex _Imaginary main
""".split())
#: names math.h declares or defines (C99 and the usual POSIX extensions)
MATH_NAMES = frozenset("""
acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1 frexp ilogb
ldexp log log10 log1p log2 logb modf scalbn scalbln cbrt fabs hypot pow sqrt erf erfc lgamma
tgamma ceil floor nearbyint rint lrint llrint round lround llround trunc fmod remainder remquo
copysign nan nextafter nexttoward fdim fmax fmin fma fpclassify isfinite isinf isnan isnormal
signbit isgreater isgreaterequal isless islessequal islessgreater isunordered j0 j1 jn y0 y1 yn
gamma drem finite significand signgam HUGE_VAL HUGE_VALF HUGE_VALL INFINITY NAN FP_INFINITE
FP_NAN FP_NORMAL FP_SUBNORMAL FP_ZERO FP_ILOGB0 FP_ILOGBNAN MATH_ERRNO MATH_ERREXCEPT
math_errhandling M_PI M_E float_t double_t errno
""".split())


def c_name(name: str) -> str:
    """The C identifier of a variable: temporaries (``$n``) become ``sm_tn``; a Python
    name that C, math.h or this emitter's prefixes reserve gets ``v_`` in front."""
    if name.startswith("$"):
        return f"sm_t{name[1:]}"
    if not name.isascii():  # Python's identifiers may be Unicode; GCC's -pedantic C99 not
        name = "".join(c if c.isascii() else f"_u{ord(c):04x}" for c in name)
        return f"v_{name}"
    if (name in C_KEYWORDS or name in MATH_NAMES or name.startswith(("_", "sm_", "f_", "v_"))):
        return f"v_{name}"
    return name


def float_literal(value: float) -> str:
    """A C literal that reads back as exactly ``value`` (Python's shortest repr)."""
    if math.isnan(value):
        return "NAN"
    if math.isinf(value):
        return "INFINITY" if value > 0 else "(-INFINITY)"
    text = repr(value)
    if not any(c in text for c in ".e"):
        text += ".0"
    return f"({text})" if text.startswith("-") else text


def int_literal(value: int) -> str:
    text = str(value) if -(2**31) < value < 2**31 else f"{value}LL"
    return f"({text})" if value < 0 else text


class CEmitter:
    """Turns the functions of one program into C text, recording the runtime helpers
    and tuple types they use."""

    def __init__(self, program: ir.Program) -> None:
        self.program = program
        self.runtime: list[str] = []
        self.tuples: dict[Type, str] = {}
        self._loops = 0

    # ------------------------------------------------------------ types

    def ctype(self, t: Type) -> str:
        if t.kind == "tuple":
            if t not in self.tuples:
                self.tuples[t] = "sm_tuple_" + "".join(i.kind[0] for i in t.items)
            return self.tuples[t]
        return {"float": "double", "int": "sm_int", "bool": "int", "array": "sm_vec",
                "void": "void"}[t.kind]

    def use(self, helper: str) -> str:
        needs, _ = RUNTIME[helper]
        for dep in needs:
            self.use(dep)
        if helper not in self.runtime:
            self.runtime.append(helper)
        return helper

    def zero(self, t: Type) -> str:
        return {"float": "0.0", "int": "0", "bool": "0", "array": "{0, 0}"}.get(t.kind, "{0}")

    # ------------------------------------------------------------ the file parts

    def prototype(self, func: ir.Function) -> str:
        params = ", ".join(f"{self.ctype(p.type)} {c_name(p.name)}" for p in func.params)
        return f"static {self.ctype(func.returns)} {func.name}({params or 'void'})"

    def function(self, func: ir.Function) -> str:
        """The definition of ``func``, with a comment naming its Python source."""
        read = _names_read(func.body)
        lines = [f"/* {func.origin} */", self.prototype(func), "{"]
        for var in func.locals:
            lines.append(f"    {self.ctype(var.type)} {c_name(var.name)} = {self.zero(var.type)};")
        for var in (*func.params, *func.locals):
            if var.name not in read:  # C warns about unused names; Python does not
                lines.append(f"    (void){c_name(var.name)};")
        lines += self.block(func.body, 1)
        lines.append("}")
        return "\n".join(lines) + "\n"

    def runtime_source(self) -> str:
        return "\n".join(RUNTIME[name][1] for name in self.runtime)

    def tuple_source(self) -> str:
        out = []
        for t, name in self.tuples.items():
            fields = "\n".join(f"    {self.ctype(item)} v{i};" for i, item in enumerate(t.items))
            out.append(f"typedef struct {{\n{fields}\n}} {name};\n")
        return "\n".join(out)

    # ------------------------------------------------------------ statements

    def stmt(self, stmt: ir.Stmt, depth: int) -> list[str]:
        pad = "    " * depth
        if isinstance(stmt, ir.Assign):
            return [f"{pad}{self.expr(stmt.target)} = {self.expr(stmt.value)};"]
        if isinstance(stmt, ir.AugAssign):
            return [f"{pad}{self.expr(stmt.target)} {stmt.op}= {self.expr(stmt.value)};"]
        if isinstance(stmt, ir.Unpack):
            tname = self.ctype(stmt.value.type)
            value = stmt.value
            init = ("{" + ", ".join(self.expr(i) for i in value.items) + "}"
                    if isinstance(value, ir.MakeTuple) else self.expr(value))
            lines = [f"{pad}{{", f"{pad}    {tname} sm_unpack = {init};"]
            lines += [f"{pad}    {self.expr(target)} = sm_unpack.v{i};"
                      for i, target in enumerate(stmt.targets) if target is not None]
            return [*lines, f"{pad}}}"]
        if isinstance(stmt, ir.If):
            lines = [f"{pad}if ({self.expr(stmt.cond)}) {{",
                     *self.block(stmt.body, depth + 1)]
            orelse = stmt.orelse
            while len(orelse) == 1 and isinstance(orelse[0], ir.If):
                lines += [f"{pad}}} else if ({self.expr(orelse[0].cond)}) {{",
                          *self.block(orelse[0].body, depth + 1)]
                orelse = orelse[0].orelse
            if orelse:
                lines += [f"{pad}}} else {{", *self.block(orelse, depth + 1)]
            return [*lines, f"{pad}}}"]
        if isinstance(stmt, ir.ForRange):
            return self.for_range(stmt, depth)
        if isinstance(stmt, ir.While):
            return [f"{pad}while ({self.expr(stmt.cond)}) {{",
                    *self.block(stmt.body, depth + 1), f"{pad}}}"]
        if isinstance(stmt, ir.Return):
            return [f"{pad}return;" if stmt.value is None
                    else f"{pad}return {self.expr(stmt.value)};"]
        if isinstance(stmt, ir.Break):
            return [f"{pad}break;"]
        if isinstance(stmt, ir.Continue):
            return [f"{pad}continue;"]
        if isinstance(stmt, ir.ExprStmt):
            cast = "" if stmt.value.type == VOID else "(void)"
            return [f"{pad}{cast}{self.expr(stmt.value)};"]
        raise AssertionError(f"unknown statement {stmt!r}")

    def block(self, body: tuple[ir.Stmt, ...], depth: int) -> list[str]:
        return [line for stmt in body for line in self.stmt(stmt, depth)]

    def for_range(self, stmt: ir.ForRange, depth: int) -> list[str]:
        # a hidden counter: Python's loop variable takes each value whatever the body does
        pad = "    " * depth
        self._loops += 1
        k, end = f"sm_k{self._loops}", f"sm_end{self._loops}"
        test = "<" if stmt.step > 0 else ">"
        var = c_name(stmt.var.name)
        value = k if stmt.var.type == INT else f"({self.ctype(stmt.var.type)}){k}"
        return [f"{pad}{{",
                f"{pad}    sm_int {k};",
                f"{pad}    sm_int {end} = {self.expr(stmt.stop)};",
                f"{pad}    for ({k} = {self.expr(stmt.start)}; {k} {test} {end}; {k} += "
                f"{stmt.step}) {{",
                f"{pad}        {var} = {value};",
                *self.block(stmt.body, depth + 2),
                f"{pad}    }}",
                f"{pad}}}"]

    # ------------------------------------------------------------ expressions

    def expr(self, e: ir.Expr) -> str:
        if isinstance(e, ir.Const):
            if e.type == FLOAT:
                return float_literal(float(e.value))
            return int_literal(int(e.value))
        if isinstance(e, ir.Var):
            return c_name(e.name)
        if isinstance(e, ir.Load):
            return f"{self.expr(e.array)}.d[{self.index(e)}]"
        if isinstance(e, ir.Slice):
            array = self.expr(e.array)
            lo = "0" if e.lo is None else self.expr(e.lo)
            hi = f"{array}.n" if e.hi is None else self.expr(e.hi)
            return f"{self.use('sm_slice')}({array}, {lo}, {hi})"
        if isinstance(e, ir.Size):
            return f"{self.expr(e.array)}.n"
        if isinstance(e, ir.Unary):
            operand = self.expr(e.operand)
            return {"neg": f"(-{operand})", "pos": operand, "not": f"(!{operand})"}[e.op]
        if isinstance(e, ir.Binary):
            return self.binary(e)
        if isinstance(e, ir.Compare):
            return f"({self.expr(e.left)} {e.op} {self.expr(e.right)})"
        if isinstance(e, ir.Logic):
            op = "&&" if e.op == "and" else "||"
            return f"({self.expr(e.left)} {op} {self.expr(e.right)})"
        if isinstance(e, ir.Select):
            return f"({self.expr(e.cond)} ? {self.expr(e.then)} : {self.expr(e.orelse)})"
        if isinstance(e, ir.Cast):
            return self.cast(e)
        if isinstance(e, ir.Call):
            return f"{e.function}({', '.join(self.expr(a) for a in e.args)})"
        if isinstance(e, ir.Intrinsic):
            return self.intrinsic(e)
        if isinstance(e, ir.MakeTuple):
            items = ", ".join(self.expr(i) for i in e.items)
            return f"(({self.ctype(e.type)}){{{items}}})"
        if isinstance(e, ir.TupleItem):
            return f"{self.expr(e.value)}.v{e.index}"
        raise AssertionError(f"unknown expression {e!r}")

    def index(self, e: ir.Load) -> str:
        if isinstance(e.index, ir.Const) and int(e.index.value) >= 0:
            return int_literal(int(e.index.value))
        return f"{self.use('sm_wrap')}({self.expr(e.index)}, {self.expr(e.array)}.n)"

    def cast(self, e: ir.Cast) -> str:
        value = self.expr(e.value)
        if e.type == BOOL:
            zero = "0.0" if e.value.type == FLOAT else "0"
            return f"({value} != {zero})"
        return f"(({self.ctype(e.type)}){value})"

    def binary(self, e: ir.Binary) -> str:
        left, right = self.expr(e.left), self.expr(e.right)
        if e.op in ("+", "-", "*", "/"):
            return f"({left} {e.op} {right})"
        if e.op in ("//", "%"):
            kind = "f" if e.type == FLOAT else "i"
            name = "floordiv" if e.op == "//" else "mod"
            return f"{self.use(f'sm_{name}_{kind}')}({left}, {right})"
        if e.right.type == INT:
            return f"{self.use('sm_powi')}({left}, {right})"
        return self.power(e.left, e.right, left, right)

    def power(self, base: ir.Expr, exponent: ir.Expr, left: str, right: str) -> str:
        """``base ** exponent`` of floats as LLVM simplifies ``pow`` with a literal."""
        if isinstance(base, ir.Const):
            if base.value == 1.0:
                return "1.0"
            if base.value == 2.0:
                return f"exp2({right})"
        if isinstance(exponent, ir.Const):
            special = {0.0: "1.0", 1.0: left, 2.0: f"({left} * {left})",
                       -1.0: f"(1.0 / {left})"}
            if exponent.value in special:
                return special[float(exponent.value)]
            if exponent.value == 0.5:
                return f"{self.use('sm_pow_half')}({left})"
        return f"pow({left}, {right})"

    def intrinsic(self, e: ir.Intrinsic) -> str:
        args = ", ".join(self.expr(a) for a in e.args)
        if e.name in ("min", "max"):
            kind = "f" if e.type == FLOAT else "i"
            return f"{self.use(f'sm_{e.name}_{kind}')}({args})"
        if e.name == "abs":
            return f"{self.use('sm_abs_i')}({args})"
        if e.type == BOOL:  # the classification macros return any non-zero int
            return f"({e.name}({args}) != 0)"
        return f"{e.name}({args})"


def _names_read(body: tuple[ir.Stmt, ...]) -> set[str]:
    """Names of the variables an IR body reads; a variable assigned (a target, a loop
    counter) is not read by that, an array indexed as a target is."""
    out: set[str] = set()
    for stmt in ir.statements(body):
        for name, value in vars(stmt).items():
            if name in ("body", "orelse"):
                continue
            items = value if isinstance(value, tuple) else (value,)
            for item in items:
                if isinstance(item, ir.Var) and name in ("target", "targets", "var"):
                    continue
                if isinstance(item, ir.Expr):
                    out |= {e.name for e in ir.expressions(item) if isinstance(e, ir.Var)}
    return out
