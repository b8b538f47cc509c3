"""Hypothesis strategies shared by the fuzz tests: random edits of a valid text, and its numbers replaced by
extreme ones."""

from __future__ import annotations

import re

from hypothesis import strategies as st


def mutations(text: str, alphabet: st.SearchStrategy[str], max_edits: int) -> st.SearchStrategy[str]:
    """``text`` after 1 … ``max_edits`` random deletions, insertions and replacements from ``alphabet``."""

    @st.composite
    def mutated(draw: st.DrawFn) -> str:
        characters = list(text)
        for _ in range(draw(st.integers(1, max_edits))):
            index = draw(st.integers(0, len(characters)))
            operation = draw(st.sampled_from(["delete", "insert", "replace"]))
            character = draw(alphabet)
            if operation == "insert":
                characters.insert(index, character)
            elif index < len(characters):
                if operation == "delete":
                    del characters[index]
                else:
                    characters[index] = character
        return "".join(characters)

    return mutated()


# Numbers at the edges of what an int or a float can be, as TOML writes them: huge integers (past float's
# range, past Python's 4,300 digits), huge and tiny floats (the largest, subnormals), inf and nan, and the
# edges of the workspace's own ranges.
EXTREME_NUMBERS = st.sampled_from(
    [
        "0",
        "-0.0",
        "1",
        "0.5",
        "100000",
        "100001",
        "1000000",
        "1000000.0000001",
        "1e-300",
        "5e-324",
        "-5e-324",
        "2.2250738585072014e-308",
        "1e300",
        "9e307",
        "1.7976931348623157e308",
        "-1.7976931348623157e308",
        "inf",
        "-inf",
        "nan",
        "9" * 20,
        "1" + "0" * 308,
        "-" + "9" * 400,
        "9" * 5000,
    ]
)
# A number written alone (not a digit of a name such as P1).
_NUMBER = re.compile(r"(?<![\w.+\-])[+\-]?[0-9]+(?:\.[0-9]+)?(?:[eE][+\-]?[0-9]+)?(?![\w.])")


def with_extreme_numbers(text: str) -> st.SearchStrategy[str]:
    """``text`` with one to three of its numbers replaced by ``EXTREME_NUMBERS``."""
    places = [match.span() for match in _NUMBER.finditer(text)]

    @st.composite
    def replaced(draw: st.DrawFn) -> str:
        chosen = draw(st.sets(st.sampled_from(range(len(places))), min_size=1, max_size=3))
        pieces, copied = [], 0
        for index in sorted(chosen):
            start, end = places[index]
            pieces += [text[copied:start], draw(EXTREME_NUMBERS)]
            copied = end
        return "".join(pieces) + text[copied:]

    return replaced()
