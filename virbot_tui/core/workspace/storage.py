"""Reading a workspace file into a :class:`Workspace` (or the reasons it cannot be used), and saving one
atomically."""

from __future__ import annotations

import stat
import sys
import tomllib
from dataclasses import replace
from pathlib import Path
from typing import Literal

from ..diagnostics import Diagnostic, show_value, shown_name
from ..errors import EditRefused, VirbotError
from ..file_targets import reason, write_atomically
from ..memory import is_out_of_memory, memory_limits, memory_shortfall
from ..parameters import ParameterRule, parameter_rules
from .checks import ROBOT_NAME, TOP_LEVEL_KEYS, WORKSPACE_VERSION, Checker
from .document import NotEditable, Workspace, editing_memory
from .origin import BYTE_ORDER_MARK, DiskState, TextForm
from .shape import key_problem, nesting_problem
from .source_map import KEY_LINE, NOWHERE, SourceMap
from .toml_errors import toml_error

# The largest workspace file read (bytes): some 150,000 points, or a program of a million short lines.
LARGEST_FILE = 8 * 2**20


class WorkspaceError(VirbotError):
    """A workspace file that cannot be read or written at all; the message is one line."""


def loads_workspace(
    text: str, path: Path | str | None = None, *, editable: bool = True
) -> tuple[Workspace | None, list[Diagnostic]]:
    """Read a workspace from TOML text; None (with the reasons) when the text cannot be used at all.

    ``editable``: parse it for editing now (tomlkit, ten times the cost of reading it), so that a file that
    cannot be edited safely gives no workspace here rather than a NotEditable at its first edit. Reading
    alone (``virbot check``, ``run``, ``plot``) needs no editing.
    """
    try:
        return _loads(text, path, editable)
    except Exception as error:
        if not is_out_of_memory(error):
            raise
    # Said here, once the error and the partial document its frames hold are gone.
    return None, [_too_large(text)]


def _loads(text: str, path: Path | str | None, editable: bool) -> tuple[Workspace | None, list[Diagnostic]]:
    if len(text) > LARGEST_FILE:
        return None, [_unusable(f"the text is {_too_long()}", hint="split the workspace")]
    if problem := key_problem(text):  # before tomllib, whose cost on such keys is quadratic
        return None, [problem]
    source = SourceMap(text)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        return None, [toml_error(source, str(error))]
    except RecursionError:
        return None, [nesting_problem(text) or _unusable("the file nests arrays or tables too deeply to read")]
    except ValueError as error:  # tomllib lets Python's own limits through, e.g. on integers of 5000 digits
        return None, [_unreadable_value(source, str(error))]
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
        points=points,
        control_points=control_points,
        program=program,
        parameters=parameters,
        limits=limits,
        program_line=program_line,
        program_column=program_column,
        text=text,
        file_point_names=tuple(point_table),
        form=TextForm.of(text),
        obstacles=obstacles,
        approach=approach,
    )
    if editable:
        problems = editing_problems(workspace, source)
        if problems:
            return None, problems
    return workspace, checker.diagnostics


def editing_problems(workspace: Workspace, source: SourceMap | None = None) -> list[Diagnostic]:
    """Parse a workspace read with ``editable=False`` for editing now; why it cannot be edited (nothing: it
    can). The app reads a file first and makes it editable after its first frame is on screen."""
    text = workspace.dumps()
    need = editing_memory(text, workspace.program)
    if shortfall := memory_shortfall(need):
        return [_too_large(text, f"editing it takes about {need / 2**30:.1f} GiB, more than {shortfall}")]
    try:
        workspace.document  # noqa: B018 - parsed now, for its NotEditable
    except NotEditable as error:
        source = source or SourceMap(text)
        span = source.line_key(error.line - 1) if error.line and error.line <= len(source.lines) else NOWHERE
        return [Diagnostic.at(span, "error", "invalid-file", str(error), "check the file in a text editor")]
    return []


def _unreadable_value(source: SourceMap, reason: str) -> Diagnostic:
    """tomllib's ValueError, which has no position: an integer too long for Python, found where it is."""
    limit = sys.get_int_max_str_digits()
    span = source.long_integer(limit) if limit else None
    if span is None:
        return _unusable(f"the file cannot be read: {reason.split(';')[0]}")
    line = source.lines[span.line - 1]
    digits = sum(character.isdigit() for character in line[span.column - 1 : span.end_column - 1])
    key = KEY_LINE.match(line)
    where = f"{shown_name(key.group('key'))} holds" if key and key.end() <= span.column else "here is"
    return Diagnostic.at(
        span,
        "error",
        "invalid-file",
        f"{where} an integer of {digits:,} digits, more than the {limit:,} Python reads",
        "no value of a workspace needs more than a few digits",
    )


