"""``virbot run --out``: users' paths come out as they went in, except for the bytes written (issue 10).

Real processes on real files: a FIFO, device nodes made in a temporary folder (never the real /dev/null),
symlinks, modes and owners, signals sent to a running ``virbot run``, a full file system.
"""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from test_cli import CLEAN, POINTS, REPOSITORY, text, virbot

# A fused run of 2,000,001 samples: several seconds of writing, long enough to be signalled in the middle.
LONG_RUN = (
    'version = 1\nrobot = "er4pc"\ncontrol_points = []\n'
    f'program = """\nGP FRONT P1;\nGS FRONT {" ".join(["P1 P2 P3 P4"] * 5)};\n"""\n\n'
    f'[parameters]\ngranularity = 100000\nstrategy = "fused"\n{POINTS}'
)


@pytest.fixture
def files(tmp_path: Path) -> Path:
    """A folder with clean.toml (test_cli's program without errors or warnings)."""
    (tmp_path / "clean.toml").write_text(CLEAN)
    return tmp_path


@pytest.fixture
def expected(files: Path) -> bytes:
    """The CSV of clean.toml, written to a regular file."""
    assert virbot("run", "clean.toml", "--out", "expected.csv", cwd=files).returncode == 0
    return (files / "expected.csv").read_bytes()


def device_node(folder: Path, name: str, minor: int) -> Path:
    """A character device of the memory driver (major 1: 3 null, 7 full) made in ``folder``."""
    path = folder / name
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, minor))
        os.close(os.open(path, os.O_WRONLY))
    except PermissionError as error:
        pytest.skip(f"cannot make or open a device node here ({error.strerror}): it needs root and a dev mount")
    return path


def test_a_fifo_is_written_through_to_its_reader(files: Path, expected: bytes) -> None:
    fifo = files / "samples.fifo"
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.PIPE)
    try:
        result = virbot("run", "clean.toml", "--out", fifo.name, cwd=files)
        received, _ = reader.communicate(timeout=30)
    finally:
        reader.kill()
    assert result.returncode == 0, text(result, "stderr")
    assert received == expected
    assert stat.S_ISFIFO(fifo.lstat().st_mode)


def test_a_device_node_stays_a_device(files: Path) -> None:
    null = device_node(files, "null", 3)
    result = virbot("run", "clean.toml", "--out", "null", cwd=files)
    assert result.returncode == 0, text(result, "stderr")
    assert stat.S_ISCHR(null.lstat().st_mode) and null.lstat().st_rdev == os.makedev(1, 3)

    full = device_node(files, "full", 7)  # as /dev/full: every write fails with ENOSPC
    result = virbot("run", "clean.toml", "--out", "full", cwd=files)
    assert (result.returncode, text(result, "stderr")) == (1, "virbot: cannot write full: no space left on device\n")
    assert stat.S_ISCHR(full.lstat().st_mode)


def test_an_npz_goes_through_a_device_node_as_the_text_formats_do(files: Path) -> None:
    # /dev/null is seekable but always at 0: a zip that seeks back to fill in its entries' sizes must not
    # take its position for the truth there.
    null = device_node(files, "null", 3)
    result = virbot("run", "clean.toml", "--format", "npz", "--out", "null", cwd=files)
    assert result.returncode == 0, text(result, "stderr")
    assert "-> null" in text(result, "stderr")
    assert stat.S_ISCHR(null.lstat().st_mode) and null.lstat().st_rdev == os.makedev(1, 3)


