"""The instruction cut into units: verbs, mentions, places, connectives, order words, glue.

Each position is read by the longest thing that fits, in this order: punctuation and asides; a
slicing result ("into thin slices", "in half"); an arm phrase (constraints.py); a phrase of two or
more words from the vocabulary ("make sure", "after that", "where it is", "out of the way", "on top
of"); a mention (mentions.py); a verb; a single vocabulary word. A position nothing fits becomes an
UNKNOWN unit, which the reader refuses naming the word. Units say what the words are, not what
they do in the instruction: that is assembly.py's.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from vilain_tamp.interpreter.rules.constraints import ArmConstraint, read_arm_phrase
from vilain_tamp.interpreter.rules.lexicon import _Lexicon
from vilain_tamp.interpreter.rules.reading.mentions import Mention, read_mention
from vilain_tamp.interpreter.rules.reading.tokens import ASIDE_CLOSE, ASIDE_OPEN, DASH, STOPS
from vilain_tamp.interpreter.rules.reading.words import (
    AWAY,
    BASE,
    CLEAR,
    CONDITIONS,
    DEST_PREPS,
    EXISTENTIALS,
    FILLERS,
    FREE_WORDS,
    GLUE,
    IN_THE_WAY,
    KEEP_HERE,
    NUMBER_WORDS,
    ORDER,
    PARTICIPLE,
    PARTICLES,
    ROOM_WORDS,
    SLICE_NOUNS,
    SLICE_SIZES,
    SOURCE_PREPS,
    SUBORDINATORS,
    VERBS,
    WITH_PREPS,
    Verb,
)

__all__ = ["Unit", "chunk"]

# unit kinds
VERB, MENTION, DEST, SOURCE, WITH, BY, FOR = "verb", "mention", "dest", "source", "with", "by", "for"
AND, OR, BUT, COMMA, STOP, ASIDE = "and", "or", "but", "comma", "stop", "aside"
ORDER_WORD, SUB, GLUE_WORD, FILLER, COND = "order", "sub", "glue", "filler", "condition"
HERE, AWAY_WORD, IN_WAY, FREE, EXIST, RESULT, NOT, ARMS, CLEFT = (
    "here", "away", "in_way", "free", "exist", "result", "not", "arms", "cleft")
PARTICLE, UNKNOWN = "particle", "unknown"


@dataclass(frozen=True)
class Unit:
    """Tokens [start, end) read as one thing of `kind`; `value` says which order word, subordinator
    or aside mark, or for UNKNOWN "object" when determiners came first ("the zorble")."""

    kind: str
    start: int
    end: int
    text: str
    verb: Verb | None = None
    mention: Mention | None = None
    value: str = ""
    arms: ArmConstraint | None = None

    def verb_of(self) -> Verb:
        """The verb of a VERB unit (chunk() gives each one its verb); a unit of another kind has none."""
        if self.verb is None:
            raise ValueError(f"the {self.kind} unit '{self.text}' has no verb")
        return self.verb

    def arms_of(self) -> ArmConstraint:
        """The constraint of an ARMS unit (chunk() gives each one its constraint); a unit of another kind has none."""
        if self.arms is None:
            raise ValueError(f"the {self.kind} unit '{self.text}' has no arm constraint")
        return self.arms

    def mention_of(self) -> Mention:
        """The mention of a MENTION unit (chunk() gives each one its mention); a unit of another kind has none."""
        if self.mention is None:
            raise ValueError(f"the {self.kind} unit '{self.text}' has no mention")
        return self.mention


def _table() -> dict[tuple[str, ...], tuple[str, str]]:
    table: dict[tuple[str, ...], tuple[str, str]] = {}
    for phrases, kind in ((FILLERS, FILLER), (GLUE, GLUE_WORD), (CONDITIONS, COND), (KEEP_HERE, HERE),
                          (AWAY, AWAY_WORD), (IN_THE_WAY, IN_WAY), (EXISTENTIALS, EXIST)):
        for phrase in phrases:
            table.setdefault(phrase, (kind, ""))
    for phrase, value in ORDER.items():
        table[phrase] = (ORDER_WORD, value)
    for phrase, value in SUBORDINATORS.items():
        table.setdefault(phrase, (SUB, value))
    for phrase in DEST_PREPS:
        table.setdefault(phrase, (DEST, ""))
    for phrase in SOURCE_PREPS:
        table.setdefault(phrase, (SOURCE, ""))
    for phrase in WITH_PREPS:
        table.setdefault(phrase, (WITH, ""))
    for phrase in (("and",), ("&",), ("plus",), ("as", "well", "as"), ("along", "with"), ("together", "with")):
        table[phrase] = (AND, "")
    for phrase in (("or",), ("nor",), ("either",), ("and", "or")):
        table[phrase] = (OR, "")
    table[("but",)] = (BUT, "")
    table[("by",)] = (BY, "")
    table[("for",)] = (FOR, "")
    table[("is", "where")] = (CLEFT, "")
    table[("are", "where")] = (CLEFT, "")
    for word in ("not", "never", "no", "without"):
        table[(word,)] = (NOT, "")
    for aux in ("do", "does", "did", "will", "can", "should", "must", "is", "are", "please", "would"):
        table[(aux, "not")] = (NOT, "")
    table[("please", "do", "not")] = (NOT, "")
    for word in FREE_WORDS:
        table.setdefault((word,), (FREE, ""))
    return table


_TABLE = _table()
_LONGEST = max(len(phrase) for phrase in _TABLE)
_ROOM_QUANTITIES = frozenset({"some", "enough", "a", "bit", "of", "little", "more"})
_CLEAR_PARTICLES = frozenset({"up", "off", "out", "away"})
_AUXILIARIES = frozenset({"have", "has", "had", "having", "get", "gets", "got", "getting"})


def _phrase(words: list[str], at: int, shortest: int) -> tuple[str, str, int] | None:
    for length in range(min(_LONGEST, len(words) - at), shortest - 1, -1):
        found = _TABLE.get(tuple(words[at:at + length]))
        if found is not None:
            return found[0], found[1], at + length
    return None


def _result(words: list[str], at: int) -> int | None:
    """The end of "into (thin) slices", "in half", "into two", "in 4 pieces" starting at `at`, or None."""
    if words[at] not in ("into", "in"):
        return None
    ahead = at + 1
    if ahead < len(words) and words[ahead] in ("half", "halves", "two", "quarters"):
        return ahead + 1
    while ahead < len(words) and (words[ahead] in SLICE_SIZES or words[ahead] in NUMBER_WORDS or words[ahead].isdigit()
                                  or words[ahead] in ("a", "some")):
        ahead += 1
    if ahead < len(words) and words[ahead] in SLICE_NOUNS:
        return ahead + 1
    return None


def _verb(words: list[str], at: int) -> tuple[Verb, int] | None:
    """A verb and its particles ("pick up", "free up", "make room"), or None."""
    word = words[at]
    if word in ("make", "makes", "making") and at + 1 < len(words):
        ahead = at + 1
        while ahead < len(words) and words[ahead] in _ROOM_QUANTITIES:
            ahead += 1
        if ahead < len(words) and words[ahead] in ROOM_WORDS:
            return Verb("make room", CLEAR, {"make": BASE, "makes": BASE}.get(word, "gerund")), ahead + 1
        return None
    verb = VERBS.get(word)
    if verb is None:
        return None
    end = at + 1
    particles = _CLEAR_PARTICLES if verb.frame == CLEAR else PARTICLES
    if end < len(words) and words[end] in particles:
        prep = _phrase(words, end, 2)
        if prep is None or prep[0] not in (DEST, SOURCE):
            end += 1
    return verb, end


def chunk(words: list[str], lexicon: _Lexicon, objects: Mapping[str, str]) -> list[Unit]:
    """The units of an instruction's words (see the module docstring)."""
    units: list[Unit] = []
    at = 0
    robots = lexicon.robots

    def add(kind: str, end: int, *, verb: Verb | None = None, mention: Mention | None = None, value: str = "",
            arms: ArmConstraint | None = None) -> None:
        nonlocal at
        units.append(Unit(kind, at, end, " ".join(words[at:end]), verb=verb, mention=mention, value=value, arms=arms))
        at = end

    while at < len(words):
        word = words[at]
        if word == ",":
            add(COMMA, at + 1)
            continue
        if word in STOPS:
            add(STOP, at + 1)
            continue
        if word in (ASIDE_OPEN, ASIDE_CLOSE, DASH):
            add(ASIDE, at + 1, value=word)
            continue
        result = _result(words, at)
        if result is not None:
            add(RESULT, result)
            continue
        arms = read_arm_phrase(words, at, robots)
        if arms is not None:
            add(ARMS, arms[1], arms=arms[0])
            continue
        if word == "to" and at + 1 < len(words) and (words[at + 1] in ("be", "have", "get", "make")
                                                     or VERBS.get(words[at + 1], Verb("", "", "")).form == BASE):
            add(GLUE_WORD, at + 1)  # "I want you to put ...": an infinitive, not a destination
            continue
        if word in _AUXILIARIES and at + 1 < len(words) and (
                words[at + 1] == "been" or VERBS.get(words[at + 1], Verb("", "", "")).form == PARTICIPLE):
            add(GLUE_WORD, at + 1)  # "once you have sliced it", "the apple gets sliced"
            continue
        if word == "both" and at + 1 < len(words) and words[at + 1] in VERBS:
            add(FILLER, at + 1)  # "both put the apple ... and slice ..."
            continue
        phrase = _phrase(words, at, 2)
        if phrase is not None:
            add(phrase[0], phrase[2], value=phrase[1])
            continue
        mention = read_mention(words, at, lexicon, objects)
        if mention is not None:
            if mention.head is None and mention.pronoun is None and mention.of is None:
                units.append(Unit(UNKNOWN, mention.end, mention.end + 1, " ".join(words[mention.end:mention.end + 1]),
                                  value="object"))
                at = mention.end + 1
                continue
            add(MENTION, mention.end, mention=mention)
            continue
        if word in FREE_WORDS and units and (units[-1].kind == MENTION or (
                units[-1].kind == GLUE_WORD and len(units) > 1 and units[-2].kind == MENTION)):
            add(FREE, at + 1)  # "leave the plate empty": the state of the place, not "empty the plate"
            continue
        verb = _verb(words, at)
        if verb is not None:
            add(VERB, verb[1], verb=verb[0])
            if verb[0].lemma in ("stay", "remain", "keep") and at < len(words) and words[at] == "put":
                add(HERE, at + 1)  # "stay put"
            continue
        phrase = _phrase(words, at, 1)
        if phrase is not None:
            add(phrase[0], phrase[2], value=phrase[1])
            continue
        if word in PARTICLES:
            add(PARTICLE, at + 1)
            continue
        add(UNKNOWN, at + 1)
    return units
