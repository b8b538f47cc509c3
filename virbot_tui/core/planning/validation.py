"""Validation of the sampled path: the first failing sample of each statement, per kind of failure, found
chunk by chunk, and the diagnostics that say where it is and why."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from ..collision import Contacts, World
from ..diagnostics import Diagnostic, Span, counted, sort_key
from ..parallel import for_row_ranges
from ..robot import JOINT_LIMIT, JOINT_NAMES, OUT_OF_REACH, SINGULAR, IKSolution, RobotModel
from ..statements import Statement
from .samples import COLLISION, PlanParameters, Samples

if TYPE_CHECKING:
    from .layout import Layout


def joint_jumps(joints: np.ndarray, previous: np.ndarray, max_step: float) -> np.ndarray:
    """``(N,)`` bool: sample i moves some joint more than ``max_step`` degrees from sample i-1.

    ``joints`` is ``(N, 5)`` degrees and ``previous`` ``(5,)`` the sample before the first.
    """
    n = len(joints)
    jumps = np.zeros(n, dtype=bool)
    joints_t = joints.T

    def check(a: int, b: int) -> None:
        step = np.empty(b - a)  # a block's, for every joint: no temporaries a joint
        for j in range(5):
            column = joints_t[j]
            np.subtract(column[a + 1 : b], column[a : b - 1], out=step[1:])
            step[0] = column[a] - (column[a - 1] if a > 0 else previous[j])
            np.abs(step, out=step)
            jumps[a:b] |= step > max_step

    for_row_ranges(n, check)
    return jumps


# The diagnostic code of each sample status that fails, at a control point and along the path.
DIAGNOSTIC_CODE_OF_STATUS: Mapping[int, str] = MappingProxyType(
    {OUT_OF_REACH: "unreachable-point", JOINT_LIMIT: "joint-limit", SINGULAR: "singular", COLLISION: "collision"}
)

# Which failure along a statement's path causes which others there, the causes first: a sample out of reach
# has no posture (its joints are a stand-in, so the jumps into it and what it touches are not the arm's), on
# the base axis the base angle is undefined (the base turns at once), at a limit the joints are shifted. The
# failures a cause finds are folded under it; a collision and a joint jump cause nothing. Above them all, an
# error the layout finds at the statement (a control point the arm cannot take, a degenerate arc) causes
# every failure of its path.
CAUSES: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {
        "unreachable-point": ("singular", "joint-limit", "collision", "joint-jump"),
        "singular": ("joint-jump",),
        "joint-limit": ("joint-jump",),
    }
)


def folded(layout: Layout, failures: Mapping[tuple[int, str], Diagnostic]) -> list[Diagnostic]:
    """The layout's diagnostics and the path's ``failures`` (statement, code) -> diagnostic, each failure
    folded under its cause (``CAUSES``)."""
    by_statement: dict[int, dict[str, Diagnostic]] = {}
    for (statement, code), diagnostic in failures.items():
        by_statement.setdefault(statement, {})[code] = diagnostic
    diagnostics = list(layout.diagnostics)
    for statement, found in by_statement.items():
        cause = layout.causes.get(statement)
        if cause is not None:
            diagnostics[cause] = _with_caused(diagnostics[cause], found.values())
            continue
        for code, effects in CAUSES.items():
            if code in found:
                found[code] = _with_caused(found[code], [found.pop(e) for e in effects if e in found])
        diagnostics.extend(found.values())
    return diagnostics


def _with_caused(cause: Diagnostic, effects: Iterable[Diagnostic]) -> Diagnostic:
    caused = sorted((*cause.caused, *effects), key=sort_key)
    return replace(cause, caused=tuple(caused)) if caused else cause


class Validator:
    """Finds, chunk by chunk, the first sample of each statement that fails, per kind of failure."""

    def __init__(
        self,
        layout: Layout,
        statements: Sequence[Statement],
        params: PlanParameters,
        robot: RobotModel,
        world: World,
    ) -> None:
        self.layout = layout
        self.statements = statements
        self.params = params
        self.robot = robot
        self.world = world
        self.first: dict[tuple[int, str], tuple[int, dict]] = {}  # (statement, code) -> (move, details)
        self.counts: dict[tuple[int, str], int] = {}
        self.previous_joints = layout.start_joints.copy()
        # (moves,) bool: the moves from where the arm cannot stand, whose failures are not checked
        self.unchecked = np.zeros(len(layout.moves), dtype=bool)
        self.unchecked[list(layout.unchecked)] = True

    def observe(
        self, chunk: Samples, move_index: np.ndarray, sol: IKSolution | None, contacts: Contacts | None = None
    ) -> None:
        """Record the failures of ``chunk``: its statuses (``contacts`` says what the COLLISION rows hit) and
        its joint jumps."""
        if len(chunk) == 0:
            return
        status = chunk.status
        checked = ~self.unchecked[move_index] if self.unchecked.any() else True
        if status.any():
            for failure, kind in DIAGNOSTIC_CODE_OF_STATUS.items():
                bad = np.flatnonzero((status == failure) & checked)
                if len(bad):
                    self._record(bad, chunk, move_index, kind, sol, contacts)
        jumps = joint_jumps(chunk.joints, self.previous_joints, self.params.max_joint_step)
        jumps = np.flatnonzero(jumps & checked)
        if len(jumps):
            self._record(jumps, chunk, move_index, "joint-jump", sol)
        self.previous_joints = chunk.joints[-1].copy()

    def _record(
        self,
        rows: np.ndarray,
        chunk: Samples,
        move_index: np.ndarray,
        kind: str,
        sol: IKSolution | None,
        contacts: Contacts | None = None,
    ) -> None:
        statement = chunk.statement[rows]
        firsts = np.flatnonzero(np.r_[True, statement[1:] != statement[:-1]])
        counts = np.diff(np.r_[firsts, len(rows)])
        for first, count in zip(firsts, counts, strict=True):
            row = int(rows[first])
            key = (int(chunk.statement[row]), kind)
            self.counts[key] = self.counts.get(key, 0) + int(count)
            if key in self.first:
                continue
            details = {
                "segment": int(chunk.segment[row]),
                "u": float(chunk.u[row]),
                "pose": chunk.pose[row].copy(),
                "joints": chunk.joints[row].copy(),
            }
            if kind == "unreachable-point" and sol is not None:
                details["distance"] = float(sol.reach_distance[row])
                details["too_close"] = bool(sol.too_close[row])
            if kind == "collision" and contacts is not None:
                k = contacts.find(row)
                details["contact"] = self.world.describe(contacts, k)
                details["target"] = int(contacts.target[k])
            if kind == "joint-limit":
                details["joint"] = int(
                    np.flatnonzero(
                        (chunk.joints[row] < self.robot.limits[:, 0]) | (chunk.joints[row] > self.robot.limits[:, 1])
                    )[0]
                )
            if kind == "joint-jump":
                before = chunk.joints[row - 1] if row > 0 else self.previous_joints
                steps = np.abs(chunk.joints[row] - before)
                j = int(np.argmax(steps))
                details["joint"] = j
                details["step"] = float(steps[j])
                # A flip is one step much larger than its neighbours; coarse sampling makes them all large.
                column = chunk.joints[:, j]
                neighbours = [abs(column[row - 1] - column[row - 2])] if row >= 2 else []
                if row + 1 < len(column):
                    neighbours.append(abs(column[row + 1] - column[row]))
                details["flip"] = bool(neighbours) and steps[j] > 4 * max(neighbours)
            self.first[key] = (int(move_index[row]), details)

    def failures(self) -> dict[tuple[int, str], Diagnostic]:
        """(statement, code) -> the diagnostic of its first failing sample of that kind, unless the layout
        reported that failure at the statement's control point."""
        out: dict[tuple[int, str], Diagnostic] = {}
        for (statement_index, kind), (move_index, d) in self.first.items():
            move = self.layout.moves[move_index]
            statement = self.statements[statement_index]
            if (statement_index, kind) in self.layout.reported:
                continue
            segment, u = d["segment"], d["u"]
            where = f"{move.segment_label(segment)} at u = {u:.2f}"
            more = self.counts[(statement_index, kind)] - 1
            tail = f" (and {counted(more, 'more sample')} of this statement)" if more > 0 else ""
            out[statement_index, kind] = self._diagnostic(kind, move.segment_span(statement, segment), where, tail, d)
        return out

    def _diagnostic(self, kind: str, span: Span, where: str, tail: str, d: dict) -> Diagnostic:
        x, y, z = d["pose"][:3]
        at = f"(x {x:.1f}, y {y:.1f}, z {z:.1f} mm)"
        if kind == "unreachable-point":
            side = "too close to the shoulder" if d.get("too_close") else "too far"
            distance = d.get("distance", 0.0)
            return Diagnostic.at(
                span,
                "error",
                kind,
                f"the path leaves the arm's reach {where} {at}: {distance:.1f} mm {side}{tail}",
                "move the control points so the curve between them stays within reach; a lower "
                "tension keeps the curve closer to the straight lines between the points",
            )
        if kind == "joint-limit":
            j = d["joint"]
            lo, hi = self.robot.limits[j]
            value = d["joints"][j]
            bound = hi if value > hi else lo
            return Diagnostic.at(
                span,
                "error",
                kind,
                f"joint {j + 1} ({JOINT_NAMES[j]}) reaches {value:.1f}° {where} {at}, beyond its "
                f"limit of {bound:+.0f}°{tail}",
                "choose another approach or elbow, or move the control points",
            )
        if kind == "collision":
            return Diagnostic.at(
                span,
                "error",
                kind,
                f"{d['contact']} {where} {at}{tail}",
                self.world.advice(d["target"]),
            )
        if kind == "singular":
            return Diagnostic.at(
                span,
                "error",
                kind,
                f"the path crosses the base axis {where} {at}, where the base angle is undefined{tail}",
                "move the control points so the path passes at least 1 mm from the base axis",
            )
        j, limit = d["joint"], self.params.max_joint_step
        step = _finer_than(d["step"], limit)
        if d["flip"]:
            cause = {
                0: "a base flip: the path passes close to the base axis",
                2: "an elbow flip: the arm passes through its stretched position",
            }.get(j, "a wrist flip")
            hint = "more samples do not help a flip: move the control points away from where it happens"
        else:
            cause = "the samples are far apart for this motion"
            hint = "raise granularity for smaller steps, or raise max_joint_step if the motion is intended"
        return Diagnostic.at(
            span,
            "error",
            kind,
            f"joint {j + 1} ({JOINT_NAMES[j]}) jumps {step}° between two samples {where}, "
            f"more than max_joint_step {limit:g}° ({cause}){tail}",
            hint,
        )


def _finer_than(value: float, limit: float) -> str:
    """``value`` with enough decimals to show it is more than ``limit`` (10.04 is not "10.0")."""
    digits = 1
    while round(value, digits) <= limit and digits < 6:
        digits += 1
    return f"{value:.{digits}f}"
