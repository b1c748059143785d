"""Skip the C export's tests that build C when the machine has no C compiler."""

from __future__ import annotations

import pytest

from slidingmode.bench.c_loops import compiler

needs_cc = pytest.mark.skipif(compiler() is None,
                              reason="no C compiler ($CC or cc on the PATH): the C export's "
                                     "bit-for-bit tests compile C")
