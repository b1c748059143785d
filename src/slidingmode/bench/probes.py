"""Measurements that need a fresh process: time to the first step, peak memory.

Run as ``python <this file> MODE LOOP``; prints one JSON object. The bench runs
it as a script: ``python -m slidingmode.bench.probes`` would import
``slidingmode`` before the clock starts (fine for ``long``, not ``first-step``).

``first-step``
    import slidingmode, build the loop and simulate one sample: the seconds of
    the import and of that first call (compile or cache load included).
``memory``
    run the whole loop as the bench times it; peak resident memory in MB, and
    the peak after the imports alone.
``long``
    ``LOOP`` is a step count: loop (a) with dt = Te/1000 for that many steps,
    recording every 1000th sample; peak resident memory and seconds.
"""

from __future__ import annotations

import time

START = time.perf_counter()

import json  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402


def peak_mb() -> float:
    """Peak resident set size of this process, MB.

    Linux's ``VmHWM``: ``ru_maxrss`` would also count the parent process, whose
    peak survives the fork and exec that started this one.
    """
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def main(mode: str, arg: str) -> dict[str, float]:
    import slidingmode
    from slidingmode.bench.loops import LOOPS, twisting_double_integrator

    imported = time.perf_counter()
    baseline = peak_mb()
    if mode == "first-step":
        kw = LOOPS[arg].build()
        slidingmode.simulate(**(kw | {"t_final": kw["Te"]}))
        return {"import_s": imported - START, "first_step_s": time.perf_counter() - imported}
    if mode == "memory":
        slidingmode.simulate(**LOOPS[arg].build())
        return {"peak_mb": peak_mb(), "import_peak_mb": baseline}
    if mode == "long":
        kw = twisting_double_integrator()
        steps = int(float(arg))
        m_sub = 1000
        kw |= {"dt": kw["Te"] / m_sub, "t_final": steps // m_sub * kw["Te"], "decimate": 1000}
        t0 = time.perf_counter()
        res = slidingmode.simulate(**kw)
        return {"seconds": time.perf_counter() - t0, "peak_mb": peak_mb(),
                "import_peak_mb": baseline, "steps": steps, "rows": int(res.t.size)}
    raise SystemExit(f"unknown mode {mode!r}")


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1], sys.argv[2])))