def test_an_npz_named_to_a_terminal_is_refused_as_on_stdout_and_the_terminal_gets_nothing(files: Path) -> None:
    # a real pseudo-terminal, as /dev/tty or /dev/stdout is in an interactive shell: binary would garble it
    leader, follower = os.openpty()
    try:
        terminal = os.ttyname(follower)
        result = virbot("run", "clean.toml", "--format", "npz", "--out", terminal, cwd=files)
        assert result.returncode == 2, text(result, "stderr")
        assert text(result, "stderr") == (
            f"virbot: cannot write {terminal}: it is a terminal, and npz is binary: give --out a file\n"
        )
        os.set_blocking(leader, False)
        with pytest.raises(BlockingIOError):
            os.read(leader, 1024)  # nothing was written to it
        # the text formats are for reading there (read as they come: a terminal holds a few KB)
        os.set_blocking(leader, True)
        shown = bytearray()
        reader = threading.Thread(target=_read_until_closed, args=(leader, shown), daemon=True)
        reader.start()
        assert virbot("run", "clean.toml", "--out", terminal, cwd=files).returncode == 0
        os.close(follower)
        follower = -1
        reader.join(30)
        assert bytes(shown).startswith(b"sample,line,")
    finally:
        os.close(leader)
        if follower >= 0:
            os.close(follower)


def _read_until_closed(descriptor: int, into: bytearray) -> None:
    while True:
        try:
            chunk = os.read(descriptor, 65536)
        except OSError:  # the terminal's other end closed (EIO)
            return
        if not chunk:
            return
        into += chunk


def test_proc_self_fd_writes_to_the_descriptor(files: Path, expected: bytes) -> None:
    for name in ("/proc/self/fd/1", "/dev/stdout"):
        result = virbot("run", "clean.toml", "--out", name, cwd=files)  # stdout is a pipe here
        assert (result.returncode, result.stdout) == (0, expected), text(result, "stderr")


def test_a_symlink_stays_a_link_to_its_replaced_target(files: Path, expected: bytes) -> None:
    (files / "real.csv").write_text("the previous run\n")
    (files / "link.csv").symlink_to("real.csv")
    assert virbot("run", "clean.toml", "--out", "link.csv", cwd=files).returncode == 0
    assert os.readlink(files / "link.csv") == "real.csv"
    assert (files / "real.csv").read_bytes() == expected
    assert not list(files.glob(".*.tmp"))


def test_an_existing_file_keeps_its_mode_owner_and_group(files: Path, expected: bytes) -> None:
    private = files / "private.csv"
    private.write_text("the previous run\n")
    private.chmod(0o600)
    owner = (1234, 5678) if os.geteuid() == 0 else (os.getuid(), os.getgid())  # root may give it away
    os.chown(private, *owner)
    assert virbot("run", "clean.toml", "--out", "private.csv", cwd=files).returncode == 0
    info = private.stat()
    assert (stat.S_IMODE(info.st_mode), info.st_uid, info.st_gid) == (0o600, *owner)
    assert private.read_bytes() == expected


def test_bad_output_paths_are_refused_before_anything_is_written(files: Path) -> None:
    read_only = files / "read-only.csv"
    read_only.write_text("keep me\n")
    read_only.chmod(0o444)
    (files / "folder").mkdir()
    before = sorted(os.listdir(files))
    for out, complaint in (
        ("read-only.csv", "cannot write read-only.csv: it is read-only: make it writable or choose another file"),
        ("newdir/", "cannot write newdir/: the name ends with '/', so it names a folder: give a file name"),
        ("folder/", "cannot write folder/: the name ends with '/', so it names a folder: give a file name"),
        ("folder", "cannot write folder: it is a folder, not a file"),
        ("newdir/x.csv", "cannot write newdir/x.csv: the folder newdir does not exist"),
        ("", "cannot write '': an empty file name: give a path"),
    ):
        result = virbot("run", "clean.toml", "--out", out, cwd=files)
        assert (result.returncode, text(result, "stderr")) == (2, f"virbot: {complaint}\n"), out
    assert sorted(os.listdir(files)) == before and os.listdir(files / "folder") == []
    assert read_only.read_text() == "keep me\n"


