"""The value checks of a workspace file: every plain value read by tomllib, checked against what REFERENCE §3
allows, each problem a diagnostic positioned through the :class:`SourceMap`. The places, ``[points]`` and
``[[obstacles]]``, are checked by the :class:`Checker`'s part in ``place_checks``."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from contextlib import suppress
from dataclasses import dataclass, fields, replace

from ..diagnostics import Diagnostic, Severity, Span, did_you_mean, listed_names, show_value, shown_name
from ..parameters import (
    PARAMETERS,
    ParameterRule,
    ParameterValue,
    ignored_parameter_warning,
    parameter_warning,
    validate_parameter,
)
from ..planning import PlanParameters
from ..points import LARGEST_VALUE
from ..robot import JOINT_NAMES
from ..statements import APPROACH_NAMES, Approach
from .place_checks import PlaceChecks, is_finite_number
from .source_map import NOWHERE, SourceMap

WORKSPACE_VERSION = 1
ROBOT_NAME = "er4pc"
TOP_LEVEL_KEYS = (
    "version",
    "robot",
    "control_points",
    "approach",
    "program",
    "parameters",
    "limits",
    "points",
    "obstacles",
)
# The [limits] table (docs/REFERENCE.md §7): what each key overrides in the arm's table, its unit and its least
# value. A hundredth of a degree a second (or a second squared) is slower than any arm's joint is driven, and
# keeps every joint move's time and the arithmetic on it finite (a 300° turn at 0.1 % of it: under 10^8 s).
LIMITS = {
    "joint_speed": ("max_joint_speed", "deg/s", 0.01),
    "joint_acceleration": ("max_joint_acceleration", "deg/s²", 0.01),
}


@dataclass(frozen=True, slots=True)
class Parameters(PlanParameters):
    """The ``[parameters]`` table: how a program is planned (the planner's own parameters) and shown."""

    ghost_gripper: bool = PARAMETERS["ghost_gripper"].default
    show_tcp: bool = PARAMETERS["show_tcp"].default


DEFAULT_PARAMETERS = Parameters()
assert set(PARAMETERS) == {field.name for field in fields(Parameters)}


def _has_non_finite(value: object) -> bool:
    """Whether nan or inf is anywhere in ``value``, however deep (walked without recursion: a key may have
    thousands of dotted parts)."""
    pending = [value]
    while pending:
        item = pending.pop()
        if isinstance(item, float) and not math.isfinite(item):
            return True
        if isinstance(item, list):
            pending.extend(item)
        elif isinstance(item, dict):
            pending.extend(item.values())
    return False


class Checker(PlaceChecks):
    """Validates the plain values of a workspace file, collecting diagnostics positioned via a SourceMap."""

    def __init__(self, source: SourceMap) -> None:
        self.source = source
        self.diagnostics: list[Diagnostic] = []
        self.structural = False

    def report(
        self,
        span: Span,
        code: str,
        message: str,
        hint: str,
        severity: Severity = "error",
        *,
        fatal: bool = False,
    ) -> None:
        self.diagnostics.append(Diagnostic.at(span, severity, code, message, hint))
        self.structural = self.structural or fatal

    def unknown_key(
        self,
        path: tuple[str, ...],
        value: object,
        known: Iterable[str],
        code: str,
        defaults: Mapping[str, str] | None = None,
        within: str | None = None,
    ) -> None:
        """An unexpected key: a warning (kept in the file), or an error when it holds nan/inf.

        ``defaults``: what a known key left out stands for, said when the unknown key looks like it;
        ``within``: what holds the key, in words (default: its table's dotted path).
        """
        name = path[-1]
        within = within or (".".join(shown_name(part, quote="") for part in path[:-1]) if len(path) > 1 else None)
        where = f"{shown_name(name)} in {within}" if within else shown_name(name)
        span = self.source.key(*path)
        if _has_non_finite(value):
            self.report(span, "invalid-file", f"{where} holds {show_value(value)}", "use finite numbers only")
            return
        suggestion = did_you_mean(name, known)
        also = f" (did you mean {suggestion}?)" if suggestion else ""
        if suggestion in (defaults or {}):
            also += f", so {defaults[suggestion]}"
        self.report(
            span,
            code,
            f"unknown key {where}{also}",
            f"known keys here: {', '.join(known)}",
            severity="warning",
        )

    def version(self, data: Mapping[str, object]) -> None:
        if "version" not in data:
            self.report(
                NOWHERE,
                "invalid-file",
                f"the workspace has no version; reading it as version {WORKSPACE_VERSION}",
                f"add 'version = {WORKSPACE_VERSION}' at the top",
                severity="warning",
            )
            return
        version = data["version"]
        if not isinstance(version, int) or isinstance(version, bool):
            message = f"version must be a whole number, got {show_value(version)}"
            hint = f"write 'version = {WORKSPACE_VERSION}' (no quotes, no decimal point)"
        elif version != WORKSPACE_VERSION:
            message = f"unknown workspace version {show_value(version)}; this virbot reads version {WORKSPACE_VERSION}"
            hint = f"write 'version = {WORKSPACE_VERSION}', or open the file with the virbot that wrote it"
        else:
            return
        self.report(self.source.key("version"), "invalid-file", message, hint, fatal=True)

    def robot(self, data: Mapping[str, object]) -> None:
        robot = data.get("robot", ROBOT_NAME)
        if robot != ROBOT_NAME:
            self.report(
                self.source.key("robot"),
                "invalid-file",
                f'unknown robot {show_value(robot)}; this virbot knows only "{ROBOT_NAME}"',
                f'write robot = "{ROBOT_NAME}" for the Scorbot ER-4PC',
            )

    def program(self, data: Mapping[str, object]) -> str:
        program = data.get("program")
        if isinstance(program, str):
            return program
        if program is None:
            message, span = "the workspace has no program", NOWHERE
        else:
            message, span = f"program must be a string, got {show_value(program)}", self.source.key("program")
        self.report(
            span,
            "invalid-file",
            message,
            'write the program as a multi-line string: program = """ … """ (it may be empty)',
            fatal=True,
        )
        return ""

    def approach(self, data: Mapping[str, object]) -> Approach | None:
        """The Control Points pane's approach (None: not in the file); a bad one is an error, and left out."""
        if "approach" not in data:
            return None
        value = data["approach"]
        if isinstance(value, str) and value.upper() in APPROACH_NAMES:
            return Approach(value.upper())
        suggestion = did_you_mean(value, APPROACH_NAMES, case_sensitive=False) if isinstance(value, str) else None
        also = f" (did you mean {suggestion}?)" if suggestion else ""
        self.report(
            self.source.key("approach"),
            "invalid-file",
            f"approach must be one of {', '.join(APPROACH_NAMES)}, got {show_value(value)}{also}",
            f'write for example approach = "{suggestion or Approach.FRONT.value}"; it is the approach the '
            "Control Points list is checked with",
        )
        return None

    def table(self, data: Mapping[str, object], name: str) -> dict[str, object]:
        value = data.get(name, {})
        if isinstance(value, dict):
            return value
        self.report(
            self.source.key(name),
            "invalid-file",
            f"{name} must be a table, got {show_value(value)}",
            f"write it as a [{name}] table",
            fatal=True,
        )
        return {}

    def parameters(self, table: Mapping[str, object]) -> Parameters:
        values: dict[str, ParameterValue] = {}
        for name, raw in table.items():
            rule = PARAMETERS.get(name)
            if rule is None:
                self.unknown_key(("parameters", name), raw, PARAMETERS, "invalid-parameter")
                continue
            span = self.source.key("parameters", name)
            try:
                value = rule.check(raw)  # no reading of strings: in a file, 50 and "50" differ
            except ValueError as error:
                self.report(span, "invalid-parameter", str(error), _parameter_hint(rule, raw))
                continue
            warning = parameter_warning(name, value)
            if warning:
                self.report(span, "invalid-parameter", warning, rule.unusual_hint, severity="warning")
            values[name] = value
        ignored = ignored_parameter_warning(values)
        if ignored:
            name, warning = ignored
            self.report(
                self.source.key("parameters", name),
                "invalid-parameter",
                warning,
                f"remove {name}, or set it to {show_value(PARAMETERS[name].default)}",
                severity="warning",
            )
        return replace(DEFAULT_PARAMETERS, **values)

    def limits(self, table: Mapping[str, object]) -> dict[str, tuple[float, ...]]:
        """The ``[limits]`` overrides of the arm's joint speeds and accelerations, each 5 numbers within
        their bounds (``LIMITS``)."""
        limits: dict[str, tuple[float, ...]] = {}
        for key, raw in table.items():
            if key not in LIMITS:
                self.unknown_key(("limits", key), raw, LIMITS, "invalid-parameter")
                continue
            _, unit, least = LIMITS[key]
            count = len(JOINT_NAMES)
            problem = None
            if not isinstance(raw, list) or len(raw) != count:
                got = f"{len(raw)} ({show_value(raw)})" if isinstance(raw, list) else show_value(raw)
                problem = f"limits.{key} must be {count} numbers ({', '.join(JOINT_NAMES)}), got {got}"
            else:
                not_numbers = [item for item in raw if not is_finite_number(item)]
                out_of_range = [item for item in raw if item not in not_numbers and not least <= item <= LARGEST_VALUE]
                if not_numbers:
                    problem = f"limits.{key} must be finite numbers of {unit}, got {show_value(not_numbers[0])}"
                elif out_of_range:
                    problem = (
                        f"limits.{key} must be from {least:g} to {LARGEST_VALUE:g} {unit}, "
                        f"got {show_value(out_of_range[0])}"
                    )
            if problem:
                self.report(
                    self.source.key("limits", key),
                    "invalid-parameter",
                    problem,
                    f"write {key} = [{', '.join(['50.0'] * count)}] ({', '.join(JOINT_NAMES)}, in {unit}); "
                    "leave it out for the arm's own limits",
                )
                continue
            limits[LIMITS[key][0]] = tuple(float(item) for item in raw)
        return limits

    def control_points(self, data: Mapping[str, object], defined: Iterable[str], usable: Mapping) -> list[str]:
        value = data.get("control_points", [])
        if not isinstance(value, list):
            self.report(
                self.source.key("control_points"),
                "invalid-file",
                f"control_points must be a list of point names, got {show_value(value)}",
                'write for example control_points = ["P1", "P2", "P3", "P4"]',
            )
            return []
        defined_names = list(defined)
        names: list[str] = []
        for entry in value:
            if not isinstance(entry, str):
                self.report(
                    self.source.text_in_value(("control_points",), show_value(entry)),
                    "invalid-file",
                    f"control_points must hold point names, got {show_value(entry)}",
                    'quote the names: ["P1", "P2"]',
                )
            elif entry not in defined_names:
                listed = listed_names(defined_names) if defined_names else "no points"
                suggestion = did_you_mean(entry, defined_names, case_sensitive=False)
                also = f" (did you mean {suggestion}?)" if suggestion else ""
                self.report(
                    self.source.text_in_value(("control_points",), f'"{entry}"', f"'{entry}'"),
                    "unknown-point",
                    f"control_points names unknown point {shown_name(entry)}; the workspace defines {listed}{also}",
                    f"teach a point named {shown_name(entry, quote='')} in [points] or remove it from control_points",
                )
            elif entry in usable:  # a defined but invalid point already has its own error
                names.append(entry)
        return names


def _parameter_hint(rule: ParameterRule, raw: object) -> str:
    """What to write instead of an invalid parameter value: the value unquoted, when that is what it lacks."""
    if isinstance(raw, str) and rule.kind is not str:
        with suppress(ValueError):
            value = validate_parameter(rule.name, raw)  # read as typed in: "50" -> 50
            return f"write it without quotes: {rule.name} = {show_value(value)}"
    return f"{rule.name}: {rule.description}"
