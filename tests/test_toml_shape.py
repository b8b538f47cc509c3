"""A workspace file's shape is bounded by its size: a dotted key of many parts (whose cost in tomllib is
quadratic) is refused at its place before tomllib reads the file, and values nested deeper than Python's
recursion are placed when tomllib gives up on them.

No timed assertion: the real command runs under an address-space limit (``ulimit -v``) that tomllib's
quadratic memory would pass long before it finished, and the checks themselves are asked directly.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import REPOSITORY
from test_memory_limits import MIB, limited, mapped  # noqa: F401 - mapped is a fixture

from virbot_tui.core.workspace import loads_workspace
from virbot_tui.core.workspace.shape import BLAMELESS_NESTING, MOST_KEY_PARTS, key_problem, nesting_problem

HEAD = 'version = 1\nprogram = "HOME;"\n'
PARTS = 200_000  # a 400 KB file: 24 GB in tomllib
KEY = ".".join(["a"] * MOST_KEY_PARTS)
# fmt: off
HOSTILE = {
    "dotted-key": (HEAD + ".".join(["a"] * PARTS) + " = 1\n", (3, 1), "a dotted key of more than 32 parts"),
    "header": (HEAD + "[" + ".".join(["a"] * PARTS) + "]\nx = 1\n", (3, 2), "a dotted key of more than 32 parts"),
    "quoted-parts": (HEAD + "x = { " + ".".join(['"a"'] * PARTS) + " = 1 }\n", (3, 7), "a dotted key"),
    "spaced-parts": (HEAD + " . ".join(["a"] * PARTS) + " = 1\n", (3, 1), "a dotted key"),
    "arrays": (HEAD + "x = " + "[" * 100_000 + "]" * 100_000 + "\n", (3, 5 + 99_999),
               "arrays or tables nested 100,000 deep here: too deep to read"),
    "inline-tables": (HEAD + "x = " + "{ a = " * 50_000 + "1" + " }" * 50_000 + "\n", (3, 5 + 6 * 49_999),
                      "arrays or tables nested 50,000 deep here: too deep to read"),
}
# fmt: on


@pytest.mark.parametrize("name", list(HOSTILE))
def test_a_hostile_shape_is_refused_at_its_place_within_a_small_address_space(
    tmp_path: Path,
    name: str,
    mapped: int,  # noqa: F811
) -> None:
    text, (line, column), message = HOSTILE[name]
    (tmp_path / "w.toml").write_text(text)
    checked = limited(["-m", "virbot_tui", "check", "--format", "json", "w.toml"], mapped + 300 * MIB, tmp_path)
    assert checked.returncode == 1, checked.stderr
    [diagnostic] = json.loads(checked.stdout)[0]["diagnostics"]
    assert (diagnostic["line"], diagnostic["column"], diagnostic["code"]) == (line, column, "invalid-file")
    assert diagnostic["message"].startswith(message)


def test_the_app_s_reading_refuses_it_too() -> None:
    # in this process, without a limit: few enough parts that tomllib would read them in well under a GB
    workspace, [diagnostic] = loads_workspace(HEAD + ".".join(["a"] * 2000) + " = 1\n")
    assert workspace is None and diagnostic.message == "a dotted key of more than 32 parts"


def test_as_many_parts_as_allowed_are_fine_and_one_more_is_not() -> None:
    assert key_problem(f"{HEAD}{KEY} = 1\n[{KEY}]\nx = 1\n[[{KEY}]]\n") is None
    problem = key_problem(f"{HEAD}{KEY} = 1\nb.{KEY} = 1\n")
    assert problem is not None and (problem.line, problem.column, problem.end_column) == (4, 1, 65)


def test_a_nesting_tomllib_reads_is_not_blamed() -> None:
    nested = "[" * BLAMELESS_NESTING + "]" * BLAMELESS_NESTING
    assert nesting_problem(f"{HEAD}x = {nested}\n") is None
    problem = nesting_problem(f"{HEAD}x = [{nested}]\n")
    assert problem is not None and (problem.line, problem.column) == (3, 5 + BLAMELESS_NESTING)


@pytest.mark.parametrize(
    "text",
    [
        HEAD + "# " + "." * 100 + " " + "a." * 100 + " [[[[" * 20 + "\n",
        HEAD + 'note = "' + "a." * 100 + "[" * 100 + '"\n',
        HEAD + "note = '" + "a." * 100 + "{" * 100 + "'\n",
        HEAD + 'note = """\n' + "a." * 100 + "\n" + "[" * 100 + '\n"""\n',
        HEAD + "note = '''\n" + "{" * 100 + "\n'''\n",
        HEAD + 'note = "\\"' + "[" * 100 + '"\n',
        HEAD + "]" * 100 + "\nx = [[1]]\n",  # stray closers do not count below 0
    ],
    ids=["comment", "basic", "literal", "multi-line", "multi-line-literal", "escaped-quote", "stray-closers"],
)
def test_strings_and_comments_hold_no_structure(text: str) -> None:
    assert key_problem(text) is None and nesting_problem(text) is None


def test_a_key_after_a_long_string_is_still_found() -> None:
    text = HEAD + 'note = """\n' + "a." * 100 + '\n"""\n' + "# " + KEY + ".a\n" + "x." + KEY + " = 1\n"
    problem = key_problem(text)
    assert problem is not None and (problem.line, problem.column) == (7, 1)


def test_stray_closers_do_not_hide_what_opens_after_them() -> None:
    problem = nesting_problem(HEAD + "]" * 100 + "\nx = " + "[" * 40 + "]" * 40 + "\n")
    assert problem is not None and (problem.line, problem.column) == (4, 5 + 39)


def test_every_bundled_and_test_workspace_passes() -> None:
    files = [*REPOSITORY.glob("programs/*.toml"), *REPOSITORY.glob("tests/data/*.toml")]
    files += list(REPOSITORY.glob("virbot_tui/**/*.toml"))
    assert files
    for path in files:
        text = path.read_text()
        assert key_problem(text) is None and nesting_problem(text) is None, path
