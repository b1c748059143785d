"""Atomic writes: the user's umask, nothing half written, exclusive publishing."""

from __future__ import annotations

import os

import pytest

from slidingmode.atomic import atomic_path, write_json, write_text


@pytest.fixture
def umask_027():
    old = os.umask(0o027)
    try:
        yield
    finally:
        os.umask(old)


def test_files_get_the_mode_of_the_users_umask(tmp_path, umask_027) -> None:
    write_text(tmp_path / "a.txt", "new")
    write_json(tmp_path / "b.json", {"x": 1})
    (tmp_path / "c.txt").write_text("old")
    os.chmod(tmp_path / "c.txt", 0o600)
    write_text(tmp_path / "c.txt", "replaced")
    for name in ("a.txt", "b.json", "c.txt"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o640, name


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path) -> None:
    (tmp_path / "a.txt").write_text("old")
    with pytest.raises(RuntimeError), atomic_path(tmp_path / "a.txt") as tmp:
        tmp.write_text("half")
        raise RuntimeError("disk full")
    assert (tmp_path / "a.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_an_exclusive_write_never_replaces_a_published_file(tmp_path) -> None:
    write_text(tmp_path / "m.py", "first", exclusive=True)
    with pytest.raises(FileExistsError):
        write_text(tmp_path / "m.py", "second", exclusive=True)
    assert (tmp_path / "m.py").read_text() == "first"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.py"]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_full_disk_is_an_oserror_and_the_old_file_stays(tmp_path) -> None:
    (tmp_path / "a.txt").write_text("old")
    with pytest.raises(OSError), atomic_path(tmp_path / "a.txt") as tmp, \
            open("/dev/full", "w") as full:
        tmp.write_text("new")
        full.write("x" * 65536)
        full.flush()  # ENOSPC, as a write to a full disk
    assert (tmp_path / "a.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]
