"""C99 export of a run's digital controller, translated from the blocks' compiled cores.

``slidingmode export-c RUN.toml -o DIR`` writes ``sm_<name>.h`` and ``sm_<name>.c``
(:mod:`slidingmode.export.c_module`). The pipeline keeps the language-independent
steps apart, so that another back end (a lock-step ensemble engine) can reuse them:

* :mod:`~slidingmode.export.plan`: the blocks of the run bound as the simulator
  binds them, and the order of their cores in a sample;
* :mod:`~slidingmode.export.translate`: the Python source of each core and of the
  compiled helpers it calls, to the typed IR of :mod:`~slidingmode.export.ir`;
* :mod:`~slidingmode.export.c_emit`: the IR to C99 functions;
* :mod:`~slidingmode.export.harness`, :mod:`~slidingmode.export.toolchain`,
  :mod:`~slidingmode.export.verify`: a driver that replays inputs through the C, its
  build, and the comparison with the compiled cores bit for bit.
"""
