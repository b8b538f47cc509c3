"""The workspace file of REFERENCE §3: load and validate it, edit it in place, save it atomically.

Values are read with :mod:`tomllib` (strict, standard) and the file is kept as a live :mod:`tomlkit` document,
edited in place, so the user's comments, order and formatting survive a save; an unmodified workspace dumps
to exactly the text it was loaded from (``document``).

Every problem becomes one positioned :class:`Diagnostic` (``checks``, ``place_checks``, ``toml_errors``).
tomllib keeps no positions, so keys are found by scanning the raw text (``source_map``); a problem whose place
cannot be found is reported at 1:1. A file with a structural problem (not TOML, an unknown version, no program,
``points`` or ``parameters`` not tables) gives no workspace; other problems leave a usable workspace with
the bad parts left out (points, control points) or at their defaults (parameters), and the errors listed.

The program is parsed at the places its characters would have if its string were written verbatim, which
they have in ``'''`` strings and in ``\"\"\"`` strings without backslash escapes, and which the app's editor
shows; :class:`ProgramPositions` moves a place to where an escaped string really has the character.

Loading and saving (atomically, through :mod:`virbot_tui.core.file_targets`) is ``storage``; what a workspace
remembers of its file (its byte-order mark and line endings, and the file as read, to notice a change on
disk) is ``origin``; the parameters' schema is :mod:`virbot_tui.core.parameters`.
"""

from ..parameters import ParameterRule, ParameterValue, parameter_rules, parameter_warning, validate_parameter
from .checks import (
    DEFAULT_PARAMETERS,
    JOINT_NAMES,
    LARGEST_VALUE,
    ROBOT_NAME,
    TOP_LEVEL_KEYS,
    WORKSPACE_VERSION,
    Parameters,
)
from .document import NotEditable, Workspace
from .origin import DiskState, TextForm
from .source_map import ProgramPositions
from .storage import (
    SaveRefused,
    WorkspaceError,
    check_save_target,
    editing_problems,
    load_workspace,
    loads_workspace,
    new_workspace,
    save_workspace,
)

__all__ = [
    "DEFAULT_PARAMETERS",
    "JOINT_NAMES",
    "LARGEST_VALUE",
    "NotEditable",
    "ROBOT_NAME",
    "TOP_LEVEL_KEYS",
    "WORKSPACE_VERSION",
    "ParameterRule",
    "ParameterValue",
    "Parameters",
    "DiskState",
    "ProgramPositions",
    "SaveRefused",
    "TextForm",
    "Workspace",
    "WorkspaceError",
    "check_save_target",
    "editing_problems",
    "load_workspace",
    "loads_workspace",
    "new_workspace",
    "parameter_rules",
    "parameter_warning",
    "save_workspace",
    "validate_parameter",
]
