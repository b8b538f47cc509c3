"""Hypothesis strategies shared by the fuzz tests: random edits of a valid text."""

from __future__ import annotations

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
