"""Cores outside the subset the C export translates, one construct each (never run)."""

from __future__ import annotations

import numpy as np
from numba import njit

from slidingmode.compiled import compiled


def plain_helper(x):
    return 2.0 * x


@compiled
def bump(st):
    st[0] += 1.0
    return st[0]


@compiled
def numpy_call(t, s, p, st, info, u):
    u[0] = np.sqrt(s[0])


@compiled
def list_literal(t, s, p, st, info, u):
    gains = [1.0, 2.0]
    u[0] = gains[0] * s[0]


@compiled
def calls_plain_python(t, s, p, st, info, u):
    u[0] = plain_helper(s[0])


@compiled
def writing_call_inside_an_expression(t, s, p, st, info, u):
    u[0] = 1.0 + bump(st)


@compiled
def float_and(t, s, p, st, info, u):
    u[0] = s[0] and s[1]


@compiled
def integer_power_of_an_integer(t, s, p, st, info, u):
    n = int(p[0])
    u[0] = n ** 2


@compiled
def returns_on_one_path(x):
    if x > 0.0:
        return 1.0


@compiled
def calls_returns_on_one_path(t, s, p, st, info, u):
    u[0] = returns_on_one_path(s[0])


@compiled
def array_arithmetic(t, s, p, st, info, u):
    u[0] = (s + p)[0]


@njit(fastmath=True)
def fast_core(t, s, p, st, info, u):
    u[0] = -s[0]


@compiled
def writes_its_parameters(t, s, p, st, info, u):
    p[0] = s[0]
    u[0] = -p[0]


@compiled
def widens_an_int(n):
    n = n / 2
    return n


@compiled
def calls_widens_an_int(t, s, p, st, info, u):
    u[0] = widens_an_int(int(p[0]))
