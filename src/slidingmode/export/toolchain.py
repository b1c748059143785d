"""Build an exported controller with a C compiler, run its driver, measure its code.

``EXACT`` are the flags under which the C computes numba's numbers bit for bit:
any optimisation level, but no contraction of ``a * b + c`` into a fused
multiply-add (GCC contracts by default outside ISO modes; numba never does).
"""

from __future__ import annotations

import shutil
import struct
import subprocess
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from slidingmode.bench.c_loops import compiler as host_compiler
from slidingmode.export.c_module import CSources
from slidingmode.export.harness import Episode, driver_source, read_outputs, write_inputs
from slidingmode.export.plan import DigitalPlan

#: the language the exported files are written in, as strict as GCC checks it
STRICT = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")
#: no fused multiply-add: the C then rounds as numba does
EXACT = ("-O2", "-ffp-contract=off")
#: a Cortex-M4 with its single-precision FPU (double arithmetic in software)
CORTEX_M4 = ("-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16")
ARM_EABI_GCC = "arm-none-eabi-gcc"

SHF_WRITE, SHF_ALLOC, SHF_EXECINSTR = 0x1, 0x2, 0x4


class ToolchainError(RuntimeError):
    """A compiler is missing, fails, or a built program fails; the message says which."""


def cross_compiler() -> str | None:
    """``arm-none-eabi-gcc`` on the PATH, or None."""
    return shutil.which(ARM_EABI_GCC)


def _run(cmd: Sequence[str], what: str) -> subprocess.CompletedProcess[str]:
    try:
        proc = subprocess.run(list(cmd), capture_output=True, text=True, check=False)
    except OSError as exc:
        raise ToolchainError(f"{what}: {' '.join(cmd)} failed: {exc}") from exc
    if proc.returncode != 0:
        raise ToolchainError(f"{what}: {' '.join(cmd)} exited with {proc.returncode}:\n"
                             f"{proc.stderr.strip()}")
    return proc


def compile_object(sources: CSources, folder: Path, compiler: str | None = None,
                   flags: Sequence[str] = EXACT, suffix: str = "") -> Path:
    """Write the controller's files into ``folder`` and compile its ``.c`` alone
    (``-c``) under :data:`STRICT` and ``flags``; returns the object file."""
    cc = compiler or host_compiler()
    if cc is None:
        raise ToolchainError("no C compiler: neither $CC nor cc on the PATH")
    _, c_file = sources.write(folder)
    obj = folder / f"sm_{sources.name}{suffix}.o"
    _run([cc, *STRICT, *flags, "-c", str(c_file), "-o", str(obj)], "compiling the export")
    return obj


def build_driver(sources: CSources, folder: Path, compiler: str | None = None,
                 flags: Sequence[str] = EXACT) -> Path:
    """Compile the controller with the replay driver (:mod:`slidingmode.export.harness`)
    into one executable in ``folder``."""
    cc = compiler or host_compiler()
    if cc is None:
        raise ToolchainError("no C compiler: neither $CC nor cc on the PATH")
    _, c_file = sources.write(folder)
    driver = folder / f"driver_{sources.name}.c"
    driver.write_text(driver_source(sources.name), encoding="utf-8")
    exe = folder / f"driver_{sources.name}"
    _run([cc, *STRICT, *flags, "-I", str(folder), str(c_file), str(driver), "-o", str(exe),
          "-lm"], "building the replay driver")
    return exe


def run_driver(exe: Path, plan: DigitalPlan, episodes: list[Episode], folder: Path,
               repeats: int = 0, runner: Sequence[str] = ()
               ) -> tuple[list[dict[str, np.ndarray]], float | None]:
    """Replay ``episodes`` through the driver; returns its outputs per episode
    (:func:`~slidingmode.export.harness.read_outputs`) and None or, with ``repeats``,
    the best time per step of the first episode in ns (that episode is timed, its
    outputs not written). ``runner`` prefixes the command (an emulator)."""
    inputs, outputs = folder / "inputs.f64", folder / "outputs.f64"
    write_inputs(inputs, episodes)
    cmd = [*runner, str(exe), str(inputs), str(outputs)] + ([str(repeats)] if repeats else [])
    proc = _run(cmd, "running the replay driver")
    if not repeats:
        return read_outputs(outputs, plan, episodes), None
    return read_outputs(outputs, plan, episodes[1:]), float(proc.stdout.split()[0])


def section_sizes(obj: Path) -> dict[str, int]:
    """Bytes of code (``text``), of read-only data (``rodata``: constants) and of
    writable data (``data``) in an ELF object file, 32- or 64-bit."""
    raw = obj.read_bytes()
    if raw[:4] != b"\x7fELF":
        raise ToolchainError(f"{obj} is not an ELF object file")
    wide, order = raw[4] == 2, "<" if raw[5] == 1 else ">"
    if wide:
        shoff, = struct.unpack_from(order + "Q", raw, 0x28)
        entsize, count = struct.unpack_from(order + "HH", raw, 0x3A)
        fmt, flags_at, size_at = order + "Q", 8, 32
    else:
        shoff, = struct.unpack_from(order + "I", raw, 0x20)
        entsize, count = struct.unpack_from(order + "HH", raw, 0x2E)
        fmt, flags_at, size_at = order + "I", 8, 20
    out = {"text": 0, "rodata": 0, "data": 0}
    for i in range(count):
        base = shoff + i * entsize
        flags, = struct.unpack_from(fmt, raw, base + flags_at)
        size, = struct.unpack_from(fmt, raw, base + size_at)
        if not flags & SHF_ALLOC:
            continue
        key = "text" if flags & SHF_EXECINSTR else "data" if flags & SHF_WRITE else "rodata"
        out[key] += size
    return out
