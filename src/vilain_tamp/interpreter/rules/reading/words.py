"""The reader's closed vocabulary: verbs by the frame they evoke, and the words around them.

An instruction's open words are the scene's objects (lexicon.py builds them per problem); every
other word must be one of these, or the reader refuses the instruction naming it. A verb is
listed once, by its lemma and frame; its forms (puts, putting, put, placed) are derived, so
"placing", "placed" and "place" all evoke a move. Phrases that carry no goal (politeness, "I'd
like", modals) are glue; words that order steps, state conditions or mark a kept or cleared place
are listed by role. Nothing here knows a scene.
"""

from __future__ import annotations

from dataclasses import dataclass

# frames a verb evokes
MOVE, PICK, SLICE, SERVE, HOLD, KEEP, CLEAR, EVICT = "move", "pick", "slice", "serve", "hold", "keep", "clear", "evict"
# verb forms
BASE, PARTICIPLE, GERUND = "base", "participle", "gerund"


@dataclass(frozen=True)
class Verb:
    """One word form of a verb: its lemma, the frame it evokes and the form."""

    lemma: str
    frame: str
    form: str

    @property
    def intransitive(self) -> bool:
        """The subject is what moves ("the apple goes on the plate")."""
        return self.lemma in INTRANSITIVE

    @property
    def causative(self) -> bool:
        """"get/have the apple sliced": the participle that follows is the action."""
        return self.lemma in ("get", "have")


def _inflect(lemma: str, irregular: tuple[str, ...] = ()) -> dict[str, str]:
    """word -> form for a regular English verb, plus irregular participles (the first given)."""
    if lemma.endswith(("s", "x", "ch", "sh", "o")):
        third = lemma + "es"
    elif lemma.endswith("y") and lemma[-2] not in "aeiou":
        third = lemma[:-1] + "ies"
    else:
        third = lemma + "s"
    double = lemma in _DOUBLING
    if lemma.endswith("e") and not lemma.endswith("ee"):
        gerund, past = lemma[:-1] + "ing", lemma + "d"
    elif lemma.endswith("y") and lemma[-2] not in "aeiou":
        gerund, past = lemma + "ing", lemma[:-1] + "ied"
    elif double:
        gerund, past = lemma + lemma[-1] + "ing", lemma + lemma[-1] + "ed"
    else:
        gerund, past = lemma + "ing", lemma + "ed"
    forms = {lemma: BASE, third: BASE, gerund: GERUND}
    for word in irregular or (past,):
        forms.setdefault(word, PARTICIPLE)
    return forms


_DOUBLING = frozenset({"put", "set", "cut", "drop", "pop", "chop", "grab", "get", "transfer", "stop", "sit", "slip"})
#: lemma -> (frame, irregular past forms)
_VERBS: dict[str, tuple[str, tuple[str, ...]]] = {
    # moving something somewhere (a destination makes the goal)
    **{lemma: (MOVE, ()) for lemma in (
        "place", "move", "transfer", "carry", "drop", "relocate", "return", "pop", "position", "shift",
        "deliver", "load", "transport", "stash", "arrange", "belong", "land", "rest", "stay", "remain",
        "park", "settle", "plonk", "plop")},
    "put": (MOVE, ("put",)), "set": (MOVE, ("set",)), "bring": (MOVE, ("brought",)),
    "stick": (MOVE, ("stuck",)), "lay": (MOVE, ("laid",)), "slide": (MOVE, ("slid",)),
    "send": (MOVE, ("sent",)), "stand": (MOVE, ("stood",)), "sit": (MOVE, ("sat",)),
    "go": (MOVE, ("gone", "went")), "leave": (MOVE, ("left",)), "keep": (MOVE, ("kept",)),
    "get": (MOVE, ("got", "gotten")), "have": (MOVE, ("had",)),
    # taking hold of something (a goal only with a destination)
    **{lemma: (PICK, ()) for lemma in ("pick", "grab", "grasp", "lift", "fetch", "collect")},
    "take": (PICK, ("taken", "took")),
    # slicing
    **{lemma: (SLICE, ()) for lemma in ("slice", "chop", "dice", "halve", "carve", "cube")},
    "cut": (SLICE, ("cut",)),
    # serving slices somewhere
    "serve": (SERVE, ()), "dish": (SERVE, ()),
    # a place that should end up holding something ("the bowl should hold the tomato")
    "hold": (HOLD, ("held",)), "contain": (HOLD, ()), "receive": (HOLD, ()),
    # emptying a place, and taking something out of the way
    "clear": (CLEAR, ()), "empty": (CLEAR, ()), "free": (CLEAR, ()), "vacate": (CLEAR, ()),
    "remove": (EVICT, ()),
    # what must not be disturbed (only after "do not", "without", "never")
    "touch": (KEEP, ()), "disturb": (KEEP, ()), "bother": (KEEP, ()),
}
INTRANSITIVE = frozenset({"go", "belong", "sit", "land", "stay", "remain", "rest", "stand"})
#: verbs that describe how things are when said in the present ("the plate holds the tomato")
STATE_VERBS = frozenset({"have", "hold", "contain", "sit", "stand", "rest"})
#: the glue of a plain statement ("the tomato is on the plate")
COPULAS = frozenset({"is", "are", "am", "was", "were"})


