"""The output formats and the file writes under them, in-process on real files."""

from __future__ import annotations

import io
import json
import math
import os
import stat
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from virbot_tui.core.file_targets import open_target, write_atomically
from virbot_tui.core.planning import Samples
from virbot_tui.output import ROWS_PER_BATCH, SAMPLE_FORMATS, Output, OutputRefused, Writer

DIAGNOSTICS = [
    {
        "file": "x.toml",
        "severity": "warning",
        "code": "implicit-move",
        "line": 2,
        "column": 1,
        "end_column": 3,
        "message": 'é "quoted"',
        "hint": "h",
    }
]
SUMMARY = {"file": "x.toml", "samples": 4, "path_length_mm": 12.5, "seconds": 0.01}

# What the writers of cli.py wrote for golden_samples() before they moved to virbot_tui.output (commit
# 1a50956): rounding, negative zero, u to 10 digits.
CSV_BEFORE = (
    "sample,line,statement,segment,u,x,y,z,pitch,roll,j1,j2,j3,j4,j5,gripper,t\n"
    "0,0,-1,-1,0,169.000000,-0.000000,504.500000,-63.500000,0.000000,0.000000,0.000000,0.000000,0.000000,"
    "0.000000,1,0.000000\n"
    "1,2,0,-1,0.3333333333,123.456789,0.000000,-0.000000,180.000000,-570.000000,-18.400000,35.300000,"
    "-88.300000,53.100000,360.000000,1,0.250000\n"
    "2,3,1,0,1,470.000000,50.000000,380.000000,0.000000,12.345678,-6.100000,50.600000,-89.800000,39.200000,"
    "-0.000000,0,1.500000\n"
    "3,3,1,2,1e-12,100000.000000,-100000.000000,0.500000,-180.000000,90.000000,0.333333,0.666667,-0.000000,"
    "0.000001,0.000002,0,86400.000001\n"
)
JSON_BEFORE = (
    '{"columns": ["sample", "line", "statement", "segment", "u", "x", "y", "z", "pitch", "roll", "j1", "j2", '
    '"j3", "j4", "j5", "gripper", "t"],\n"samples": [\n'
    + ",\n".join(f"[{line}]" for line in CSV_BEFORE.splitlines()[1:])
    + '\n],\n"diagnostics": [{"file": "x.toml", "severity": "warning", "code": "implicit-move", "line": 2, '
    '"column": 1, "end_column": 3, "message": "é \\"quoted\\"", "hint": "h"}],\n"summary": {"file": "x.toml", '
    '"samples": 4, "path_length_mm": 12.5, "seconds": 0.01}}\n'
)


def golden_samples() -> Samples:
    samples = Samples.empty(4)
    samples.pose[:] = [
        [169.0, -0.0, 504.5, -63.5, 0.0],
        [123.4567894, 1e-7, -0.0000005, 179.9999995, -570.0],
        [470.0, 50.0, 380.0, 0.0, 12.3456785],
        [1e5, -1e5, 0.5, -180.0, 90.0],
    ]
    samples.joints[:] = [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [-18.4, 35.3, -88.3, 53.1, 359.9999995],
        [-6.1, 50.6, -89.8, 39.2, -0.0],
        [1.0 / 3.0, 2.0 / 3.0, -1e-9, 1e-6, 0.0000015],
    ]
    samples.line[:] = [0, 2, 3, 3]
    samples.statement[:] = [-1, 0, 1, 1]
    samples.segment[:] = [-1, -1, 0, 2]
    samples.u[:] = [0.0, 1.0 / 3.0, 0.99999999999, 1e-12]
    samples.gripper[:] = [1, 1, 0, 0]
    samples.status[:] = 0
    samples.t[:] = [0.0, 0.25, 1.4999999, 86400.0000005]
    return samples


def random_samples(n: int) -> Samples:
    rng = np.random.default_rng(7)
    samples = Samples.empty(n)
    samples.pose[:] = rng.uniform(-600, 600, (n, 5))
    samples.joints[:] = rng.uniform(-360, 360, (n, 5))
    samples.line[:] = rng.integers(0, 1000, n)
    samples.statement[:] = rng.integers(-1, 100, n)
    samples.segment[:] = rng.integers(-1, 50, n)
    samples.u[:] = rng.uniform(0, 1, n)
    samples.gripper[:] = rng.integers(0, 2, n)
    samples.status[:] = 0
    samples.t[:] = np.cumsum(rng.uniform(0, 0.01, n))
    return samples


def rows(samples: Samples, start: int, stop: int) -> Samples:
    return Samples(*(getattr(samples, name)[start:stop] for name in Samples.__slots__))


def written(writer_class: type[Writer], samples: Samples, cuts: list[int]) -> bytes:
    """What ``writer_class`` writes for ``samples`` handed over in the chunks between ``cuts``."""
    handle = io.BytesIO()
    writer = writer_class(handle)
    try:
        for start, stop in zip([0, *cuts], [*cuts, len(samples)], strict=True):
            writer.write(rows(samples, start, stop))
        writer.finish(DIAGNOSTICS, SUMMARY)
    finally:
        writer.close()
    return handle.getvalue()


def npz_entries(data: bytes) -> list[tuple[str, int, bytes]]:
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        return [(info.filename, info.compress_type, archive.read(info)) for info in archive.infolist()]


