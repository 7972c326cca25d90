"""The object lexicon of an instruction: what each word sequence names in this problem.

Entries are built per problem from its objects and the domain knowledge: names and their
spellings ("cutting board", "plate 2", "plate two"), families (plate, plate2), categories
("fruit", "vegetables"), objects the domain knows but the scene lacks (mentioning one is an
error), and the description words of present objects, used as modifiers ("the orange
vegetable"). The closed vocabulary (verbs, glue, order words) is the reader's
(reading/words.py). Also here: `InstructionError` and the plain `tokenize` the rules reviser's
wording check shares.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Iterable, Mapping

from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.rules.reading import words as _words
from vilain_tamp.interpreter.rules.reading.tokens import ASIDE_CLOSE, ASIDE_OPEN, DASH, pieces
from vilain_tamp.interpreter.rules.reading.words import (  # noqa: F401  (re-exported vocabulary)
    DEFINITE,
    FREE_WORDS,
    GERUND,
    IGNORED_MODIFIERS,
    INDEFINITE,
    NUMBER_WORDS,
    ORDINALS,
    OTHER_WORDS,
    POSITIONS,
    PRONOUNS,
    SIDE_TAILS,
    SLICE_NOUNS,
    SLICE_SIZES,
    SLICED_WORDS,
    VERBS,
)
from vilain_tamp.symbolic.knowledge import DomainKnowledge

# Predicate names of the cooking domain the goals use (its canonical spellings).
AT, SLICED, SERVED = "At", "isSliced", "Served"

# The closed vocabulary is the reader's (reading/words.py); these names stay importable here.
ALL_VERBS = frozenset(VERBS)
GERUNDS = {word: verb.lemma for word, verb in VERBS.items() if verb.form == GERUND}
SLICE_RESULTS = SLICE_NOUNS
PUNCTUATION = frozenset(",.;:!?")
NUMBER_NAMES = {value: word for word, value in NUMBER_WORDS.items()}
ARM_WORDS = frozenset({"arm", "arms", "hand", "hands", "robot", "robots", "gripper", "grippers"})
ARM_QUANTIFIERS = frozenset({"only", "just", "the", "a", "one", "single", "both", "two", "its", "their", "left", "right"})

# Object words that are not object names: spellings people use for the cooking locations.
ALIASES: dict[tuple[str, ...], str] = {
    ("chopping", "board"): "cutting_board",
    ("cutting", "board"): "cutting_board",
    ("knife", "block"): "knife_holder",
    ("knife", "stand"): "knife_holder",
}
# Category words beyond the knowledge's own: synonyms and the domain's types.
CATEGORY_SYNONYMS = {"veggie": "vegetable", "veg": "vegetable"}
TYPE_WORDS = {"food": "food", "ingredient": "food", "tool": "tool", "utensil": "tool"}

ITEM_TYPES = frozenset({"food", "tool", "item"})
# Words of descriptions that never act as modifiers ("the long vegetable" uses "long").
_STOP_WORDS = frozenset(
    {"is", "a", "an", "the", "of", "and", "with", "in", "on", "at", "to", "for", "where", "that", "it", "its",
     "one", "two", "from", "by", "which", "are", "be", "down", "put", "this", "other", "another", "so", "as",
     "or", "not", "there", "then", "than", "side", "away", "table", "robot", "arm", "arms", "each"}
)

#: the reader's own words, never description modifiers ("the back plate" is a side, not a description)
_GRAMMAR_WORDS = frozenset(
    set(VERBS) | DEFINITE | INDEFINITE | PRONOUNS | set(NUMBER_WORDS) | set(ORDINALS) | SLICE_NOUNS | set(POSITIONS)
    | SIDE_TAILS | FREE_WORDS
    | {word for phrase in _words.DEST_PREPS + _words.SOURCE_PREPS for word in phrase}
    | {word for phrase in _words.FILLERS | _words.GLUE for word in phrase}
)
_NOT_MODIFIERS = _STOP_WORDS | _GRAMMAR_WORDS


class InstructionError(InputError):
    """An instruction the reader cannot turn into a goal; the message says what and why."""

    def __init__(self, message: str, *, words: str | None = None, expected: tuple[str, ...] = ()) -> None:
        self.words = words
        self.expected = expected
        super().__init__(message)


# --------------------------------------------------------------------------------- tokens
def tokenize(text: str) -> list[str]:
    """Lower-case words (letters, digits, '_' and inner apostrophes) and sentence punctuation.

    The reader's own split (reading/tokens.py) without its aside marks: hyphens and other symbols
    separate words ("cutting-board" reads as "cutting board"); quotes and brackets are dropped, so
    "'plate2'" is plate2.
    """
    return [piece for piece in pieces(text) if piece not in (ASIDE_OPEN, ASIDE_CLOSE, DASH)]


def _plurals(word: str) -> set[str]:
    """English plural spellings worth accepting for a noun (tomato -> tomatoes, tomatos)."""
    forms = {word + "s"}
    if word.endswith(("s", "x", "ch", "sh", "o")):
        forms.add(word + "es")
    if word.endswith("y") and len(word) > 1 and word[-2] not in "aeiou":
        forms.add(word[:-1] + "ies")
    return forms


def _split_number(name: str) -> tuple[str, int | None]:
    """'plate2' -> ('plate', 2), 'bowl_3' -> ('bowl', 3), 'tray' -> ('tray', None)."""
    stem = name.rstrip("0123456789")
    if stem == name or not stem:
        return name, None
    return stem.rstrip("_"), int(name[len(stem):])


# --------------------------------------------------------------------------------- lexicon
@dataclass(frozen=True)
class _Entry:
    """What a word sequence names: one object, a family (plate, plate2), a category, or an absent object."""

    kind: str  # "object", "family", "category", "absent"
    names: tuple[str, ...]
    label: str  # for messages: the object, family base or category word
    plural: bool = False


@dataclass
class _Lexicon:
    entries: dict[tuple[str, ...], _Entry] = field(default_factory=dict)
    families: dict[str, list[str]] = field(default_factory=dict)  # base -> members, by number
    descriptions: dict[str, frozenset[str]] = field(default_factory=dict)  # object -> description words
    modifiers: frozenset[str] = frozenset()
    robots: frozenset[str] = frozenset()  # robot names of the problem and of the knowledge
    longest: int = 1

    def add(self, words: Iterable[str], entry: _Entry, *, override: bool = False) -> None:
        key = tuple(words)
        if override or key not in self.entries:
            self.entries[key] = entry
            self.longest = max(self.longest, len(key))

    def match(self, tokens: list[str], at: int) -> tuple[_Entry, int] | None:
        """The longest entry starting at `at`, with its length in tokens."""
        for length in range(min(self.longest, len(tokens) - at), 0, -1):
            entry = self.entries.get(tuple(tokens[at : at + length]))
            if entry is not None:
                return entry, length
        return None


def _name_forms(name: str) -> list[tuple[str, ...]]:
    """The word sequences that spell an object name: plate2, 'plate 2', 'plate two', 'plate number 2'."""
    lowered = name.lower()
    forms: list[tuple[str, ...]] = [(lowered,)]
    parts = tuple(part for part in lowered.split("_") if part)
    if len(parts) > 1:
        forms.append(parts)
    base, number = _split_number(lowered)
    if number is not None:
        base_parts = tuple(part for part in base.split("_") if part)
        forms.append(base_parts + (str(number),))
        forms.append(base_parts + ("number", str(number)))
        if number in NUMBER_NAMES:
            forms.append(base_parts + (NUMBER_NAMES[number],))
    return forms


def _category_of(name: str, knowledge: DomainKnowledge | None) -> str | None:
    if knowledge is None:
        return None
    entry = knowledge.objects.get(name) or knowledge.objects.get(_split_number(name)[0])
    return entry.category.lower() if entry and entry.category else None


def _description_words(name: str, knowledge: DomainKnowledge | None) -> frozenset[str]:
    if knowledge is None:
        return frozenset()
    entry = knowledge.objects.get(name) or knowledge.objects.get(_split_number(name)[0])
    if entry is None:
        return frozenset()
    own = set(_split_number(name)[0].split("_")) | {name}
    return frozenset(word for word in tokenize(entry.description) if word not in own and word not in PUNCTUATION)


_CACHE: "OrderedDict[tuple, tuple[DomainKnowledge | None, _Lexicon]]" = OrderedDict()
_CACHE_SIZE = 64


def _build_lexicon(objects: Mapping[str, str], knowledge: DomainKnowledge | None) -> _Lexicon:
    """The lexicon of a problem, built once per objects and knowledge (the last few are kept)."""
    key = (tuple(objects.items()), id(knowledge))
    cached = _CACHE.get(key)
    if cached is not None and cached[0] is knowledge:
        _CACHE.move_to_end(key)
        return cached[1]
    lexicon = _fresh_lexicon(objects, knowledge)
    _CACHE[key] = (knowledge, lexicon)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return lexicon


def _fresh_lexicon(objects: Mapping[str, str], knowledge: DomainKnowledge | None) -> _Lexicon:
    lexicon = _Lexicon()
    lexicon.robots = frozenset(name for name, kind in objects.items() if kind == "robot") | frozenset(
        entry.name for entry in (knowledge.objects.values() if knowledge else ()) if entry.type == "robot"
    )
    # Families: objects sharing a base name, numbered (the unnumbered one counts as number 1).
    for name in objects:
        base, _ = _split_number(name.lower())
        lexicon.families.setdefault(base, []).append(name)
    for members in lexicon.families.values():
        members.sort(key=lambda member: _split_number(member.lower())[1] or 1)
    # Objects that are absent from the problem but known to the domain: mentioning one is an error.
    absent: list[str] = []
    if knowledge is not None:
        absent.extend(name for name in knowledge.objects if name not in objects)
    for name in absent:
        for form in _name_forms(name):
            lexicon.add(form, _Entry("absent", (name,), name))
        for plural in _plurals(name.lower().split("_")[-1]):
            lexicon.add(tuple(name.lower().split("_")[:-1]) + (plural,), _Entry("absent", (name,), name))
    # Present objects and their families override anything absent.
    for name in objects:
        for form in _name_forms(name):
            lexicon.add(form, _Entry("object", (name,), name), override=True)
    for base, members in lexicon.families.items():
        base_parts = tuple(part for part in base.split("_") if part)
        if base not in objects:
            for form in {(base,), base_parts}:
                lexicon.add(form, _Entry("family", tuple(members), base), override=True)
        for plural in _plurals(base_parts[-1]):
            lexicon.add(base_parts[:-1] + (plural,), _Entry("family", tuple(members), base, True), override=True)
            if len(base_parts) > 1:
                lexicon.add((plural,), _Entry("family", tuple(members), base, True))
        if not any(objects[member] in ITEM_TYPES | {"location"} for member in members):
            continue
        numbered = {_split_number(member.lower())[1] or 1 for member in members}
        if base in objects:  # "plate 1" / "plate one" is the unnumbered plate
            lexicon.add(base_parts + ("1",), _Entry("object", (base,), base))
            lexicon.add(base_parts + ("one",), _Entry("object", (base,), base))
        for number in range(1, 10):  # "plate 3" when there is no plate3
            if number not in numbered:
                missing = f"{base}{number}"
                for form in _name_forms(missing):
                    lexicon.add(form, _Entry("absent", (missing,), missing))
    # The last word of a multi-word name alone ("the board", "the holder"), and known aliases.
    last_words: dict[str, list[str]] = {}
    for name in objects:
        parts = name.lower().split("_")
        if len(parts) > 1:
            last_words.setdefault(parts[-1], []).append(name)
    for word, names in last_words.items():
        if len(names) == 1:
            lexicon.add((word,), _Entry("object", (names[0],), names[0]))
    for words, target in ALIASES.items():
        if target in objects:
            lexicon.add(words, _Entry("object", (target,), target))
    # Categories from the knowledge ("fruit", "vegetables") and the domain's types ("food").
    categories: dict[str, list[str]] = {}
    for name in objects:
        category = _category_of(name, knowledge)
        if category:
            categories.setdefault(category, []).append(name)
    if knowledge is not None:
        for entry in knowledge.objects.values():
            if entry.category:
                categories.setdefault(entry.category.lower(), [])
    for synonym, category in CATEGORY_SYNONYMS.items():
        if category in categories:
            categories.setdefault(synonym, categories[category])
    for word, type_name in TYPE_WORDS.items():
        categories.setdefault(word, [name for name, kind in objects.items() if kind == type_name])
    for word, names in categories.items():
        label = CATEGORY_SYNONYMS.get(word, word)
        lexicon.add((word,), _Entry("category", tuple(names), label))
        for plural in _plurals(word):
            lexicon.add((plural,), _Entry("category", tuple(names), label, True))
    # Modifiers: words of the descriptions of present objects ("long", "orange", "deep").
    description_words: set[str] = set()
    for name in objects:
        described = _description_words(name, knowledge)
        lexicon.descriptions[name] = described
        description_words |= described
    lexicon.modifiers = frozenset(
        word for word in description_words if word.isalpha() and len(word) > 2 and word not in _NOT_MODIFIERS
    )
    return lexicon
