"""``slidingmode bench``: the engine timed against pure Python, scipy, python-control and C.

:mod:`~slidingmode.bench.suite` times the loops of :mod:`~slidingmode.bench.loops`
every way; the plain C versions of the loops are package data (``c/``), built
with the system's C compiler when the bench runs. The bench uses the package
as users do: ``simulate``, ``simulate_batch`` and registered blocks.
"""
