"""Rigid, inelastic end stops of a mechanical coordinate (piston end caps, arm stops).

A coordinate ``q`` with velocity ``q'`` is confined to ``[lo, hi]``: at a stop,
the reaction of the stop cancels any acceleration pushing further out
(:func:`stop_acceleration`, used in the plant's rhs so that no integration
stage leaves the range), and after each integration step the projection puts
``q`` back on the stop and absorbs an outward velocity (:func:`stop_projection`,
used in the plant's ``project_core``).
"""

from __future__ import annotations

from slidingmode.compiled import compiled


@compiled
def stop_acceleration(q, q_dot, q_ddot, lo, hi):
    """``q''`` with the stop's reaction: 0 when resting on a stop and pushed outwards."""
    if (q >= hi and q_dot >= 0.0 and q_ddot > 0.0) or (q <= lo and q_dot <= 0.0
                                                         and q_ddot < 0.0):
        return 0.0
    return q_ddot


@compiled
def stop_projection(x, i_q, i_q_dot, lo, hi):
    """Put ``x[i_q]`` back into ``[lo, hi]``; an outward velocity ``x[i_q_dot]`` becomes 0."""
    if x[i_q] >= hi:
        x[i_q] = hi
        x[i_q_dot] = min(x[i_q_dot], 0.0)
    elif x[i_q] <= lo:
        x[i_q] = lo
        x[i_q_dot] = max(x[i_q_dot], 0.0)
