"""Refusals that name the words: where the reader stopped, and what it expected there.

Every refusal is one line: "cannot read the instruction '...': did not understand 'juggle the
apple' (word 1); expected an action (...)", or, when the words run out, "the instruction ends
too early after 'put the apple'; expected where to put it (...)". The word number counts the
words as written (a contraction is one word), so a person can find it.
"""

from __future__ import annotations

from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.interpreter.rules.reading.tokens import ASIDE_CLOSE, ASIDE_OPEN, DASH, STOPS, Token

__all__ = ["Unplaced", "refusal", "EXPECT_ACTION", "EXPECT_DEST", "EXPECT_GAP", "EXPECT_MODAL", "EXPECT_STATE",
           "EXPECT_BY", "EXPECT_GERUND"]

EXPECT_ACTION = "an action (put, place, move, bring, transfer, set, slice, cut, chop or serve)"
EXPECT_DEST = "where to put it ('on', 'onto', 'in', 'into' or 'to' and a location)"
EXPECT_GAP = "'and', 'then' or a comma before the next action, or the end of the instruction"
EXPECT_MODAL = "what should become of it ('should', 'must', 'has to' or 'needs to' and e.g. 'be on the plate')"
EXPECT_STATE = "where it should end up ('on', 'in' ... and a location) or 'sliced'"
EXPECT_BY = "'by' and what to do (e.g. 'by putting the cucumber on the plate')"
EXPECT_GERUND = "what to do, as a verb in -ing ('putting', 'moving', 'slicing')"
_MARKS = STOPS | {",", ASIDE_OPEN, ASIDE_CLOSE, DASH}


class Unplaced(Exception):
    """Internal: the token at `at` (or the end) cannot be placed in a frame; `expected` says what would fit."""

    def __init__(self, at: int, expected: str) -> None:
        super().__init__(expected)
        self.at = at
        self.expected = expected


def refusal(instruction: str, tokens: list[Token], at: int, expected: str) -> InstructionError:
    """The one-line error for `Unplaced(at, expected)` in `instruction`."""
    if at >= len(tokens):
        tail = " ".join(token.text for token in tokens[max(0, len(tokens) - 4):])
        message, words = f"the instruction ends too early after '{tail}'; expected {expected}", None
    else:
        end = at
        while end < len(tokens) and end - at < 4 and tokens[end].text not in _MARKS:
            end += 1
        words = " ".join(token.text for token in tokens[at:max(end, at + 1)])
        message = f"did not understand '{words}' (word {tokens[at].word}); expected {expected}"
    return InstructionError(f"cannot read the instruction '{instruction.strip()}': {message}", words=words,
                            expected=(expected,))
