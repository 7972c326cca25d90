"""Noun phrases as written: what a phrase says about the thing it means, before it is resolved.

A mention is read from its words alone: determiners ("the", "another", "both"), modifiers
(description words from the knowledge, ordinals, "other", "empty", "sliced", sides such as
"left"), a head (an object name, a family such as "plate", a category such as "fruit", the
anaphoric "one", a pronoun, "there", or "the slices"), and what follows the head ("slices" in
"cucumber slices", "on the right", "with the tomato on it", "that is on the tray"). Which objects
it means is decided later, against the scene and what came before (references.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping

from vilain_tamp.interpreter.rules.lexicon import _Entry, _Lexicon
from vilain_tamp.interpreter.rules.reading.words import (
    BASE,
    DEFINITE,
    FREE_WORDS,
    IGNORED_MODIFIERS,
    INDEFINITE,
    NUMBER_WORDS,
    ORDINALS,
    OTHER_WORDS,
    POSITIONS,
    SIDE_TAILS,
    SLICE_NOUNS,
    SLICED_WORDS,
    VERBS,
)

__all__ = ["Determiners", "Mention", "read_mention"]

_PLACE_PRONOUNS = frozenset({"there"})
_ITEM_PRONOUNS = frozenset({"it", "them", "they"})
_SIDE_PREPS = frozenset({"on", "to", "at", "in", "toward", "towards"})
_ARM_AFTER_ONE = frozenset({"handed", "arm", "hand", "robot", "gripper"})
_HOLDING = (("that", "has"), ("that", "holds"), ("which", "has"), ("which", "holds"), ("holding",), ("with",))
_RELATIVES = (("that", "is"), ("which", "is"), ("that", "are"), ("which", "are"), ("that", "sits"),
              ("that", "stands"), ("sitting",), ("standing",), ("lying",), ("currently",))


@dataclass(frozen=True)
class Determiners:
    """What the determiners of a phrase say: definite, indefinite, "other", plural, how many."""

    definite: bool = False
    indefinite: bool = False
    other: bool = False
    plural: bool = False
    count: int | None = None
    words: tuple[str, ...] = ()

    @property
    def any(self) -> bool:
        return bool(self.words)


@dataclass(frozen=True)
class Mention:
    """One noun phrase: its token span and words, and what it says (see the module docstring)."""

    start: int
    end: int
    text: str
    det: Determiners = field(default_factory=Determiners)
    head: _Entry | None = None
    #: "it"/"them" (the items last mentioned), "there" (the place last mentioned), "one" (the head of
    #: the last phrase of this kind: "the left one"), "slices" ("the slices": the food last sliced)
    pronoun: str | None = None
    modifiers: tuple[str, ...] = ()
    sides: tuple[str, ...] = ()
    sliced: bool = False
    of: "Mention | None" = None  # "slices of the carrot"
    holding: "Mention | None" = None  # "the plate with the tomato (on it)"
    standing: "Mention | None" = None  # "the apple that is on the tray"

    def names_locations(self, objects: Mapping[str, str]) -> bool:
        """Whether the head names locations only (known before the phrase is resolved)."""
        return self.head is not None and bool(self.head.names) and all(
            objects.get(name) == "location" for name in self.head.names)


def _determiners(words: list[str], at: int) -> tuple[Determiners, int]:
    definite = indefinite = other = plural = False
    count: int | None = None
    seen: list[str] = []
    while at < len(words):
        word = words[at]
        if word == "both":
            plural, count = True, 2
        elif word in ("all", "each", "every"):
            plural = True
        elif word in NUMBER_WORDS and word != "one":
            plural, count = True, NUMBER_WORDS[word]
        elif word == "another":
            indefinite = other = True
        elif word in DEFINITE:
            definite = True
        elif word in INDEFINITE:
            indefinite = True
        else:
            break
        seen.append(word)
        at += 1
        if at < len(words) and words[at] == "of" and word in ("both", "all", "each", "some", "any") | NUMBER_WORDS.keys():
            seen.append("of")
            at += 1
    return Determiners(definite, indefinite, other, plural, count, tuple(seen)), at


def _one(words: list[str], at: int) -> bool:
    """The anaphoric "one" ("the left one"), not "one-handed" or "one arm"."""
    return at < len(words) and words[at] in ("one", "ones") and not (
        at + 1 < len(words) and words[at + 1] in _ARM_AFTER_ONE)


def _is_modifier(word: str, lexicon: _Lexicon, after_determiner: bool) -> bool:
    """A word that may stand before a head; one that is also a verb needs a determiner first
    ("cut the carrot" is an order, "the cut carrot" a phrase)."""
    if word in SIDE_TAILS:
        return after_determiner
    modifier = (word in lexicon.modifiers or word in ORDINALS or word in OTHER_WORDS or word in FREE_WORDS
                or word in SLICED_WORDS or word in IGNORED_MODIFIERS or word in POSITIONS)
    if not modifier:
        return False
    verb = VERBS.get(word)
    if (verb is not None and verb.form == BASE) or word in FREE_WORDS or word == "left" or word in ORDINALS:
        return after_determiner
    return True


def _head(words: list[str], start: int, end: int, lexicon: _Lexicon) -> tuple[int, _Entry, int] | None:
    """The lexicon match reaching furthest right from a position in [start, end]; of two reaching
    equally far the longer ("the knife holder" is knife_holder, not a holder)."""
    best: tuple[int, int, _Entry, int] | None = None
    for at in range(start, min(end, len(words) - 1) + 1):
        matched = lexicon.match(words, at)
        if matched is not None and words[at + matched[1] - 1] == "one" and at + matched[1] < len(words) and \
                words[at + matched[1]] in _ARM_AFTER_ONE:
            matched = lexicon.match(words[:at + matched[1] - 1], at)  # "the plate one-handed" is not plate one
        if matched is not None and (best is None or at + matched[1] > best[0]):
            best = (at + matched[1], at, matched[0], matched[1])
    return None if best is None else (best[1], best[2], best[3])


def _side_after(words: list[str], at: int, lexicon: _Lexicon) -> tuple[str, int] | None:
    """"on the right", "to the left", "in the middle", "at the front", "on the left-hand side": a
    side that follows its head; None when an object follows ("on the right plate" is a place)."""
    if at + 1 >= len(words) or words[at] not in _SIDE_PREPS:
        return None
    ahead = at + 1
    if ahead < len(words) and words[ahead] in ("the", "your", "its"):
        ahead += 1
    if ahead >= len(words) or words[ahead] not in POSITIONS:
        return None
    side = POSITIONS[words[ahead]]
    ahead += 1
    while ahead < len(words) and words[ahead] in SIDE_TAILS:
        ahead += 1
    if ahead < len(words) and (lexicon.match(words, ahead) is not None or _one(words, ahead)):
        return None
    return side, ahead


def read_mention(words: list[str], at: int, lexicon: _Lexicon, objects: Mapping[str, str]) -> Mention | None:
    """The noun phrase starting at `at`, or None when none does (nothing is consumed then).

    A phrase whose determiners are not followed by anything it can read is returned with no head
    and no pronoun, so the caller can say what was expected after "the".
    """
    start = at
    det, at = _determiners(words, at)
    text = lambda end: " ".join(words[start:end])  # noqa: E731
    if at < len(words) and words[at] in _ITEM_PRONOUNS and not det.definite:
        mention = Mention(start, at + 1, text(at + 1), det, pronoun="it")
        return _tail(words, mention, lexicon, objects)
    if at < len(words) and words[at] in _PLACE_PRONOUNS and not det.any:
        return Mention(start, at + 1, text(at + 1), det, pronoun="there")
    if at < len(words) and words[at] in SLICE_NOUNS and (det.any or (at + 1 < len(words) and words[at + 1] == "of")):
        if at + 1 < len(words) and words[at + 1] == "of":
            inner = read_mention(words, at + 2, lexicon, objects)
            if inner is None or (inner.head is None and inner.pronoun is None):
                return Mention(start, at + 2, text(at + 2), det)
            return Mention(start, inner.end, text(inner.end), det, sliced=True, of=inner)
        return Mention(start, at + 1, text(at + 1), det, pronoun="slices", sliced=True)
    head_start = at
    end = at
    while end < len(words) and _is_modifier(words[end], lexicon, det.any or end > head_start):
        end += 1
    found = _head(words, head_start, end, lexicon)
    if found is None:
        if _one(words, end) and (end > head_start or det.any):
            modifiers = tuple(words[head_start:end])
            rest, sides, sliced_word = _split_modifiers(modifiers)
            mention = Mention(start, end + 1, text(end + 1), det, pronoun="one", modifiers=rest, sides=sides,
                              sliced=sliced_word)
            return _tail(words, mention, lexicon, objects)
        if det.any and (det.plural or words[at - 1] in ("those", "these")) and not (end > head_start):
            return Mention(start, at, text(at), det, pronoun="it")  # "both", "all of them" read above; "those"
        if det.any:
            return Mention(start, at, text(at), det)
        return None
    head_at, entry, length = found
    modifiers = tuple(words[head_start:head_at])
    at = head_at + length
    sliced = False
    if at < len(words) and words[at] in SLICE_NOUNS:  # "the cucumber slices"
        at += 1
        sliced = True
    rest, sides, sliced_word = _split_modifiers(modifiers)
    mention = Mention(start, at, text(at), det, head=entry, modifiers=rest, sides=sides, sliced=sliced_word or sliced)
    return _tail(words, mention, lexicon, objects)


def _split_modifiers(modifiers: tuple[str, ...]) -> tuple[tuple[str, ...], tuple[str, ...], bool]:
    """The modifiers other than sides, the sides they name, and whether one says "sliced"."""
    sides = tuple(POSITIONS[word] for word in modifiers if word in POSITIONS)
    rest = tuple(word for word in modifiers if word not in POSITIONS and word not in SIDE_TAILS)
    return rest, sides, any(word in SLICED_WORDS for word in rest)


def _several(mention: Mention, lexicon: _Lexicon, objects: Mapping[str, str]) -> bool:
    """A place phrase that may mean more than one location ("the plate" beside plate2, "a bowl")."""
    if mention.head is None or not mention.names_locations(objects):
        return False
    names = mention.head.names
    if mention.head.kind != "object":
        return len(names) > 1
    base = names[0].lower().rstrip("0123456789").rstrip("_")
    return len(lexicon.families.get(base, ())) > 1


def _tail(words: list[str], mention: Mention, lexicon: _Lexicon, objects: Mapping[str, str]) -> Mention:
    """What may follow a head: a side ("on the right"), what a place holds ("with the tomato on
    it"), where an item stands ("that is on the tray")."""
    at = mention.end
    side = _side_after(words, at, lexicon)
    if side is not None:
        name, at = side
        mention = replace(mention, end=at, sides=mention.sides + (name,))
    holds = next((len(lead) for lead in _HOLDING if tuple(words[at:at + len(lead)]) == lead), 0)
    if holds and (_several(mention, lexicon, objects) or mention.pronoun == "one"):
        inner = read_mention(words, at + holds, lexicon, objects)
        if inner is not None and inner.head is not None and all(
                objects.get(name) in ("food", "tool", "item") for name in inner.head.names):
            at = inner.end
            for tail in (("on", "it"), ("in", "it"), ("on", "top"), ("inside",), ("in",), ("on",)):
                if tuple(words[at:at + len(tail)]) == tail and (len(tail) > 1 or at + 1 >= len(words)
                                                                  or words[at + 1] in ",.;:!?"):
                    at += len(tail)
                    break
            mention = replace(mention, end=at, holding=inner)
    for relative in _RELATIVES:
        if tuple(words[at:at + len(relative)]) == relative:
            ahead = at + len(relative)
            if ahead < len(words) and words[ahead] in ("on", "in", "inside", "at"):
                inner = read_mention(words, ahead + 1, lexicon, objects)
                if inner is not None and inner.names_locations(objects):
                    mention = replace(mention, end=inner.end, standing=inner)
            break
    return replace(mention, text=" ".join(words[mention.start:mention.end]))
