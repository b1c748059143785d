"""A command's output files as one set: written into a hidden folder, then published together.

``simulate`` writes its trajectory, sidecar, metrics and figure; a reader of
``--out`` must never find the new trajectory beside the old figure. The files
are written into a staging folder inside ``--out`` (on the same file system,
so a move is a rename) and moved onto their names at the end, with Ctrl-C
held back and the folder locked against another publisher for those few
renames. An error or Ctrl-C before then removes the staging folder and leaves
the old set as it was (and no ``--out`` folder if there was none); so does a
Ctrl-C that Python lost (:mod:`slidingmode.interrupts`). Opening the
set creates ``--out`` and the staging folder: a folder that cannot be written
is refused before anything runs.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from types import TracebackType

from slidingmode import interrupts
from slidingmode.errors import ConfigError
from slidingmode.pauses import pause

#: the start of a staging folder's name (one left behind by a killed process can be deleted)
STAGING_PREFIX = ".slidingmode-staging-"


class OutputSet:
    """The files of one command's result in ``folder``, published as a set.

    Parameters
    ----------
    folder : path
        The ``--out`` folder; created if absent.
    owned : iterable of str
        Every file name the command may write there. Publishing a set removes
        the owned names it does not hold (the csv trajectory of an earlier
        parquet run, a partial trajectory of an earlier divergence), so the
        folder holds one set; no other file of the folder is touched.
    """

    def __init__(self, folder: str | os.PathLike[str], owned: Iterable[str] = ()) -> None:
        self.folder = Path(folder)
        self.owned = frozenset(owned)
        self.staging = self.folder
        self.published = False
        self.created: list[Path] = []  # the folders opening the set made, deepest first

    def __enter__(self) -> OutputSet:
        self.created = [f for f in (self.folder, *self.folder.parents) if not f.exists()]
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            self.staging = Path(tempfile.mkdtemp(prefix=STAGING_PREFIX, dir=self.folder))
        except OSError as exc:
            reason = "a file is in the way" if isinstance(
                exc, FileExistsError | NotADirectoryError) else exc.strerror
            raise ConfigError(f"--out={str(self.folder)!r} is not a folder this user can write "
                              f"to ({reason})") from None
        taken = sorted(n for n in self.owned if (self.folder / n).is_dir())
        if taken:
            self.__exit__(ConfigError, None, None)
            raise ConfigError(f"--out={str(self.folder)!r}: {taken[0]!r} is a folder; it is "
                              "left as it is: give another --out")
        return self

    def path(self, name: str) -> Path:
        """Where to write the file ``name`` of the set (in the staging folder)."""
        return self.staging / name

    def publish(self) -> list[Path]:
        """Move every written file onto its name in the folder; returns them."""
        interrupts.check()
        names = sorted(p.name for p in self.staging.iterdir() if not p.name.startswith("."))
        with interrupts.held(), _locked(self.folder):
            pause("publishing")
            for name in names:
                os.replace(self.staging / name, self.folder / name)
            for name in sorted(self.owned - set(names)):
                (self.folder / name).unlink(missing_ok=True)
        self.published = True
        return [self.folder / name for name in names]

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        try:
            if kind is None and not self.published:
                self.publish()
        finally:
            shutil.rmtree(self.staging, ignore_errors=True)
            for folder in self.created if not self.published else ():
                with contextlib.suppress(OSError):  # another process wrote into it: it stays
                    folder.rmdir()


@contextlib.contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """An exclusive lock on ``folder`` against another process publishing into it."""
    try:
        import fcntl
    except ImportError:  # Windows: the renames are not serialised
        yield
        return
    fd = os.open(folder, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock
