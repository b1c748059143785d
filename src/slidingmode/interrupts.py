"""Ctrl-C that is never lost: recorded when it comes, held back while files are published.

Python raises KeyboardInterrupt wherever the main thread happens to be; when
that is a weakref callback or a ``__del__`` (garbage collection), the
exception is printed as "ignored" and the program goes on as if no Ctrl-C had
come. :func:`watching` records every SIGINT as well, so that
:func:`requested` still says so, and code about to publish results checks it
first. :func:`held` defers a SIGINT over a few renames that must all happen.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

_requested = threading.Event()


def requested() -> bool:
    """Whether a SIGINT has come since :func:`watching` began (even one Python lost)."""
    return _requested.is_set()


def check() -> None:
    """Raise KeyboardInterrupt if a SIGINT came (one lost in a finalizer too)."""
    if _requested.is_set():
        raise KeyboardInterrupt


def _record(signum: int, frame: FrameType | None) -> None:
    _requested.set()
    raise KeyboardInterrupt


def _in_main_thread() -> bool:
    # only the main thread can set a signal handler
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def watching() -> Iterator[None]:
    """Record every SIGINT while the body runs (it still raises KeyboardInterrupt)."""
    if not _in_main_thread():
        yield
        return
    _requested.clear()
    previous = signal.signal(signal.SIGINT, _record)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _requested.clear()


@contextlib.contextmanager
def held() -> Iterator[None]:
    """Hold SIGINT back while the body runs; raise KeyboardInterrupt after it if one came."""
    if not _in_main_thread():
        yield
        return
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        raise KeyboardInterrupt
