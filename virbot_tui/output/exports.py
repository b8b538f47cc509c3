"""``virbot export`` (REFERENCE §8): the export formats in one table, what they share, and the one way the command
line and the app export a checked workspace.

An export format is a :class:`~virbot_tui.output.writer.Writer` that keeps the samples it is given and
writes the whole export in ``finish``, after its algorithm (``core.exports``) has run: a refusal
(:class:`ExportRefused`, with positioned diagnostics) comes before a single byte, so stdout stays empty and
an existing file at the output path is left as it was.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, BinaryIO, ClassVar

from ..core.diagnostics import Diagnostic, show_value
from ..core.parameters import EXPORT_MAX_ROWS, EXPORT_RATE, EXPORT_TOLERANCE
from ..core.planning import Samples
from ..core.statements import Statement, statement_text
from ..core.visible import visible
from .destination import Destination, Output
from .writer import OutputRefused, Writer

if TYPE_CHECKING:
    from ..core.check import CheckResult
    from ..core.file_targets import Through
    from ..core.robot import RobotModel

# The joints of the scorbot_ros2 packages' joint_trajectory_controller (scorbot_bringup/config/controllers.yaml).
ROS2_JOINT_NAMES = ("base_joint", "shoulder_joint", "elbow_joint", "wrist_pitch_joint", "wrist_roll_joint")
ROS2_ACTION = "/joint_trajectory_controller/follow_joint_trajectory"
# A joint's name as a ROS 2 controller takes it (and as YAML and a shell take it unquoted).
_JOINT_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


class ExportRefused(OutputRefused):
    """The export will not be written: ``diagnostics`` say where and why (errors; warnings may come along)."""

    def __init__(self, diagnostics: Sequence[Diagnostic]) -> None:
        errors = [d for d in diagnostics if d.is_error]
        super().__init__(errors[0].message if errors else "the export was refused")
        self.diagnostics = list(diagnostics)


class CannotOpen(OSError):
    """The output path cannot be written at all (a folder, a missing folder, read-only, ...)."""


@dataclass(frozen=True)
class ExportOptions:
    """How to export: the format's name (``EXPORT_FORMATS``) and its options (mm, Hz, rows, joint names)."""

    format: str
    tolerance: float = EXPORT_TOLERANCE.default
    rate: float = EXPORT_RATE.default
    max_rows: int = EXPORT_MAX_ROWS.default
    sim: bool = False
    joint_names: tuple[str, ...] = ROS2_JOINT_NAMES

    def __post_init__(self) -> None:
        """ValueError naming the argument for anything the formats cannot take: every caller (the command
        line, the app, a script) gets the same checks."""
        if not isinstance(self.format, str) or self.format not in EXPORT_FORMATS:
            known = ", ".join(EXPORT_FORMATS)
            raise ValueError(f"ExportOptions: format must be one of {known}, got {visible(show_value(self.format))}")
        for rule in (EXPORT_TOLERANCE, EXPORT_RATE, EXPORT_MAX_ROWS):
            try:
                object.__setattr__(self, rule.name, rule.check(getattr(self, rule.name)))
            except ValueError as error:
                raise ValueError(f"ExportOptions: {error}") from None
        if not isinstance(self.sim, bool):
            raise ValueError(f"ExportOptions: sim must be true or false, got {visible(show_value(self.sim))}")
        try:
            object.__setattr__(self, "joint_names", checked_joint_names(self.joint_names))
        except ValueError as error:
            raise ValueError(f"ExportOptions: joint_names: {error}") from None


def checked_joint_names(names: object) -> tuple[str, ...]:
    """``names`` as the five joints' names, base first, or ValueError saying why they are not: five names,
    each a letter or '_' then letters, digits or '_', all different."""
    if isinstance(names, str) or not isinstance(names, Sequence):
        raise ValueError(f"give the five joints' names, base first, as a list, got {visible(show_value(names))[:80]}")
    if len(names) != 5:
        raise ValueError(f"give the five joints' names, base first, got {len(names)}")
    bad = next((name for name in names if not isinstance(name, str) or not _JOINT_NAME.match(name)), None)
    if bad is not None:
        raise ValueError(
            f"{visible(show_value(bad))[:40]} is not a joint name: a letter or '_', then letters, digits or '_'"
        )
    if len(set(names)) != 5:
        repeated = next(name for name in names if names.count(name) > 1)
        raise ValueError(f"the five joints need five different names, {repeated} is given twice")
    return tuple(names)


@dataclass(frozen=True)
class ExportSource:
    """What a format says about the program besides its samples: the file's name, the statements and each
    one's line in the file, the arm, and the speed of joint moves (percent)."""

    name: str
    statements: Sequence[Statement]
    lines: Sequence[int]
    robot: RobotModel
    joint_speed: float

    def label(self, index: int) -> str:
        """``line 12: GS FRONT P1 P2 P3 P4`` (index -1: the start at HOME), one line of printable text."""
        if index < 0:
            return "the program starts at HOME"
        return f"line {self.lines[index]}: {visible(statement_text(self.statements[index]).rstrip(';'))}"

    def named(self, index: int) -> str:
        """``CLOSE at line 12``, one line of printable text."""
        return f"{visible(statement_text(self.statements[index]).rstrip(';'))} at line {self.lines[index]}"