def _verb_forms() -> dict[str, Verb]:
    forms: dict[str, Verb] = {}
    for lemma, (frame, irregular) in _VERBS.items():
        for word, form in _inflect(lemma, irregular).items():
            forms.setdefault(word, Verb(lemma, frame, form))
    forms["has"] = Verb("have", MOVE, BASE)
    return forms


VERBS: dict[str, Verb] = _verb_forms()
#: verbs whose particle may follow the object ("pick the apple up", "cut the carrot up")
PARTICLES = frozenset({"up", "down", "back", "over", "out"})
#: verbs that evoke keeping when negated ("don't move the apple", "without touching it")
KEEPING_LEMMAS = frozenset({"move", "touch", "disturb", "bother", "shift", "take", "relocate", "remove"})

# -- words that carry no goal ---------------------------------------------------------------------
#: politeness, address, hedges: skipped anywhere
FILLERS: frozenset[tuple[str, ...]] = frozenset({
    ("please",), ("pls",), ("kindly",), ("thanks",), ("thank", "you"), ("cheers",), ("ok",), ("okay",), ("hey",),
    ("hi",), ("hello",), ("robot",), ("robots",), ("now",), ("just",), ("really",), ("also",), ("too",),
    ("as", "well"), ("still",), ("anyway",), ("already",), ("again",), ("quickly",), ("carefully",), ("gently",),
    ("right", "away"), ("right", "now"), ("real", "quick"), ("for", "me"), ("for", "us"), ("yes",), ("well",),
    ("alright",), ("all", "right"), ("go", "ahead", "and"), ("try", "to"), ("help", "me"), ("together",),
    ("when", "you", "get", "a", "chance"), ("when", "you", "can"), ("when", "you", "have", "a", "moment"),
    ("if", "you", "can"), ("if", "you", "could"), ("if", "possible"), ("if", "you", "do", "not", "mind"),
    ("if", "you", "would"), ("no", "rush"), ("at", "some", "point"), ("do", "me", "a", "favour", "and"),
    ("do", "me", "a", "favor", "and"), ("be", "so", "kind", "as", "to"), ("for", "now"), ("as", "well", "please"),
    ("the", "task", "is", "to"), ("your", "task", "is", "to"), ("your", "job", "is", "to"), ("time", "to"),
    ("it", "is", "time", "to"), ("up", "next"),
})
#: modals, wishes, copulas and their subjects: "I'd like", "could you", "should be", "make sure"
GLUE: frozenset[tuple[str, ...]] = frozenset({
    ("should",), ("must",), ("can",), ("could",), ("would",), ("will",), ("shall",), ("may",), ("might",),
    ("do",), ("does",), ("be",), ("is",), ("are",), ("am",), ("was",), ("were",), ("been",), ("being",),
    ("has", "to"), ("have", "to"), ("had", "to"), ("needs", "to"), ("need", "to"), ("ought", "to"), ("is", "to"),
    ("are", "to"), ("going", "to"), ("want",), ("wants",), ("like",), ("love",), ("need",), ("needs",),
    ("make", "sure"), ("make", "sure", "that"), ("ensure",), ("ensure", "that"), ("see", "that"),
    ("see", "to", "it", "that"), ("let",), ("let", "us"), ("lets",), ("i",), ("we",), ("you",), ("me",), ("us",),
    ("end", "up"), ("ends", "up"), ("ended", "up"), ("mind",), ("that", "is"), ("prefer",), ("wish",),
    ("finish",), ("finished",), ("done",), ("eventually",), ("in", "the", "end"), ("at", "the", "end"),
    ("are", "you", "able", "to"), ("able", "to"), ("expect",), ("expected", "to"), ("supposed", "to"),
})
#: words that order the steps: (phrase) -> how the next clause relates to the one before
ORDER: dict[tuple[str, ...], str] = {
    **{(word,): "then" for word in ("then", "next", "afterwards", "afterward", "later", "finally", "lastly",
                                   "subsequently", "thereafter")},
    ("after", "that"): "then", ("after", "this"): "then", ("and", "then"): "then", ("and", "after", "that"): "then",
    ("once", "done"): "then", ("when", "done"): "then", ("once", "that", "is", "done"): "then",
    ("when", "that", "is", "done"): "then", ("after", "which"): "then", ("following", "that"): "then",
    ("first",): "first", ("firstly",): "first", ("first", "of", "all"): "first", ("to", "start"): "first",
    ("to", "begin"): "first", ("to", "begin", "with"): "first", ("to", "start", "with"): "first",
    ("before", "that"): "earlier", ("but", "first"): "earlier",
}
#: words that open a clause happening before (after, once) or after (before) the clause they attach to
SUBORDINATORS: dict[tuple[str, ...], str] = {
    ("after",): "after", ("once",): "after", ("as", "soon", "as"): "after", ("when",): "after",
    ("as", "soon", "as", "you", "have"): "after", ("once", "you", "have"): "after", ("after", "you", "have"): "after",
    ("when", "you", "have"): "after", ("before",): "before", ("prior", "to"): "before",
}
#: "if needed": allowed where the planner decides anyway (clearing a place)
CONDITIONS: frozenset[tuple[str, ...]] = frozenset({
    ("if", "needed"), ("if", "necessary"), ("if", "need", "be"), ("if", "required"), ("as", "needed"),
    ("as", "necessary"), ("where", "needed"), ("if", "you", "need", "to"), ("if", "you", "have", "to"),
    ("if", "you", "must"), ("if", "it", "is", "in", "the", "way"), ("if", "something", "is", "in", "the", "way"),
    ("if", "anything", "is", "in", "the", "way"), ("if", "there", "is", "something", "there"),
    ("if", "something", "is", "there"), ("if", "anything", "is", "there"), ("if", "it", "is", "occupied"),
    ("if", "it", "is", "not", "empty"), ("if", "it", "is", "full"), ("if", "it", "is", "taken"),
    ("in", "case", "it", "is", "occupied"), ("if", "anything", "is", "on", "it"), ("if", "anything", "is", "in", "it"),
    ("if", "something", "is", "on", "it"), ("if", "something", "is", "in", "it"), ("if", "it", "is", "blocked"),
})
#: "leave it where it is": the item's current place
KEEP_HERE: frozenset[tuple[str, ...]] = frozenset({
    ("where", "it", "is"), ("where", "they", "are"), ("where", "it", "was"), ("where", "they", "were"),
    ("where", "it", "stands"), ("where", "it", "sits"), ("where", "it", "lies"), ("in", "place"),
    ("in", "its", "place"), ("in", "their", "place"), ("as", "it", "is"), ("as", "they", "are"), ("as", "is"),
    ("alone",), ("untouched",), ("unmoved",), ("in", "its", "spot"), ("where", "it", "belongs"),
})
#: "move the tomato out of the way": off its place, anywhere
AWAY: frozenset[tuple[str, ...]] = frozenset({
    ("out", "of", "the", "way"), ("aside",), ("to", "one", "side"), ("off", "to", "the", "side"),
    ("to", "the", "side"), ("out", "of", "its", "way"), ("away",),
})
#: "the tomato is in the way": what stands where something should go
IN_THE_WAY: frozenset[tuple[str, ...]] = frozenset({("in", "the", "way"), ("blocking", "it"), ("blocking",)})
#: "make room on the plate": a place to clear
ROOM_WORDS = frozenset({"room", "space", "way"})
#: adjectives of an empty place ("leave the plate empty")
FREE_WORDS = frozenset({"empty", "free", "clear", "unoccupied", "vacant"})
#: "there is a tomato on the plate"
EXISTENTIALS: frozenset[tuple[str, ...]] = frozenset({("there", "is"), ("there", "are"), ("there", "is", "a"),
                                                      ("there", "is", "already"), ("there", "are", "already")})

