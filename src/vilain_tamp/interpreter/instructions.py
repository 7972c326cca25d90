"""The goal grammar of the rules interpreter: an English instruction to PDDL goal literals.

The rules interpreter stands in for ViLaIn's goal estimator when no model is available, so it
must read the benchmark's instructions exactly and refuse the rest with a message a person can
act on. It is a small tokenizer plus a recursive-descent parser over a closed vocabulary: the
verbs of the cooking domain (put/move/..., slice/cut/chop, serve), the objects of the problem
(with spellings such as "cutting board", "plate 2", "second plate"), the categories and
descriptions of the domain knowledge ("the vegetables", "the orange vegetable") and pronouns
("it", "them", "the slices"). Nothing is evaluated and nothing is guessed silently: every choice
the grammar makes (which plate "another plate" is) becomes a note.

Grammar (words in quotes, [optional], {repeated})::

    instruction := {filler} clause {gap clause} {filler}
    gap         := one or more of , . ; and then also next finally please ... or an arm phrase
                   ("using only one arm", "with b_bot": a note; the task's robots decide)
    clause      := put | slice | serve
    put         := PUT-VERB [particle] items [source] [destination] {("and"|",") items destination}
    slice       := SLICE-VERB ["up"] (foods ["into" "slices"] [where] | "and" serve-rest)
    serve       := "serve" ["up"] foods destination {("and"|",") foods destination}
    items       := np {("," | "and" | ", and") np}
    np          := {determiner} (pronoun | "slices" ["of" np] | {modifier} head ["slices"])
    destination := ["over"] ("on" | "onto" | "in" | "into" | "to" | "on top of" | ...) np
    source      := ("from" | "off" | "out of") np          (checked against the scene, no goal)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping

from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.symbolic.logic import Atom, Literal

__all__ = ["GoalParse", "InstructionError", "parse_goal", "tokenize"]

# Predicate names of the cooking domain the goals use (its canonical spellings).
AT, SLICED, SERVED = "At", "isSliced", "Served"

PUT_VERBS = frozenset({"put", "place", "move", "bring", "transfer", "set", "carry", "drop", "relocate"})
PICK_VERBS = frozenset({"pick", "grab", "grasp", "take", "get", "fetch", "lift"})  # a put when a destination follows
SLICE_VERBS = frozenset({"slice", "cut", "chop", "dice", "halve"})
SERVE_VERBS = frozenset({"serve"})
ALL_VERBS = PUT_VERBS | PICK_VERBS | SLICE_VERBS | SERVE_VERBS

DEST_PREPS: tuple[tuple[str, ...], ...] = (
    ("on", "top", "of"), ("inside", "of"), ("on", "to"), ("in", "to"),
    ("onto",), ("into",), ("inside",), ("on",), ("in",), ("to",), ("at",),
)
PARTICLES: tuple[tuple[str, ...], ...] = (("back",), ("up",), ("down",), ("away",))
SOURCE_PREPS: tuple[tuple[str, ...], ...] = (("out", "of"), ("off", "of"), ("from",), ("off",))
SLICE_RESULTS = frozenset({"slices", "pieces", "chunks", "bits", "halves", "half", "rounds", "cubes"})
SLICE_SIZES = frozenset({"small", "thin", "thick", "even", "fine", "equal", "little"})
SLICE_NOUNS = frozenset({"slices", "pieces", "chunks", "bits"})

# Words around the actions that carry no goal: politeness, sequencing, thanks.
FILLERS: tuple[tuple[str, ...], ...] = tuple(
    sorted(
        {
            ("please",), ("kindly",), ("now",), ("then",), ("and",), ("also",), ("next",), ("finally",),
            ("first",), ("afterwards",), ("lastly",), ("ok",), ("okay",), ("hey",), ("robot",), ("robots",),
            ("thanks",), ("thank", "you"), ("for", "me"), ("after", "that"), ("and", "then"),
            ("could", "you"), ("can", "you"), ("would", "you"), ("will", "you"), ("you", "should"),
            ("i", "want", "you", "to"), ("i'd", "like", "you", "to"), ("i", "would", "like", "you", "to"),
            ("i", "need", "you", "to"), ("let's",), ("lets",), ("go", "ahead", "and"), ("try", "to"),
            ("help", "me"), ("your", "task", "is", "to"), ("the", "task", "is", "to"), ("first", "of", "all"),
            ("we", "need", "to"), ("i'd", "like", "to"), ("you", "need", "to"),
        },
        key=lambda words: -len(words),
    )
)
PUNCTUATION = frozenset(",.;:!?")

DEFINITE = frozenset({"the", "this", "that", "these", "those", "my", "your", "our"})
INDEFINITE = frozenset({"a", "an", "some", "any"})
PRONOUNS = frozenset({"it", "them", "they"})
NUMBER_WORDS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9}
NUMBER_NAMES = {value: word for word, value in NUMBER_WORDS.items()}
ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "1st": 1, "2nd": 2, "3rd": 3, "4th": 4}
OTHER_WORDS = frozenset({"other", "remaining"})
FREE_WORDS = frozenset({"empty", "free", "clear", "unoccupied", "vacant"})
SLICED_WORDS = frozenset({"sliced", "chopped", "diced"})
IGNORED_MODIFIERS = frozenset({"whole", "fresh"})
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

ROLE_ITEM, ROLE_FOOD, ROLE_LOCATION = "item", "food", "location"


class InstructionError(InputError):
    """An instruction the grammar cannot turn into a goal; the message says what and why."""

    def __init__(self, message: str, *, words: str | None = None, expected: tuple[str, ...] = ()) -> None:
        self.words = words
        self.expected = expected
        super().__init__(message)


@dataclass(frozen=True)
class GoalParse:
    """The goal literals of an instruction, the objects it mentions (first mention first), and notes."""

    literals: tuple[Literal, ...]
    mentions: tuple[str, ...]
    notes: tuple[str, ...]


# --------------------------------------------------------------------------------- tokens
def tokenize(text: str) -> list[str]:
    """Lower-case words (letters, digits, '_' and inner apostrophes) and sentence punctuation.

    Hyphens and other symbols separate words ("cutting-board" reads as "cutting board"); quotes
    and brackets are dropped, so "'plate2'" is plate2.
    """
    tokens: list[str] = []
    current: list[str] = []

    def flush() -> None:
        if current:
            word = "".join(current).strip("'")
            if word:
                tokens.append(word)
            current.clear()

    for char in text.replace("\u2019", "'").lower():
        if char.isalnum() or char in "_'":
            current.append(char)
        else:
            flush()
            if char in PUNCTUATION:
                tokens.append(char)
    flush()
    return tokens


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
    forms = [(lowered,)]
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


def _build_lexicon(objects: Mapping[str, str], knowledge: DomainKnowledge | None) -> _Lexicon:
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
    for name, kind in objects.items():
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
    grammar_words = set(ALL_VERBS) | DEFINITE | INDEFINITE | PRONOUNS | set(NUMBER_WORDS) | set(ORDINALS)
    grammar_words |= {word for prep in DEST_PREPS + SOURCE_PREPS for word in prep}
    grammar_words |= {word for filler in FILLERS for word in filler} | SLICE_NOUNS
    words: set[str] = set()
    for name in objects:
        described = _description_words(name, knowledge)
        lexicon.descriptions[name] = described
        words |= described
    lexicon.modifiers = frozenset(
        word for word in words if word.isalpha() and len(word) > 2 and word not in _STOP_WORDS | grammar_words
    )
    return lexicon


# --------------------------------------------------------------------------------- parser
@dataclass(frozen=True)
class _Phrase:
    """A resolved noun phrase: object names, which of them are meant sliced, and its words."""

    names: tuple[str, ...]
    sliced: frozenset[str]
    text: str
    notes: tuple[str, ...] = ()


@dataclass
class _Determiners:
    definite: bool = False
    indefinite: bool = False
    other: bool = False
    plural: bool = False
    count: int | None = None


class _Fail(Exception):
    """Internal: this branch of the grammar does not match here (the furthest failure is reported)."""


_EXPECT_ACTION = "an action (put, place, move, bring, transfer, set, slice, cut, chop or serve)"
_EXPECT_DEST = "where to put it ('on', 'onto', 'in', 'into' or 'to' and a location)"
_EXPECT_GAP = "'and', 'then' or a comma before the next action, or the end of the instruction"


class _Parser:
    def __init__(
        self,
        instruction: str,
        tokens: list[str],
        objects: Mapping[str, str],
        lexicon: _Lexicon,
        locations_of_items: Mapping[str, str],
    ) -> None:
        self.instruction = instruction
        self.tokens = tokens
        self.objects = dict(objects)
        self.lexicon = lexicon
        self.locations_of_items = dict(locations_of_items)
        self.pos = 0
        self.far_pos = -1
        self.far_expected: list[str] = []
        self.literals: list[Literal] = []
        self.mentions: list[str] = []
        self.notes: list[str] = []
        self.last_items: list[str] = []
        self.sliced: set[str] = set()
        self.last_sliced: list[str] = []
        self.clause_items: list[str] = []  # the items of the clause whose destination is being read

    # -- token helpers ------------------------------------------------------------------------
    def peek(self, offset: int = 0) -> str | None:
        at = self.pos + offset
        return self.tokens[at] if 0 <= at < len(self.tokens) else None

    def at_end(self) -> bool:
        return self.pos >= len(self.tokens)

    def accept(self, *words: str) -> bool:
        if tuple(self.tokens[self.pos : self.pos + len(words)]) == words:
            self.pos += len(words)
            return True
        return False

    def accept_any(self, options: Iterable[tuple[str, ...]]) -> tuple[str, ...] | None:
        for option in options:
            if self.accept(*option):
                return option
        return None

    def want(self, label: str, at: int | None = None) -> None:
        """Record what the grammar expected here; the furthest such place is reported on failure."""
        at = self.pos if at is None else at
        if at > self.far_pos:
            self.far_pos, self.far_expected = at, [label]
        elif at == self.far_pos and label not in self.far_expected:
            self.far_expected.append(label)

    def fail(self, label: str) -> None:
        self.want(label)
        raise _Fail()

    def text(self, start: int, end: int) -> str:
        return " ".join(self.tokens[start:end])

    # -- top level -----------------------------------------------------------------------------
    def parse(self) -> None:
        self.gap()
        self.clause()
        while True:
            gapped = self.gap()
            if self.at_end():
                return
            if not gapped:
                self.fail(_EXPECT_GAP)
            self.clause()

    def gap(self) -> bool:
        """Skip fillers and punctuation between (and around) actions; True if any were skipped."""
        start = self.pos
        while not self.at_end():
            if self.peek() in PUNCTUATION:
                self.pos += 1
            elif self.accept_any(FILLERS) is None and not self.arm_adjunct():
                break
        return self.pos > start

    def arm_adjunct(self) -> bool:
        """"using only one arm", "with b_bot": which arms to use, which the task's robots decide."""
        save = self.pos
        if self.accept_any((("using",), ("with",), ("by",))) is None:
            return False
        while self.peek() in ARM_QUANTIFIERS:
            self.pos += 1
        if self.peek() in ARM_WORDS or self.peek() in self.lexicon.robots:
            self.pos += 1
            self.accept("only")
            self.notes.append(
                f"'{self.text(save, self.pos)}' is about which arms to use; the task's allowed robots decide that, "
                "so it adds no goal"
            )
            return True
        self.pos = save
        return False

    def clause(self) -> None:
        word = self.peek()
        if word in SLICE_VERBS:
            self.slice_clause()
        elif word in SERVE_VERBS:
            self.pos += 1
            self.accept("up")
            self.serve_rest()
        elif word in PUT_VERBS or word in PICK_VERBS:
            self.put_clause()
        else:
            self.fail(_EXPECT_ACTION)

    # -- clauses -------------------------------------------------------------------------------
    def put_clause(self) -> None:
        start = self.pos
        verb = self.tokens[self.pos]
        self.pos += 1
        self.accept_any(PARTICLES)
        items = self.noun_list(ROLE_ITEM)
        self.accept_any(PARTICLES)
        self.source(items)
        destination = self.destination(items)
        if destination is None:
            if verb in PICK_VERBS:
                self.commit(items)
                self.last_items = list(items.names)
                self.notes.append(f"'{self.text(start, self.pos)}' says what to take but gives no goal by itself")
                return
            self.fail(_EXPECT_DEST)
        self.source(items)
        self.emit_put(items, destination)
        while self.continuation(self.emit_put, ROLE_ITEM):
            pass

    def slice_clause(self) -> None:
        self.pos += 1
        self.accept("up")
        if self.peek() == "and" and self.peek(1) in SERVE_VERBS:  # "slice and serve the carrot in the bowl"
            self.pos += 2
            self.accept("up")
            self.serve_rest()
            return
        foods = self.noun_list(ROLE_FOOD)
        self.accept("up")
        self.slice_result()
        self.slice_adjuncts()
        self.commit(foods)
        for name in foods.names:
            self.add(Literal(Atom(SLICED, (name,))))
            self.sliced.add(name)
        self.last_items = list(foods.names)
        self.last_sliced = list(foods.names)

    def serve_rest(self) -> None:
        foods = self.noun_list(ROLE_FOOD, sliced=True)
        self.slice_result()
        destination = self.destination(foods)
        if destination is None:
            self.fail(_EXPECT_DEST)
        self.emit_serve(foods, destination)
        while self.continuation(self.emit_serve, ROLE_FOOD, sliced=True):
            pass

    def continuation(self, emit: Callable[[_Phrase, _Phrase], None], role: str, sliced: bool = False) -> bool:
        """The elliptical rest of a clause: "... and the tomato in the bowl" (same verb)."""
        save = self.pos
        if not (self.accept(",", "and") or self.accept(",", "then") or self.accept("and") or self.accept(",")):
            return False
        self.accept("then")
        try:
            items = self.noun_list(role, sliced=sliced)
            destination = self.destination(items)
            if destination is None:
                raise _Fail()
        except _Fail:
            self.pos = save
            return False
        emit(items, destination)
        return True

    def slice_result(self) -> None:
        """"into (thin) slices/pieces": how to slice, not a goal."""
        save = self.pos
        if self.accept("into") or self.accept("in"):
            while self.peek() in SLICE_SIZES or self.peek() in NUMBER_WORDS:
                self.pos += 1
            if self.peek() in SLICE_RESULTS:
                self.pos += 1
                return
        self.pos = save

    def slice_adjuncts(self) -> None:
        """"on the cutting board", "with the knife": where and with what, which the domain fixes anyway."""
        while True:
            save = self.pos
            prep = self.accept_any((("on",), ("at",), ("with",), ("using",)))
            if prep is None:
                return
            try:
                role = ROLE_LOCATION if prep[0] in ("on", "at") else ROLE_ITEM
                phrase = self.noun_phrase(role)
            except _Fail:
                phrase = None
            if phrase is None:
                self.pos = save
                return
            self.commit(phrase)
            self.notes.append(
                f"'{prep[0]} {phrase.text}' says how to slice; the domain always slices on the workspace with "
                "the tool, so it adds no goal"
            )

    # -- goals ---------------------------------------------------------------------------------
    def add(self, literal: Literal) -> None:
        if literal not in self.literals:
            self.literals.append(literal)

    def commit(self, phrase: _Phrase) -> None:
        for name in phrase.names:
            if name not in self.mentions:
                self.mentions.append(name)
        self.notes.extend(note for note in phrase.notes if note not in self.notes)

    def emit_put(self, items: _Phrase, destination: _Phrase) -> None:
        self.commit(items)
        self.commit(destination)
        (location,) = destination.names
        for name in items.names:
            if name in items.sliced or name in self.sliced:
                self.serve_one(name, location)
            else:
                self.add(Literal(Atom(AT, (name, location))))
                if self.locations_of_items.get(name) == location:
                    self.notes.append(f"{name} is already at {location}; the goal (At {name} {location}) holds now")
        self.last_items = list(items.names)

    def emit_serve(self, foods: _Phrase, destination: _Phrase) -> None:
        self.commit(foods)
        self.commit(destination)
        (location,) = destination.names
        for name in foods.names:
            self.serve_one(name, location)
        self.last_items = list(foods.names)

    def serve_one(self, name: str, location: str) -> None:
        if self.objects.get(name) != "food":
            raise InstructionError(f"only foods can be served as slices, but {name} is a {self.objects.get(name)}")
        sliced = Literal(Atom(SLICED, (name,)))
        if sliced not in self.literals:
            self.notes.append(f"serving {name} needs its slices, so the goal also asks {sliced}")
            self.add(sliced)
            self.sliced.add(name)
        self.add(Literal(Atom(SERVED, (name, location))))

    # -- noun phrases --------------------------------------------------------------------------
    def noun_list(self, role: str, sliced: bool = False) -> _Phrase:
        """One or more noun phrases joined by 'and' or commas; fails if there is none."""
        first = self.noun_phrase(role)
        if first is None:
            raise _Fail()
        phrases: list[_Phrase] = [first]
        while True:
            save = self.pos
            if not (self.accept(",", "and") or self.accept("and") or self.accept(",")):
                break
            try:
                phrase = self.noun_phrase(role)
            except _Fail:
                phrase = None
            if phrase is None:
                self.pos = save
                break
            phrases.append(phrase)
        names: list[str] = []
        for phrase in phrases:
            names.extend(name for name in phrase.names if name not in names)
        marked = frozenset(names) if sliced else frozenset().union(*(phrase.sliced for phrase in phrases))
        notes = tuple(note for phrase in phrases for note in phrase.notes)
        return _Phrase(tuple(names), marked, " and ".join(phrase.text for phrase in phrases), notes)

    def determiners(self) -> _Determiners:
        found = _Determiners()
        while not self.at_end():
            word = self.peek()
            if word == "both":
                found.plural, found.count = True, 2
            elif word in ("all", "each", "every"):
                found.plural = True
            elif word in NUMBER_WORDS and word != "one":
                found.plural, found.count = True, NUMBER_WORDS[word]
            elif word == "another":
                found.indefinite = found.other = True
            elif word in DEFINITE:
                found.definite = True
            elif word in INDEFINITE:
                found.indefinite = True
            else:
                break
            self.pos += 1
            self.accept("of")
        return found

    def noun_phrase(self, role: str) -> _Phrase | None:
        """A noun phrase resolved to objects, or None (nothing consumed) when none starts here."""
        start = self.pos
        det = self.determiners()
        if self.peek() in PRONOUNS or (det.plural and self._no_head_here()):
            if self.peek() in PRONOUNS:
                self.pos += 1
            return self.antecedent(role, det, start)
        if self.peek() in SLICE_NOUNS:
            self.pos += 1
            if self.accept("of"):
                inner = self.noun_phrase(ROLE_FOOD)
                if inner is None:
                    self.want(self.expect_object(ROLE_FOOD))
                    raise _Fail()
                return _Phrase(inner.names, frozenset(inner.names), self.text(start, self.pos), inner.notes)
            if not self.last_sliced and not self.last_items:
                raise InstructionError(
                    f"'{self.text(start, self.pos)}' has nothing to refer to: say which food to slice first, "
                    "e.g. 'slice the cucumber and put the slices in the bowl'"
                )
            names = self.last_sliced or self.last_items
            return _Phrase(tuple(names), frozenset(names), self.text(start, self.pos))
        head_start = self.pos
        end = self.pos
        while end < len(self.tokens) and (
            self.tokens[end] in self.lexicon.modifiers
            or self.tokens[end] in ORDINALS
            or self.tokens[end] in OTHER_WORDS | FREE_WORDS | SLICED_WORDS | IGNORED_MODIFIERS
        ):
            end += 1
        # The head is the match reaching furthest right ("the orange vegetable" is a vegetable); of
        # two reaching equally far the longer wins ("the knife holder" is knife_holder, not a holder).
        best: tuple[int, int, _Entry, int] | None = None
        for at in range(head_start, min(end, len(self.tokens) - 1) + 1):
            matched = self.lexicon.match(self.tokens, at)
            if matched is not None and (best is None or at + matched[1] > best[0]):
                best = (at + matched[1], at, matched[0], matched[1])
        if best is None:
            self.want(self.expect_object(role), head_start)
            self.pos = start
            return None
        _, at, entry, length = best
        modifiers = self.tokens[head_start:at]
        self.pos = at + length
        sliced = any(word in SLICED_WORDS for word in modifiers)
        if self.peek() in SLICE_NOUNS:  # "the cucumber slices"
            self.pos += 1
            sliced = True
        phrase_text = self.text(start, self.pos)
        names, notes = self.resolve(entry, modifiers, det, role, phrase_text)
        return _Phrase(tuple(names), frozenset(names) if sliced else frozenset(), phrase_text, tuple(notes))

    def _no_head_here(self) -> bool:
        word = self.peek()
        return word is None or (self.lexicon.match(self.tokens, self.pos) is None and word not in self.lexicon.modifiers
                                and word not in SLICE_NOUNS)

    def antecedent(self, role: str, det: _Determiners, start: int) -> _Phrase:
        words = self.text(start, self.pos)
        if not self.last_items:
            raise InstructionError(
                f"'{words}' has nothing to refer to: name the object first, e.g. 'slice the cucumber and serve "
                "it in the bowl'"
            )
        names = list(self.last_items)
        if det.count is not None and len(names) != det.count:
            raise InstructionError(f"'{words}' refers to {len(names)} object(s) ({', '.join(names)}), not {det.count}")
        for name in names:
            self.check_role(name, role, words)
        notes = (f"'{words}' refers to {', '.join(names)}",)
        if words == "it" and len(names) > 1:
            notes = (f"'it' refers to the {len(names)} objects just mentioned ({', '.join(names)})",)
        return _Phrase(tuple(names), frozenset(), words, notes)

    def expect_object(self, role: str) -> str:
        fitting = [name for name in self.objects if self.fits(name, role)]
        what = {ROLE_ITEM: "an item", ROLE_FOOD: "a food", ROLE_LOCATION: "a location"}[role]
        return f"{what} of the scene ({', '.join(fitting) or 'none'})"

    # -- resolution ----------------------------------------------------------------------------
    def fits(self, name: str, role: str) -> bool:
        kind = self.objects.get(name)
        if role == ROLE_LOCATION:
            return kind == "location"
        if role == ROLE_FOOD:
            return kind == "food"
        return kind in ITEM_TYPES

    def check_role(self, name: str, role: str, words: str) -> None:
        if self.fits(name, role):
            return
        kind = self.objects.get(name)
        need = {
            ROLE_ITEM: "an item (a food or a tool) to move",
            ROLE_FOOD: "a food",
            ROLE_LOCATION: "a location to put things at",
        }[role]
        raise InstructionError(f"'{words}' is {name}, a {kind}, but the instruction needs {need} there")

    def scene_listing(self) -> str:
        groups: dict[str, list[str]] = {}
        for name, kind in self.objects.items():
            groups.setdefault("locations" if kind == "location" else "robots" if kind == "robot" else "items", []).append(name)
        return "; ".join(f"{group}: {', '.join(names)}" for group, names in groups.items() if group != "robots")

    def resolve(
        self, entry: _Entry, modifiers: list[str], det: _Determiners, role: str, words: str
    ) -> tuple[list[str], list[str]]:
        notes: list[str] = []
        if entry.kind == "absent":
            raise InstructionError(
                f"the instruction mentions '{words}' ({entry.names[0]}), which is not in the scene; "
                f"the scene has {self.scene_listing()}",
                words=words,
            )
        ordinal = next((ORDINALS[word] for word in modifiers if word in ORDINALS), None)
        other = det.other or any(word in OTHER_WORDS for word in modifiers)
        free = any(word in FREE_WORDS for word in modifiers)
        described = [word for word in modifiers if word in self.lexicon.modifiers and word not in ORDINALS]
        plural = entry.plural or det.plural
        if entry.kind == "object":
            name = entry.names[0]
            if not (ordinal or other or free):
                self.check_role(name, role, words)
                unmatched = [word for word in described if word not in self.lexicon.descriptions.get(name, ())]
                if unmatched:
                    notes.append(f"'{' '.join(unmatched)}' is not in the description of {name}; read '{words}' as {name}")
                return [name], notes
            base = _split_number(name.lower())[0]
            candidates = list(self.lexicon.families.get(base, [name]))
            label = base
        else:
            candidates = list(entry.names)
            label = entry.label
        fitting = [name for name in candidates if self.fits(name, role)]
        if not fitting:
            if candidates:
                self.check_role(candidates[0], role, words)
            raise InstructionError(
                f"'{words}': the scene has no {label}; the scene has {self.scene_listing()}", words=words
            )
        if ordinal is not None:
            numbered = [name for name in fitting if (_split_number(name.lower())[1] or 1) == ordinal]
            if not numbered:
                raise InstructionError(f"'{words}': there is no {label} number {ordinal}; the scene has {', '.join(fitting)}")
            fitting = numbered
        if other:
            excluded = [
                name
                for name in fitting
                if name in self.mentions or name in self.clause_locations() or name in self.clause_items
            ]
            remaining = [name for name in fitting if name not in excluded]
            if not remaining:
                raise InstructionError(
                    f"'{words}': there is no other {label} than {', '.join(excluded) or 'the ones mentioned'}"
                )
            if len(remaining) > 1 and role == ROLE_LOCATION:  # "the other plate": not the one in use
                occupied = set(self.locations_of_items.values())
                unused = [name for name in remaining if name not in occupied]
                if len(unused) == 1:
                    excluded += [name for name in remaining if name in occupied]
                    remaining = unused
            fitting = remaining
            words_shown = f"{words}' (not {', '.join(excluded)})" if excluded else f"{words}'"
        else:
            words_shown = f"{words}'"
        if free:
            occupied = set(self.locations_of_items.values())
            empty = [name for name in fitting if name not in occupied]
            if not empty:
                raise InstructionError(f"'{words}': every {label} is occupied ({', '.join(fitting)})")
            fitting = empty
        for word in described:
            matching = [name for name in fitting if word in self.lexicon.descriptions.get(name, ())]
            if not matching:
                raise InstructionError(
                    f"'{words}': no {label} of the scene is described as '{word}' (candidates: {', '.join(fitting)})"
                )
            fitting = matching
        if plural:
            if det.count is not None and len(fitting) != det.count:
                raise InstructionError(
                    f"'{words}' asks for {det.count} {label}s, but the scene has {len(fitting)}: {', '.join(fitting)}"
                )
            if entry.kind != "object":
                notes.append(f"'{words}' means {', '.join(fitting)}")
            return fitting, notes
        if len(fitting) == 1:
            if entry.kind != "object" or other or ordinal or free:
                notes.append(f"'{words_shown} means {fitting[0]}")
            return fitting, notes
        if det.indefinite:
            occupied = set(self.locations_of_items.values())
            chosen = next((name for name in fitting if name not in occupied), fitting[0])
            notes.append(f"'{words}' could be any of {', '.join(fitting)}; chose {chosen}")
            return [chosen], notes
        raise InstructionError(
            f"'{words}' is ambiguous: the scene has {len(fitting)} {label}s ({', '.join(fitting)}); name one of them",
            words=words,
        )

    def clause_locations(self) -> set[str]:
        return {self.locations_of_items[name] for name in self.clause_items if name in self.locations_of_items}

    # -- places --------------------------------------------------------------------------------
    def destination(self, items: _Phrase) -> _Phrase | None:
        """A preposition and one location; None (nothing consumed) when no preposition follows."""
        save = self.pos
        self.accept("over")
        if self.accept_any(DEST_PREPS) is None:
            self.want(_EXPECT_DEST)
            self.pos = save
            return None
        self.clause_items = list(items.names)
        try:
            phrase = self.noun_phrase(ROLE_LOCATION)
        finally:
            self.clause_items = []
        if phrase is None:
            raise _Fail()
        if len(phrase.names) != 1:
            raise InstructionError(f"'{phrase.text}' names {len(phrase.names)} locations; say which one to use")
        return phrase

    def source(self, items: _Phrase) -> None:
        """"from the tray": where the items are now; checked against the scene, adds no goal."""
        save = self.pos
        if self.accept_any(SOURCE_PREPS) is None:
            return
        phrase = self.noun_phrase(ROLE_LOCATION)
        if phrase is None:
            self.pos = save
            return
        self.commit(phrase)
        for name in items.names:
            where = self.locations_of_items.get(name)
            if where is not None and where not in phrase.names:
                self.notes.append(f"the instruction says {name} is at {phrase.text}, but the scene has it at {where}")

    # -- errors --------------------------------------------------------------------------------
    def syntax_error(self) -> InstructionError:
        at = max(self.far_pos, 0)
        expected = tuple(self.far_expected) or (_EXPECT_ACTION,)
        wanted = " or ".join(expected)
        if at >= len(self.tokens):
            tail = self.text(max(0, len(self.tokens) - 4), len(self.tokens))
            message = f"the instruction ends too early after '{tail}'; expected {wanted}"
            words = None
        else:
            end = at
            while end < len(self.tokens) and end - at < 4 and self.tokens[end] not in PUNCTUATION:
                end += 1
            words = self.text(at, max(end, at + 1))
            number = sum(1 for token in self.tokens[:at] if token not in PUNCTUATION) + 1
            message = f"did not understand '{words}' (word {number}); expected {wanted}"
        return InstructionError(f"cannot read the instruction '{self.instruction.strip()}': {message}", words=words,
                                expected=expected)


