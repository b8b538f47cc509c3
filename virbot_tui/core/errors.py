"""The errors virbot raises on purpose, as one family, so that a caller tells a refusal from a bug.

``VirbotError`` is the base of every error that reports bad input or a refusal; anything else that escapes
the core (a numpy ``ValueError`` deep in a computation, say) is a bug, and the app and the command line show
it as one. ``EditRefused`` is what an edit, a parameter value or a save is refused with: the app shows its
message as the reason and keeps the workspace as it was. The refusals are also ``ValueError`` (what a bad
value is in Python), so code that caught ``ValueError`` before still does.
"""


class VirbotError(Exception):
    """An error virbot raises on purpose: its message, one line, says what was wrong with the input."""


class EditRefused(VirbotError, ValueError):
    """An edit, a value or a save that the workspace refuses; the message says why, and nothing changed."""


def describe_bug(error: BaseException) -> str:
    """An unexpected error on one line, as the app and the command line report a bug: its type and message."""
    return f"{type(error).__name__}: {' '.join(str(error).split())}"
