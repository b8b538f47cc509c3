"""Reading a workspace file into a :class:`Workspace` (or the reasons it cannot be used), and saving one
atomically."""

from __future__ import annotations

import tomllib
from pathlib import Path

import tomlkit

from ..diagnostics import Diagnostic, show_value
from ..files import reason, write_atomically
from ..parameters import ParameterSpec, parameter_specs
from .checks import ROBOT_NAME, TOP_LEVEL_KEYS, WORKSPACE_VERSION, Checker
from .document import Workspace
from .source_map import NOWHERE, SourceMap
from .toml_errors import toml_error


class WorkspaceError(Exception):
    """A workspace file that cannot be read or written at all; the message is one line."""


def loads_workspace(text: str, path: Path | str | None = None) -> tuple[Workspace | None, list[Diagnostic]]:
    """Read a workspace from TOML text; None (with the reasons) when the text cannot be used at all."""
    source = SourceMap(text)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        return None, [toml_error(source, str(error))]
    except RecursionError:
        return None, [_unusable("the file nests arrays or tables too deeply to read")]
    except ValueError as error:  # tomllib lets Python's own limits through, e.g. on integers of 5000 digits
        return None, [_unusable(f"the file cannot be read: {str(error).split(';')[0]}")]
    try:
        document = tomlkit.parse(text)
        exact = document.as_string() == text
    except Exception as error:  # tomlkit fails in assorted ways on input that tomllib accepts
        return None, [_unusable(f"the file cannot be edited safely: {error}")]
    if not exact:
        return None, [_unusable("the file cannot be edited without changing its formatting")]

    if not data:
        what = "the file is empty" if not text.strip() else "the file holds only comments"
        return None, [
            Diagnostic.at(
                NOWHERE,
                "error",
                "invalid-file",
                f"{what}: a workspace needs at least a version and a program",
                'write version = 1, then program = """ with the statements, one a line, and """ after them',
            )
        ]
    checker = Checker(source)
    checker.version(data)
    checker.robot(data)
    program = checker.program(data)
    parameters = checker.parameters(checker.table(data, "parameters"))
    limits = checker.limits(checker.table(data, "limits"))
    point_table = checker.table(data, "points")
    points = checker.points(point_table)
    control_points = checker.control_points(data, point_table, points)
    obstacles = checker.obstacles(data)
    approach = checker.approach(data)
    for key, value in data.items():
        if key not in TOP_LEVEL_KEYS:
            checker.unknown_key((key,), value, TOP_LEVEL_KEYS, "invalid-file")
    if checker.structural:
        return None, checker.diagnostics
    program_line, program_column = source.program_start()
    workspace = Workspace(
        path=Path(path) if path is not None else None,
        document=document,
        points=points,
        control_points=control_points,
        program=program,
        parameters=parameters,
        limits=limits,
        program_line=program_line,
        program_column=program_column,
        obstacles=obstacles,
        approach=approach,
    )
    return workspace, checker.diagnostics


def _unusable(message: str) -> Diagnostic:
    return Diagnostic.at(NOWHERE, "error", "invalid-file", message, "check the file in a text editor")


def load_workspace(path: Path | str) -> tuple[Workspace | None, list[Diagnostic]]:
    """Read a workspace file. WorkspaceError when it cannot be read; None when it cannot be used."""
    if str(path) == "":
        raise WorkspaceError("an empty file name: give the path of a workspace file")
    path = Path(path)
    raw = _read_bytes(path)
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise WorkspaceError(
            f"{path}: UTF-16 text, not UTF-8: save it as UTF-8 (on Windows, PowerShell's '>' writes UTF-16)"
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        raise WorkspaceError(f"{path}: not UTF-8 text (byte 0x{raw[error.start]:02x} on line {line})") from None
    return loads_workspace(text.removeprefix("\ufeff"), path)


def _read_bytes(path: Path) -> bytes:
    reasons: list[tuple[type[OSError], str]] = [
        (IsADirectoryError, "is a directory, not a workspace file"),
        (FileNotFoundError, "no such file"),
        (PermissionError, "permission denied"),
    ]
    try:
        return path.read_bytes()
    except OSError as error:
        reason = next((text for kind, text in reasons if isinstance(error, kind)), error.strerror or str(error))
        raise WorkspaceError(f"{path}: {reason}") from None


def save_workspace(workspace: Workspace, path: Path | str | None = None) -> Path:
    """Write ``workspace`` to ``path`` (default: where it came from) atomically; returns the path written.

    The text goes to a temporary file in the same folder, is flushed to disk and then renamed over the
    target, so the target is always either the old file or the complete new one (``core.files``). The target
    keeps its permissions (a new file gets the usual ones) and a symlink stays a symlink. ValueError when
    there is nothing valid to write; WorkspaceError when the file cannot be written.
    """
    if not isinstance(workspace, Workspace):
        raise ValueError("refusing to save: the workspace did not load, so there is nothing valid to write")
    target = Path(path) if path is not None else workspace.path
    if target is None:
        raise ValueError("the workspace has no file yet: give a path to save it to")
    text = workspace.dumps()
    try:
        tomllib.loads(text)
        encoded = text.encode("utf-8")
    except (tomllib.TOMLDecodeError, UnicodeEncodeError) as error:
        raise ValueError(f"refusing to save {target}: the edited document would not read back ({error})") from None
    try:
        write_atomically(target, encoded)
    except OSError as error:
        raise WorkspaceError(f"cannot save {target}: {reason(error)}") from None
    workspace.path = target
    return target


def _parameter_line(spec: ParameterSpec) -> str:
    """``name = default   # meaning: allowed values``, as a new workspace lists its parameters."""
    assignment = f"{spec.name} = {show_value(spec.default)}"
    comment = spec.description if spec.kind is bool else f"{spec.description} ({spec.expectation})"
    return f"{assignment:<23} # {comment}\n"


_NEW_WORKSPACE = f'''version = {WORKSPACE_VERSION}
robot = "{ROBOT_NAME}"
control_points = []   # the Control Points list of the editor
approach = "FRONT"    # the approach it is checked with: FRONT, UP, BACK, FIXED or FREE
program = """
"""
# Boxes the arm must keep clear of, besides the table it stands on (z = 0), in mm in the arm's base frame:
# [[obstacles]]
# name = "fixture"
# min = [250.0, -50.0, 0.0]     # the lowest corner (x, y, z)
# max = [350.0, 50.0, 80.0]     # the highest corner

[parameters]
{"".join(_parameter_line(spec) for spec in parameter_specs())}
[points]
'''


def new_workspace() -> Workspace:
    """An empty workspace with default parameters and no file yet."""
    workspace, diagnostics = loads_workspace(_NEW_WORKSPACE)
    assert workspace is not None and not diagnostics, diagnostics
    return workspace