def parse_goal(
    instruction: str,
    objects: Mapping[str, str],
    knowledge: DomainKnowledge | None = None,
    scene_locations_of_items: Mapping[str, str] | None = None,
) -> GoalParse:
    """Read an instruction into goal literals over `objects` (name -> PDDL type).

    `knowledge` supplies the categories ("fruit") and descriptions used to resolve words that
    are not object names; `scene_locations_of_items` (item -> the location it stands on) resolves
    "the other plate" and "an empty plate". Raises `InstructionError` for anything it cannot read.
    """
    if not isinstance(instruction, str) or not instruction.strip():
        raise InstructionError("the instruction is empty; expected e.g. 'put the apple on the plate'")
    tokens = tokenize(instruction)
    if not any(token not in PUNCTUATION for token in tokens):
        raise InstructionError(
            f"the instruction '{instruction.strip()}' has no words; expected e.g. 'put the apple on the plate'"
        )
    parser = _Parser(instruction, tokens, objects, _build_lexicon(objects, knowledge), scene_locations_of_items or {})
    try:
        parser.parse()
    except _Fail:
        raise parser.syntax_error() from None
    if not parser.literals:
        raise InstructionError(
            f"the instruction '{instruction.strip()}' gives no goal: say where to put things ('put the apple on "
            "the plate'), what to slice ('slice the carrot') or where to serve it ('serve it in the bowl')"
        )
    return GoalParse(tuple(parser.literals), tuple(parser.mentions), tuple(parser.notes))