class ExportWriter(Writer):
    """A whole-program format: keeps the samples, writes everything in ``finish`` (see the module)."""

    noun: ClassVar[str] = "point"  # what ``points`` counts, for messages (diagnostics.counted)

    def __init__(self, handle: BinaryIO, source: ExportSource, options: ExportOptions) -> None:
        super().__init__(handle)
        self.source = source
        self.options = options
        self.points = 0  # how many points, waypoints or rows it wrote
        self.warnings: list[Diagnostic] = []
        self.destination: Destination | None = None  # where ``handle`` goes: for a format of several files
        self.written: str | None = None  # what it wrote, for messages, when not just the destination
        self._parts: list[Samples] = []

    def _write_batch(self, samples: Samples, first_number: int) -> None:
        self._parts.append(samples)

    def _end(self, diagnostics: list[dict], summary: dict) -> None:
        samples = self._parts[0] if len(self._parts) == 1 else Samples.concatenate(self._parts)
        self._export(samples, summary)

    def _export(self, samples: Samples, summary: dict) -> None:
        raise NotImplementedError


@dataclass(frozen=True)
class ExportFormat:
    """One format: its writer, what it writes, and which options of ``virbot export`` it takes."""

    name: str
    make: Callable[[], type[ExportWriter]]  # imported when used
    description: str
    options: frozenset[str] = field(default_factory=frozenset)

    @property
    def writer(self) -> type[ExportWriter]:
        return self.make()


def _ros2() -> type[ExportWriter]:
    from .ros2_yaml import TrajectoryGoalsYaml

    return TrajectoryGoalsYaml


def _kutzer() -> type[ExportWriter]:
    from .kutzer_script import ToolboxScriptWriter

    return ToolboxScriptWriter


def _csv() -> type[ExportWriter]:
    from .fixed_rate import FixedRateCsv

    return FixedRateCsv


EXPORT_FORMATS: dict[str, ExportFormat] = {
    fmt.name: fmt
    for fmt in (
        ExportFormat(
            "ros2",
            _ros2,
            "control_msgs/action/FollowJointTrajectory goals (YAML), one per stretch between gripper commands",
            frozenset({"tolerance", "joint_names"}),
        ),
        ExportFormat(
            "kutzer",
            _kutzer,
            "a MATLAB/Octave script for Kutzer's ScorBot Toolbox (--sim: for its simulator)",
            frozenset({"tolerance", "sim"}),
        ),
        ExportFormat(
            "csv",
            _csv,
            "the trajectory at a fixed rate: t, j1…j5, gripper, x, y, z, pitch, roll",
            frozenset({"rate", "max_rows"}),
        ),
    )
}


@dataclass(frozen=True)
class ExportDone:
    """What an export wrote: how many (``noun``), where, and the warnings it has about the program."""

    count: int
    noun: str
    destination: str
    warnings: list[Diagnostic]


def export_checked(
    result: CheckResult,
    options: ExportOptions,
    out: str | os.PathLike[str] | None,
    name: str,
    *,
    through: Through = "any",
    keep: str | os.PathLike[str] | None = None,
) -> ExportDone:
    """Export a checked workspace to ``out`` (None or '-': stdout), atomically. ExportRefused (diagnostics at
    their place in the file) when the program has errors or the format refuses it, CannotOpen when ``out``
    cannot be written (``through``: what it may be written through as, see ``core.file_targets.open_target``),
    OSError when writing it failed, or when a file written beside ``out`` (a ROS 2 goal) is ``keep`` (the
    workspace's file); nothing is written then."""
    from ..core.check import in_file
    from ..core.file_targets import utf8_text

    if not isinstance(options, ExportOptions):
        raise ValueError(f"export_checked: options must be an ExportOptions, got {type(options).__name__}")
    if not isinstance(name, str):
        raise ValueError(f"export_checked: name must be the workspace's file name, got {type(name).__name__}")
    if result.plan is None or not result.ok or result.workspace is None:
        raise ExportRefused(result.errors)
    workspace = result.workspace
    positions = workspace.program_positions()
    lines = [positions.in_file(statement.span).line for statement in result.statements]
    source = ExportSource(
        utf8_text(name), result.statements, lines, workspace.robot(), workspace.parameters.joint_speed
    )
    writer_class = EXPORT_FORMATS[options.format].writer
    try:
        output = Output(out, lambda handle: writer_class(handle, source, options), through=through, keep=keep)
    except OSError as error:
        raise CannotOpen(error.errno, error.strerror) from error
    output.writer.destination = output.destination
    try:
        with output:
            output.writer.write(result.plan.samples)
            output.writer.finish([], {"file": name, "duration_s": result.plan.duration})
    except ExportRefused as refusal:
        raise ExportRefused(in_file(workspace, refusal.diagnostics)) from None
    writer = output.writer
    written = writer.written or output.destination.name
    return ExportDone(writer.points, writer.noun, written, in_file(workspace, writer.warnings))