@pytest.mark.parametrize("command", [["run", "clean.toml"], ["export", "clean.toml", "--to", "csv"]])
def test_a_folder_without_write_permission_is_read_only_even_to_root(files: Path, command: list[str]) -> None:
    folder = files / "locked"
    folder.mkdir()
    (folder / "old.csv").write_text("keep me\n")
    folder.chmod(0o555)
    (files / "into-locked.csv").symlink_to("locked/new.csv")
    try:
        for out, complaint in (
            ("locked/new.csv", "the folder locked is read-only"),
            ("locked/old.csv", "the folder locked is read-only"),
            ("into-locked.csv", f"the folder {folder} is read-only"),
        ):
            result = virbot(*command, "--out", out, cwd=files)
            assert (result.returncode, text(result, "stderr")) == (
                2,
                f"virbot: cannot write {out}: {complaint}: make it writable or write elsewhere\n",
            )
        assert os.listdir(folder) == ["old.csv"] and (folder / "old.csv").read_text() == "keep me\n"
    finally:
        folder.chmod(0o755)


def test_a_link_into_a_missing_folder_names_that_folder_and_an_empty_name_is_quoted(files: Path) -> None:
    (files / "dangling.csv").symlink_to("nowhere/x.csv")
    for command in (["run", "clean.toml"], ["export", "clean.toml", "--to", "ros2"]):
        result = virbot(*command, "--out", "dangling.csv", cwd=files)
        said = f"virbot: cannot write dangling.csv: the folder {files / 'nowhere'} does not exist\n"
        assert (result.returncode, text(result, "stderr")) == (2, said)
        result = virbot(*command, "--out", "", cwd=files)
        assert (result.returncode, text(result, "stderr")) == (
            2,
            "virbot: cannot write '': an empty file name: give a path\n",
        )


@pytest.mark.parametrize("command", [["run", "clean.toml"], ["export", "clean.toml", "--to", "ros2"]])
def test_a_symlink_loop_is_named_as_the_system_names_it(files: Path, command: list[str]) -> None:
    (files / "loop.csv").symlink_to("round.csv")
    (files / "round.csv").symlink_to("loop.csv")
    result = virbot(*command, "--out", "loop.csv", cwd=files)
    assert (result.returncode, text(result, "stderr")) == (
        2,
        "virbot: cannot write loop.csv: too many levels of symbolic links\n",
    )
    assert os.readlink(files / "loop.csv") == "round.csv" and os.readlink(files / "round.csv") == "loop.csv"


@pytest.mark.parametrize(
    ("signum", "said"),
    [(signal.SIGTERM, "terminated"), (signal.SIGHUP, "hangup"), (signal.SIGINT, "interrupted")],
)
def test_a_signal_during_a_long_run_removes_the_temporary_file(files: Path, signum: int, said: str) -> None:
    (files / "long.toml").write_text(LONG_RUN)
    (files / "out.csv").write_text("the previous run\n")
    process = subprocess.Popen(
        [sys.executable, "-m", "virbot_tui", "run", "long.toml", "--out", "out.csv"],
        cwd=files,
        stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
    )
    try:
        deadline = time.monotonic() + 60
        while not any(path.stat().st_size for path in files.glob(".out.csv.*.tmp")):  # writing has begun
            assert process.poll() is None and time.monotonic() < deadline, "the run ended before it was signalled"
            time.sleep(0.01)
        process.send_signal(signum)
        _, errors = process.communicate(timeout=60)
    finally:
        process.kill()
    assert (process.returncode, errors.decode()) == (128 + signum, f"virbot: {said}\n")
    assert not list(files.glob("*.tmp")) and not list(files.glob(".*.tmp"))
    assert (files / "out.csv").read_text() == "the previous run\n"


def test_a_full_disk_is_one_line_and_leaves_no_temporary_file(files: Path, small_filesystem: Path) -> None:
    (small_filesystem / "out.npz").write_bytes(b"the previous run\n")
    out = small_filesystem.relative_to(files) / "out.npz"
    for strategy in ("two-pass", "fused"):
        result = virbot("run", "clean.toml", "--out", out, "--strategy", strategy, cwd=files)
        assert (result.returncode, text(result, "stderr")) == (
            1,
            f"virbot: cannot write {out}: no space left on device\n",
        )
        assert os.listdir(small_filesystem) == ["out.npz"]
        assert (small_filesystem / "out.npz").read_bytes() == b"the previous run\n"