def _too_large(text: str, why: str | None = None) -> Diagnostic:
    return Diagnostic.at(
        NOWHERE,
        "error",
        "invalid-file",
        f"the file ({len(text) / 2**20:.1f} MiB) is too large to read in the memory available "
        f"({why or memory_limits()})",
        "split the workspace, or give virbot more memory",
    )


def _unusable(message: str, hint: str = "check the file in a text editor") -> Diagnostic:
    return Diagnostic.at(NOWHERE, "error", "invalid-file", message, hint)


def load_workspace(path: Path | str, *, editable: bool = True) -> tuple[Workspace | None, list[Diagnostic]]:
    """Read a workspace file.

    Parameters
    ----------
    path : path or str
        The TOML file (at most LARGEST_FILE bytes, UTF-8).
    editable : bool
        Also parse it for editing in place (comments and layout kept), as the app does; ``False`` reads it
        only, faster.

    Returns
    -------
    (Workspace or None, list of Diagnostic)
        The workspace, or None when the file cannot be used at all, and every problem found, each at its
        line and column. The workspace remembers the file's byte-order mark and line endings (``form``) and
        the file as it was read (``disk``), so that a save writes them back and notices a change made on disk.

    Raises
    ------
    WorkspaceError
        A file that cannot be read at all (missing, a folder, too large, not UTF-8, ...), said in one line.
    """
    if str(path) == "":
        raise WorkspaceError("an empty file name: give the path of a workspace file")
    path = Path(path)
    raw = _read_bytes(path)
    text = _decoded(path, raw)
    workspace, diagnostics = loads_workspace(text, path, editable=editable)
    if workspace is not None:
        workspace.form = replace(workspace.form, byte_order_mark=raw.startswith(BYTE_ORDER_MARK))
        workspace.disk = DiskState.of(path, raw)
    return workspace, diagnostics


