"""Every workspace parameter in one table (REFERENCE §3): name, type, meaning, default, allowed values.

The planner (:class:`~virbot_tui.core.planning.PlanParameters`), the workspace loader, the command line and
the app's Parameters pane all read :data:`PARAMETERS` and validate with the functions here, so a value is
accepted, refused and explained in the same words everywhere.

Every number is bounded, so that the planner's arithmetic stays exact and finite: tension within −10…10
(warned about outside the usual 0…1, where the curve overshoots or loops), max_joint_step above 0 and at
most a full turn, speed from 0.1 mm/s to the arm's TCP maximum, acceleration from 1 mm/s² to 20 m/s² (twice
gravity), joint_speed from 0.1 to 100 %.
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from .curves import MAX_GRANULARITY
from .diagnostics import did_you_mean, show_value, shown_name
from .errors import EditRefused
from .robot import ELBOWS, ER4PC_TABLE

STRATEGIES = ("two-pass", "fused")
# How slowly and how fast the TCP may be asked to go and accelerate (mm/s, mm/s²) and the joints to turn
# (percent): down to a crawl, up to twice gravity, so that every time stays a finite number of seconds.
MIN_SPEED = 0.1
MIN_ACCELERATION = 1.0
MAX_ACCELERATION = 20_000.0
MIN_JOINT_SPEED = 0.1
# Catmull-Rom knot spacing (REFERENCE §2): the paper's uniform curve, or knots from the distances between points.
PARAMETERIZATIONS = ("uniform", "centripetal", "chordal")

ParameterValue = str | int | float | bool


@dataclass(frozen=True, slots=True)
class ParameterRule:
    """One parameter: its type, default, allowed values and meaning.

    ``kind`` is str (one of ``choices``), bool, int or float. A number lies within ``minimum`` …
    ``maximum`` (each bound excluded when its ``*_exclusive`` flag is set); outside ``usual_range`` it is
    allowed with a warning that says what it risks (``unusual``) and what to write (``unusual_hint``).
    """

    name: str
    kind: type
    default: ParameterValue
    description: str
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    maximum: float | None = None
    minimum_exclusive: bool = False
    maximum_exclusive: bool = False
    usual_range: tuple[float, float] | None = None
    unusual: str = ""
    unusual_hint: str = ""

    def __post_init__(self) -> None:
        if self.kind in (int, float) and (self.minimum is None or self.maximum is None):
            raise ValueError(f"parameter {self.name}: a number needs both bounds, so its arithmetic stays finite")
        if (self.kind is str) != bool(self.choices):
            raise ValueError(f"parameter {self.name}: text parameters, and only they, have choices")

    @property
    def expectation(self) -> str:
        """What a valid value looks like, as in "granularity must be <expectation>"."""
        if self.choices:
            quoted = [f'"{choice}"' for choice in self.choices]
            return " or ".join([", ".join(quoted[:-1]), quoted[-1]] if len(quoted) > 1 else quoted)
        if self.kind is bool:
            return "true or false"
        noun = "an integer" if self.kind is int else "a number"
        low, high = _number_text(self.minimum), _number_text(self.maximum)
        if not self.minimum_exclusive and not self.maximum_exclusive:
            return f"{noun} from {low} to {high}"
        lower = f"greater than {low}" if self.minimum_exclusive else f"at least {low}"
        upper = f"below {high}" if self.maximum_exclusive else f"at most {high}"
        return f"{noun} {lower} and {upper}"

    def check(self, value: object) -> ParameterValue:
        """``value`` as the parameter stores it, or EditRefused saying why it is not valid.

        No reading of text: ``"50"`` is not a granularity (see :func:`validate_parameter` for typed-in text).
        """
        problem = EditRefused(f"{self.name} must be {self.expectation}, got {show_value(value)}")
        if self.kind is str:
            if not isinstance(value, str) or value.strip().lower() not in self.choices:
                raise problem
            return value.strip().lower()
        if self.kind is bool:
            if not isinstance(value, bool):
                raise problem
            return value
        wanted = numbers.Integral if self.kind is int else numbers.Real
        if not isinstance(value, wanted) or isinstance(value, bool):
            raise problem
        # Compared, never converted, until known to be in range: math.isfinite(10**400) overflows.
        if not isinstance(value, numbers.Integral) and not -math.inf < value < math.inf:
            raise EditRefused(f"{self.name} must be a finite number, got {show_value(value)}")
        if not self._within(value):
            raise problem
        return int(value) if self.kind is int else float(value)

    def _within(self, value: numbers.Real) -> bool:
        above = value > self.minimum if self.minimum_exclusive else value >= self.minimum
        below = value < self.maximum if self.maximum_exclusive else value <= self.maximum
        return above and below

    def read(self, text: str) -> object:
        """A typed-in string read as this parameter's type ("50", "0.5", "true", "UP"); a string that does
        not read is returned as it is, for :meth:`check` to refuse."""
        if self.kind is str:
            return text
        word = text.strip().lower()
        if self.kind is bool:
            return True if word in _TRUE_WORDS else False if word in _FALSE_WORDS else text
        if self.kind is int:
            return int(word) if _INTEGER_TEXT.match(word) else text
        try:
            return float(word)
        except ValueError:
            return text


_TRUE_WORDS = frozenset({"true", "yes", "on", "1"})
_FALSE_WORDS = frozenset({"false", "no", "off", "0"})
_INTEGER_TEXT = re.compile(r"[+\-]?[0-9]{1,18}\Z")  # longer is out of range anyway


PARAMETERS: Mapping[str, ParameterRule] = MappingProxyType(
    {
        rule.name: rule
        for rule in (
            ParameterRule("elbow", str, "up", "elbow up or down when solving Cartesian poses", choices=ELBOWS),
            ParameterRule("granularity", int, 50, "samples per curve segment", minimum=1, maximum=MAX_GRANULARITY),
            ParameterRule(
                "tension",
                float,
                0.5,
                "Catmull-Rom tension T; 0.5 is the standard curve",
                minimum=-10,
                maximum=10,
                usual_range=(0, 1),
                unusual="the curve may overshoot or loop between control points",
                unusual_hint="0.5 is the standard curve",
            ),
            ParameterRule(
                "parameterization",
                str,
                "uniform",
                "GS knots: uniform (the paper's), centripetal (no loops) or chordal",
                choices=PARAMETERIZATIONS,
            ),
            ParameterRule(
                "max_joint_step",
                float,
                10.0,
                "degrees a joint may turn between two samples before a jump is reported",
                minimum=0,
                minimum_exclusive=True,
                maximum=360,
            ),
            ParameterRule("ghost_gripper", bool, True, "draw the gripper's target pose as a ghost"),
            ParameterRule("show_tcp", bool, True, "mark the tool centre point in the views"),
            ParameterRule(
                "strategy",
                str,
                "two-pass",
                "two-pass: validate the whole path first; fused: stream it in chunks",
                choices=STRATEGIES,
            ),
            ParameterRule(
                "speed",
                float,
                100.0,
                "TCP speed along GS, GP and GC (mm/s); SPEED in the program changes it",
                minimum=MIN_SPEED,
                maximum=ER4PC_TABLE["max_tcp_speed"],
            ),
            ParameterRule(
                "acceleration",
                float,
                500.0,
                "TCP acceleration along the path (mm/s²), starting and stopping every motion",
                minimum=MIN_ACCELERATION,
                maximum=MAX_ACCELERATION,
            ),
            ParameterRule(
                "joint_speed",
                float,
                50.0,
                "percent of each joint's maximum speed for joint moves (HOME)",
                minimum=MIN_JOINT_SPEED,
                maximum=100,
            ),
        )
    }
)


# The value of a WAIT statement: not a workspace parameter, but checked and explained as one.
WAIT_SECONDS = ParameterRule(
    "WAIT", float, 0.0, "seconds the arm keeps still", minimum=0, maximum=3600, minimum_exclusive=False
)

# The options of ``virbot export`` (REFERENCE §8): not workspace parameters, but read, checked and explained as
# them. A rate up to what a ros2_control loop runs at; a tolerance from a hundredth of a millimetre (finer than
# the arm repeats) to 50 mm.
EXPORT_RATE = ParameterRule(
    "rate", float, 100.0, "rows per second of the fixed-rate CSV (Hz)", minimum=0.1, maximum=1000
)
# The CSV's rows: ten million (about 1.2 GB, 28 hours at 100 Hz) unless raised, up to 10^12; a plan's size is the
# planner's, but a rate times a long WAIT is not.
EXPORT_MAX_ROWS = ParameterRule(
    "max_rows",
    int,
    10_000_000,
    "the most rows the fixed-rate CSV may have before it is refused",
    minimum=1,
    maximum=10**12,
)
EXPORT_TOLERANCE = ParameterRule(
    "tolerance",
    float,
    1.0,
    "how far (mm) the TCP may stray from the planned path between the exported points",
    minimum=0.01,
    maximum=50,
)


def parameter_rules() -> tuple[ParameterRule, ...]:
    """Every parameter, in file order."""
    return tuple(PARAMETERS.values())


def parameter_rule(name: str) -> ParameterRule:
    """The parameter called ``name``, or EditRefused naming the parameters there are."""
    if not isinstance(name, str):
        raise EditRefused(f"a parameter name is text, got {show_value(name)}; known: {', '.join(PARAMETERS)}")
    rule = PARAMETERS.get(name)
    if rule is None:
        suggestion = did_you_mean(name, PARAMETERS)
        also = f" (did you mean {suggestion}?)" if suggestion else ""
        raise EditRefused(f"unknown parameter {shown_name(str(name))}{also}; known: {', '.join(PARAMETERS)}")
    return rule


def check_parameter(name: str, value: object) -> ParameterValue:
    """A value from a file or the API, as parameter ``name`` stores it, or EditRefused saying why not."""
    return parameter_rule(name).check(value)


def validate_parameter(name: str, raw_value: object) -> ParameterValue:
    """The value of parameter ``name`` from a typed-in string or a value, or EditRefused saying why not.

    Strings are read as a user types them ("50", "0.5", "true", "UP"); other values must already have
    the right type (integers are accepted for numbers).
    """
    rule = parameter_rule(name)
    return rule.check(rule.read(raw_value) if isinstance(raw_value, str) else raw_value)


def parameter_warning(name: str, value: ParameterValue) -> str | None:
    """A warning about a valid but unusual value (tension outside 0…1), or None."""
    rule = parameter_rule(name)
    if rule.usual_range is None or not isinstance(value, numbers.Real) or isinstance(value, bool):
        return None
    low, high = rule.usual_range
    if low <= value <= high:
        return None
    return f"{name} {show_value(value)} is outside the usual {_number_text(low)}…{_number_text(high)}; {rule.unusual}"


def ignored_parameter_warning(values: Mapping[str, ParameterValue]) -> tuple[str, str] | None:
    """(name, warning) for a parameter that the others make meaningless, or None: a tension other than the
    standard 0.5 does not shape a centripetal or chordal curve (REFERENCE §2)."""
    parameterization = values.get("parameterization", PARAMETERS["parameterization"].default)
    tension = values.get("tension", PARAMETERS["tension"].default)
    if parameterization == "uniform" or tension == PARAMETERS["tension"].default:
        return None
    return (
        "tension",
        f"tension {show_value(tension)} is ignored: it shapes only the uniform curve, and parameterization is "
        f'"{parameterization}"',
    )


def _number_text(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(float(value))


__all__ = [
    "EXPORT_MAX_ROWS",
    "EXPORT_RATE",
    "EXPORT_TOLERANCE",
    "MAX_ACCELERATION",
    "MIN_ACCELERATION",
    "MIN_JOINT_SPEED",
    "MIN_SPEED",
    "PARAMETERIZATIONS",
    "PARAMETERS",
    "STRATEGIES",
    "WAIT_SECONDS",
    "ParameterRule",
    "ParameterValue",
    "check_parameter",
    "ignored_parameter_warning",
    "parameter_rule",
    "parameter_rules",
    "parameter_warning",
    "validate_parameter",
]
