"""Atomic file writes: a crash leaves either the old file or the new one, never half."""

from __future__ import annotations

import contextlib
import json
import os
import secrets
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any


def _temporary(folder: Path, name: str) -> Path:
    """A new empty file in ``folder``, created with mode 0o666 so that the user's
    umask sets its permissions (``tempfile.mkstemp`` would make it 0o600, and a
    rename keeps the mode)."""
    while True:
        tmp = folder / f".{name}.{secrets.token_hex(6)}.tmp"
        try:
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
        except FileExistsError:  # another writer drew the same name: draw again
            continue
        return tmp


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], exclusive: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success, move it onto ``path``.

    The temporary file is in the same directory, so the final move is atomic on
    POSIX and Windows, and it has the mode a new file of the user's gets. On any
    exception the temporary file is removed and ``path`` is left untouched.

    Parameters
    ----------
    path : path
        The file to write.
    exclusive : bool
        Never replace an existing ``path``: publish by a hard link, which fails
        with :class:`FileExistsError` (the temporary file removed) when another
        writer has published ``path`` first.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp_path = _temporary(target.parent, target.name)
    try:
        yield tmp_path
        with open(tmp_path, "rb") as fh:
            os.fsync(fh.fileno())
        if exclusive:
            os.link(tmp_path, target)
            tmp_path.unlink()
        else:
            os.replace(tmp_path, target)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise


def write_with(path: str | os.PathLike[str], writer: Callable[[Path], Any]) -> Path:
    """Call ``writer(tmp)`` to write a temporary file, then move it onto ``path``."""
    with atomic_path(path) as tmp:
        writer(tmp)
    return Path(path)


def write_text(path: str | os.PathLike[str], text: str, exclusive: bool = False) -> Path:
    """Atomically write ``text`` to ``path`` (see :func:`atomic_path` for ``exclusive``)."""
    with atomic_path(path, exclusive) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_json(path: str | os.PathLike[str], data: Any) -> Path:
    """Atomically write ``data`` as indented JSON (non-finite floats become null)."""
    return write_text(path, json.dumps(_finite(data), indent=2, sort_keys=False) + "\n")


def _finite(obj: Any) -> Any:
    """Replace NaN and infinities by None so the JSON is standard."""
    if isinstance(obj, float):
        return obj if obj == obj and abs(obj) != float("inf") else None
    if isinstance(obj, dict):
        return {str(k): _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return _finite(obj.item())
    if hasattr(obj, "tolist"):
        return _finite(obj.tolist())
    return obj