def _decoded(path: Path, raw: bytes) -> str:
    """The text of a workspace file's bytes, without its byte-order mark; WorkspaceError if not UTF-8."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise WorkspaceError(
            f"{path}: UTF-16 text, not UTF-8: save it as UTF-8 (on Windows, PowerShell's '>' writes UTF-16)"
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        line_start = raw.rfind(b"\n", 0, error.start) + 1  # what lies before the byte on its line is UTF-8
        column = len(raw[line_start : error.start].decode("utf-8")) + 1
        raise WorkspaceError(f"{path}:{line}:{column}: not UTF-8 text (byte 0x{raw[error.start]:02x})") from None
    return text.removeprefix("\ufeff")


def _read_bytes(path: Path) -> bytes:
    reasons: list[tuple[type[OSError], str]] = [
        (IsADirectoryError, "is a directory, not a workspace file"),
        (FileNotFoundError, "no such file"),
        (PermissionError, "permission denied"),
    ]
    try:
        with path.open("rb") as file:
            data = file.read(LARGEST_FILE + 1)  # never more: /dev/zero has no end
    except OSError as error:
        reason = next((text for kind, text in reasons if isinstance(error, kind)), error.strerror or str(error))
        if isinstance(error, FileNotFoundError) and str(path) == "-":  # the stdout of --out, not a stdin here
            reason += ": to read a workspace from stdin, give /dev/stdin"
        raise WorkspaceError(f"{path}: {reason}") from None
    if len(data) > LARGEST_FILE:
        raise WorkspaceError(f"{path}: {_too_long()}")
    return data


def _too_long() -> str:
    return (
        f"larger than {LARGEST_FILE // 2**20} MiB, the most a workspace file may have (see 'Limits' in docs/CHOICES.md)"
    )


class SaveRefused(WorkspaceError):
    """A save that would lose what is on disk; ``save_workspace(..., overwrite=True)`` saves anyway.

    ``kind``: "changed-on-disk" (the file this workspace was read from or last saved to changed there
    since) or "not-a-workspace" (the target holds something that does not load as a workspace).
    """

    def __init__(self, message: str, kind: Literal["changed-on-disk", "not-a-workspace"]) -> None:
        super().__init__(message)
        self.kind = kind


def check_save_target(workspace: Workspace, path: Path | str | None = None) -> None:
    """Raise SaveRefused when saving ``workspace`` to ``path`` (default: its own file) would lose something.

    The workspace's own file may be saved over unless it changed on disk since it was read or last saved.
    Any other existing regular file must load as a workspace (a save-as over another workspace is the
    caller's to confirm); an empty one, a missing one and one that is not a regular file are fine.
    """
    target = _save_target(workspace, path)
    if workspace.disk is not None and workspace.disk.is_at(target):
        if workspace.disk.changed():
            raise SaveRefused(
                f"{target} has changed on disk since it was loaded or saved here: saving would lose that change",
                "changed-on-disk",
            )
        return
    problem = _why_not_a_workspace(target)
    if problem is not None:
        raise SaveRefused(
            f"refusing to save over {target}: it is not a workspace ({problem}), and saving would lose it",
            "not-a-workspace",
        )


def _why_not_a_workspace(path: Path) -> str | None:
    """Why the regular file at ``path`` does not load as a workspace; None when it does, is empty or is not
    a regular file (a device, a FIFO: written through, never read here)."""
    try:
        info = path.stat()
    except OSError:
        return None
    if not stat.S_ISREG(info.st_mode) or info.st_size == 0:
        return None
    try:
        workspace, diagnostics = loads_workspace(_decoded(path, _read_bytes(path)), path, editable=False)
    except WorkspaceError as error:
        return str(error).removeprefix(f"{path}: ")
    if workspace is not None:
        return None
    first = next(d for d in diagnostics if d.is_error)
    return f"{first.line}:{first.column}: {first.message}"


def _save_target(workspace: Workspace, path: Path | str | None) -> Path:
    if not isinstance(workspace, Workspace):
        raise EditRefused("refusing to save: the workspace did not load, so there is nothing valid to write")
    target = Path(path) if path is not None else workspace.path
    if target is None:
        raise EditRefused("the workspace has no file yet: give a path to save it to")
    return target


def save_workspace(workspace: Workspace, path: Path | str | None = None, *, overwrite: bool = False) -> Path:
    """Write ``workspace`` to a file atomically.

    The text goes to a temporary file in the same folder, is flushed to disk and then renamed over the
    target, so the target is always either the old file or the complete new one (``core.file_targets``). The
    target keeps its permissions, owner and group (a new file gets the usual ones), a symlink stays a symlink,
    and the text keeps the byte-order mark and line endings it was read with (``Workspace.form``).

    Parameters
    ----------
    workspace : Workspace
        What to save, as loaded and edited.
    path : path or str, optional
        Where to (save as); by default the file it came from.
    overwrite : bool
        Save even over a file changed on disk since, or one that is not a workspace.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    SaveRefused
        Unless ``overwrite``, a save that would lose something on disk (``check_save_target``).
    EditRefused
        Nothing valid to write (a workspace that did not load, no path, text TOML cannot hold).
    WorkspaceError
        The file cannot be written (the reason in one line).
    """
    target = _save_target(workspace, path)
    if not overwrite:
        check_save_target(workspace, target)
    text = workspace.dumps()
    try:
        encoded = workspace.form.encode(text)
        tomllib.loads(encoded.removeprefix(BYTE_ORDER_MARK).decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeEncodeError) as error:
        raise EditRefused(f"refusing to save {target}: the edited document would not read back ({error})") from None
    try:
        write_atomically(target, encoded, through="nothing")
    except OSError as error:
        raise WorkspaceError(f"cannot save {target}: {reason(error)}") from None
    workspace.path = target
    workspace.disk = DiskState.of(target, encoded)
    return target


def _parameter_line(rule: ParameterRule) -> str:
    """``name = default   # meaning: allowed values``, as a new workspace lists its parameters."""
    assignment = f"{rule.name} = {show_value(rule.default)}"
    comment = rule.description if rule.kind is bool else f"{rule.description} ({rule.expectation})"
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
{"".join(_parameter_line(rule) for rule in parameter_rules())}
[points]
'''


def new_workspace() -> Workspace:
    """An empty workspace with default parameters and no file yet."""
    workspace, diagnostics = loads_workspace(_NEW_WORKSPACE)
    assert workspace is not None and not diagnostics, diagnostics
    return workspace