def test_the_sample_formats_write_the_bytes_they_wrote_before_the_move() -> None:
    cuts = [1, 1]  # a chunk of one sample, an empty one, then the rest
    assert written(SAMPLE_FORMATS["csv"], golden_samples(), cuts).decode() == CSV_BEFORE
    assert written(SAMPLE_FORMATS["json"], golden_samples(), cuts).decode() == JSON_BEFORE
    entries = npz_entries(written(SAMPLE_FORMATS["npz"], golden_samples(), cuts))
    assert [name for name, _, _ in entries] == [f"{name}.npy" for name in Samples.__slots__]
    for (name, compression, data), array_name in zip(entries, Samples.__slots__, strict=True):
        expected = io.BytesIO()
        np.save(expected, np.ascontiguousarray(getattr(golden_samples(), array_name)))
        assert (compression, data) == (zipfile.ZIP_STORED, expected.getvalue()), name


def test_the_bytes_do_not_depend_on_how_the_samples_are_chunked() -> None:
    samples = random_samples(ROWS_PER_BATCH + 4_000)
    for name, writer_class in SAMPLE_FORMATS.items():
        whole = written(writer_class, samples, [])
        streamed = written(writer_class, samples, [1, 3_000, ROWS_PER_BATCH + 1])
        if name == "npz":  # the zip's entry times are the clock's
            assert npz_entries(whole) == npz_entries(streamed)
        else:
            assert whole == streamed, name
    loaded = np.load(io.BytesIO(whole))
    assert np.array_equal(loaded["joints"], samples.joints) and np.array_equal(loaded["line"], samples.line)


@pytest.mark.parametrize("format_name", sorted(SAMPLE_FORMATS))
@pytest.mark.parametrize(
    ("array", "column", "value", "named"),
    [("pose", 1, math.nan, "y"), ("joints", 4, math.inf, "j5"), ("u", None, -math.inf, "u")],
)
def test_every_writer_refuses_a_non_finite_value_and_leaves_the_file(
    tmp_path: Path, format_name: str, array: str, column: int | None, value: float, named: str
) -> None:
    target = tmp_path / f"previous.{format_name}"
    target.write_bytes(b"the previous run\n")
    samples = golden_samples()
    index = (2,) if column is None else (2, column)
    getattr(samples, array)[index] = value
    with pytest.raises(OutputRefused) as refusal, Output(target, SAMPLE_FORMATS[format_name]) as output:
        output.writer.write(rows(samples, 0, 1))
        output.writer.write(rows(samples, 1, 4))
        output.writer.finish([], {})
    assert str(refusal.value) == (
        f"sample 2 (line 3) has {named} = {value}: refusing to write a value that is not a finite number"
    )
    assert target.read_bytes() == b"the previous run\n"
    assert os.listdir(tmp_path) == [target.name]


# millimetres and degrees as a plan has them, or not numbers at all
finite_or_not = st.floats(-1e6, 1e6) | st.sampled_from([math.nan, math.inf, -math.inf])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(*[finite_or_not] * 5), min_size=1, max_size=6))
def test_json_output_is_strict_json_or_refused(poses: list[tuple[float, ...]]) -> None:
    samples = random_samples(len(poses))
    samples.pose[:] = poses
    handle = io.BytesIO()
    writer = SAMPLE_FORMATS["json"](handle)
    try:
        writer.write(samples)
    except OutputRefused:
        assert not np.isfinite(samples.pose).all()
        assert handle.getvalue() == b""
        return
    writer.finish([], {"samples": writer.count})

    def no_constants(name: str) -> None:
        raise AssertionError(f"{name} in the JSON")

    document = json.loads(handle.getvalue(), parse_constant=no_constants)
    assert np.isfinite(np.array(document["samples"], dtype=float)).all()


# ---------------------------------------------------------------------------------------------------------
# core.file_targets: what workspace saves and every output go through


def test_an_atomic_write_keeps_the_mode_the_owner_and_the_symlink(tmp_path: Path) -> None:
    real = tmp_path / "real.toml"
    real.write_bytes(b"old")
    real.chmod(0o600)
    owner = (1234, 5678) if os.geteuid() == 0 else (os.getuid(), os.getgid())
    os.chown(real, *owner)
    link = tmp_path / "link.toml"
    link.symlink_to(real.name)
    write_atomically(link, b"new")
    assert link.is_symlink() and real.read_bytes() == b"new"
    info = real.stat()
    assert (stat.S_IMODE(info.st_mode), info.st_uid, info.st_gid) == (0o600, *owner)
    assert sorted(os.listdir(tmp_path)) == ["link.toml", "real.toml"]


def test_a_fifo_is_written_through_not_replaced(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # so that opening the writing end does not block
    try:
        with open_target(fifo) as target:
            assert not target.atomic
            target.handle.write(b"through")
            target.commit()
        assert os.read(reader, 100) == b"through"
    finally:
        os.close(reader)
    assert stat.S_ISFIFO(fifo.lstat().st_mode)


def test_discard_removes_the_temporary_file_even_when_closing_it_fails(small_filesystem: Path) -> None:
    target = open_target(small_filesystem / "out.bin")
    target.handle.write(b"x" * 4096)  # buffered: it reaches the file system only when the handle is closed
    with open(small_filesystem / "filler", "wb", buffering=0) as filler, pytest.raises(OSError, match="No space"):
        while True:
            filler.write(b"f" * 4096)
    target.discard()  # the buffered bytes cannot be flushed: no matter
    assert os.listdir(small_filesystem) == ["filler"]
    with open(small_filesystem / "control", "wb", buffering=0) as control, pytest.raises(OSError, match="No space"):
        control.write(b"x" * 4096)  # what closing the target's handle ran into