# -- places -----------------------------------------------------------------------------------
#: prepositions of a destination (longest first where they share a word)
DEST_PREPS: tuple[tuple[str, ...], ...] = (
    ("on", "top", "of"), ("inside", "of"), ("on", "to"), ("in", "to"), ("over", "to"), ("across", "to"),
    ("over", "onto"), ("over", "into"), ("down", "on"), ("down", "in"), ("down", "onto"), ("back", "on"),
    ("back", "in"), ("back", "into"), ("back", "onto"), ("back", "to"), ("up", "on"),
    ("onto",), ("into",), ("inside",), ("on",), ("in",), ("to",), ("at",), ("toward",), ("towards",),
)
#: prepositions of where an item is now (checked against the scene; no goal)
SOURCE_PREPS: tuple[tuple[str, ...], ...] = (("out", "of"), ("off", "of"), ("away", "from"), ("from",), ("off",))
#: "with the knife", "using the knife": an instrument (or, after a place, what is on it)
WITH_PREPS: tuple[tuple[str, ...], ...] = (("with",), ("using",))

# -- slicing ----------------------------------------------------------------------------------
#: what slicing makes: "into slices", "the cucumber pieces", "slices of carrot"
SLICE_NOUNS = frozenset({"slice", "slices", "piece", "pieces", "chunk", "chunks", "bit", "bits", "round", "rounds",
                         "wedge", "wedges", "cube", "cubes", "half", "halves", "segment", "segments"})
