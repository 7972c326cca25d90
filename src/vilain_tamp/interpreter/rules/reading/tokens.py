"""Words of an instruction as the reader sees them: lower case, contractions spelt out, asides kept.

"Don't" becomes "do not" and "I'd" "i would", so the vocabulary lists each word once; every
token remembers the number of the word it came from, so an error can say "word 4" of what the
person wrote. Brackets and dashes between spaces mark an aside ("(the left one)", "- the left
one -"), which the reader either checks against what it refines or refuses; other symbols
separate words ("cutting-board" is "cutting board").
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Token", "ASIDE_OPEN", "ASIDE_CLOSE", "DASH", "STOPS", "pieces", "words_of"]

#: sentence punctuation kept as tokens
STOPS = frozenset(".;:!?")
ASIDE_OPEN, ASIDE_CLOSE, DASH = "(", ")", "--"

_CONTRACTIONS = {
    "don't": ("do", "not"), "doesn't": ("does", "not"), "didn't": ("did", "not"), "won't": ("will", "not"),
    "can't": ("can", "not"), "cannot": ("can", "not"), "isn't": ("is", "not"), "aren't": ("are", "not"),
    "shouldn't": ("should", "not"), "mustn't": ("must", "not"), "wouldn't": ("would", "not"),
    "it's": ("it", "is"), "that's": ("that", "is"), "there's": ("there", "is"), "what's": ("what", "is"),
    "here's": ("here", "is"), "let's": ("let", "us"), "i'm": ("i", "am"), "you're": ("you", "are"),
    "we're": ("we", "are"), "they're": ("they", "are"), "i'd": ("i", "would"), "we'd": ("we", "would"),
    "you'd": ("you", "would"), "i'll": ("i", "will"), "we'll": ("we", "will"), "you'll": ("you", "will"),
    "i've": ("i", "have"), "you've": ("you", "have"), "we've": ("we", "have"), "it'll": ("it", "will"),
    "they've": ("they", "have"), "that'll": ("that", "will"), "gonna": ("going", "to"), "wanna": ("want", "to"),
}


@dataclass(frozen=True)
class Token:
    """One word or mark; `word` is the 1-based number of the written word it comes from."""

    text: str
    word: int


def pieces(text: str) -> list[str]:
    """Raw pieces: runs of letters, digits, '_' and inner apostrophes; punctuation and asides alone."""
    pieces: list[str] = []
    current: list[str] = []

    def flush() -> None:
        if current:
            word = "".join(current).strip("'")
            if word:
                pieces.append(word)
            current.clear()

    chars = text.replace("\u2019", "'").replace("\u2018", "'").replace("\u2014", " -- ").replace("\u2013", " -- ")
    for at, char in enumerate(chars.lower()):
        if char.isalnum() or char in "_'":
            current.append(char)
            continue
        flush()
        if char in STOPS or char == ",":
            pieces.append(char)
        elif char in "([{":
            pieces.append(ASIDE_OPEN)
        elif char in ")]}":
            pieces.append(ASIDE_CLOSE)
        elif char == "-":
            spaced = (at == 0 or chars[at - 1] in " -") and (at + 1 >= len(chars) or chars[at + 1] in " -")
            if spaced and (not pieces or pieces[-1] != DASH):
                pieces.append(DASH)
    flush()
    return pieces


def words_of(text: str) -> list[Token]:
    """The tokens of an instruction, contractions spelt out, each with the number of its word."""
    tokens: list[Token] = []
    number = 0
    for piece in pieces(text):
        if piece in STOPS or piece in (",", ASIDE_OPEN, ASIDE_CLOSE, DASH):
            tokens.append(Token(piece, number + 1))
            continue
        number += 1
        for part in _CONTRACTIONS.get(piece, (piece,)):
            tokens.append(Token(part, number))
    return tokens