SLICE_SIZES = frozenset({"small", "thin", "thick", "even", "fine", "equal", "little", "big", "large", "bite",
                         "sized", "size", "nice", "neat", "regular", "uniform", "thinner", "smaller"})
#: adjectives of a sliced food ("the sliced carrot")
SLICED_WORDS = frozenset({"sliced", "chopped", "diced", "cut", "halved", "cubed", "carved"})

# -- noun phrases -----------------------------------------------------------------------------
DEFINITE = frozenset({"the", "this", "that", "these", "those", "my", "your", "our"})
INDEFINITE = frozenset({"a", "an", "some", "any"})
PRONOUNS = frozenset({"it", "them", "they", "both", "those", "these"})
NUMBER_WORDS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9}
ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "1st": 1, "2nd": 2, "3rd": 3, "4th": 4}
OTHER_WORDS = frozenset({"other", "remaining"})
IGNORED_MODIFIERS = frozenset({"whole", "fresh", "ripe", "lovely", "entire"})
#: where in the image: side -> words ("the left plate", "the plate on the right")
POSITIONS: dict[str, str] = {
    **{word: "left" for word in ("left", "leftmost", "lefthand")},
    **{word: "right" for word in ("right", "rightmost", "righthand")},
    **{word: "middle" for word in ("middle", "center", "centre", "central", "centermost", "centremost")},
    **{word: "front" for word in ("front", "nearest", "closest", "near", "nearer", "closer", "frontmost")},
    **{word: "back" for word in ("back", "far", "farther", "farthest", "further", "furthest", "rear", "backmost")},
}
#: words after a side that add nothing ("the left-hand plate", "on the right side", "the left one")
SIDE_TAILS = frozenset({"hand", "side", "most"})
