"""The shape of one clause: its verbs, the groups of items and places, and the markers around them.

Reading a clause left to right, mentions and places collect into groups: items joined by "and"
or commas, then their places ("the apple and the pear on the plate"); a mention after a place
starts the next group when a connective comes between ("... on the plate and the tomato in the
bowl"), and is refused when none does ("... on the plate2 the tomato"). Groups before the first
verb are the clause's subject ("the carrot should go on the plate"). A second verb joined before
any object shares it ("slice and serve"); a participle after the object of "get"/"have" is the
action ("get the apple cut"); "sliced" after an object of another verb says the object is meant
sliced ("serve the apple, sliced, on the plate"). Words after "by" are the means, read as a
clause of their own. Nothing is resolved here: assembly.py decides roles and reads the mentions.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.interpreter.rules.reading.errors import (
    EXPECT_ACTION,
    EXPECT_BY,
    EXPECT_DEST,
    EXPECT_GAP,
    EXPECT_GERUND,
    EXPECT_MODAL,
    EXPECT_STATE,
    Unplaced,
)
from vilain_tamp.interpreter.rules.reading.mentions import Mention
from vilain_tamp.interpreter.rules.reading.references import ANY, FOOD, ITEM, LOCATION
from vilain_tamp.interpreter.rules.reading.units import (
    AND,
    AWAY_WORD,
    BUT,
    BY,
    CLEFT,
    COMMA,
    COND,
    DEST,
    EXIST,
    FILLER,
    FOR,
    FREE,
    GLUE_WORD,
    HERE,
    IN_WAY,
    MENTION,
    NOT,
    OR,
    PARTICLE,
    RESULT,
    SOURCE,
    UNKNOWN,
    VERB,
    WITH,
    Unit,
)
from vilain_tamp.interpreter.rules.reading.words import COPULAS, GERUND, MOVE, PARTICIPLE, SERVE, SLICE, STATE_VERBS

__all__ = ["Group", "Place", "Shape", "shape_of"]

_AMBIGUOUS_PARTICIPLES = frozenset({"cut", "put", "set"})  # base and participle look the same


@dataclass(frozen=True)
class Place:
    """A place of a group: "dest" (on, in, to ...) or "source" (from, off ...), and its mention."""

    kind: str
    mention: Mention
    prep: str


@dataclass
class Group:
    """Items joined by connectives, and the places that follow them."""

    items: list[Mention] = field(default_factory=list)
    places: list[Place] = field(default_factory=list)
    markers: list[Unit] = field(default_factory=list)

    @property
    def dests(self) -> list[Place]:
        return [place for place in self.places if place.kind == DEST]


@dataclass
class Shape:
    """One clause as read (see the module docstring); `subject` groups come before the first verb."""

    verbs: list[Unit] = field(default_factory=list)
    subject: list[Group] = field(default_factory=list)
    groups: list[Group] = field(default_factory=list)
    markers: list[Unit] = field(default_factory=list)
    withs: list[Mention] = field(default_factory=list)
    negations: list[Unit] = field(default_factory=list)
    negated_places: list[Place] = field(default_factory=list)
    free: Mention | None = None  # "leave the plate empty": the place to keep free
    means: list[Unit] | None = None  # "by putting the cucumber on the plate"
    declarative: bool = False  # glue before the verb ("should", "I'd like", "could the ...")
    glue: list[str] = field(default_factory=list)  # the glue before the verb, as written
    beneficiaries: list[Mention] = field(default_factory=list)  # "make room for the apple"
    secondary_sliced: bool = False  # "serve the apple, sliced, on the plate"
    negated: bool = False  # "do not move the apple"
    exist: bool = False  # "there is a tomato on the plate"
    cleft: bool = False  # "the plate is where the apple goes": the subject is the destination
    end: int = 0  # the token after the clause

    @property
    def main(self) -> Unit | None:
        return self.verbs[0] if self.verbs else None

    def main_of(self) -> Unit:
        """The main verb of a clause known to have one (its kind came from the verb, or "not" went with it)."""
        if not self.verbs:
            raise ValueError("the clause has no verb")
        return self.verbs[0]

    @property
    def statement(self) -> bool:
        """Says how things are, not how they should be: "the tomato is on the plate", "the plate holds
        the tomato" (a copula or a verb of state in the present, no modal or wish)."""
        if self.exist or self.cleft or any(marker.kind == IN_WAY for marker in self.markers):
            return False
        if any(word not in COPULAS for word in self.glue):
            return False
        main = self.main
        if main is None:
            return bool(self.glue)
        verb = main.verb_of()
        if verb.form == PARTICIPLE:
            return bool(self.glue)
        return verb.lemma in STATE_VERBS and main.text not in (verb.lemma,) and not self.glue

    def kinds(self) -> set[str]:
        return {marker.kind for marker in self.markers}

    def all_groups(self) -> list[Group]:
        return self.subject + self.groups


def _expected(shape: Shape, unit: Unit, previous: Unit | None) -> str:
    """What the reader expected where `unit` (UNKNOWN) stands ("object:<role>": an object of that role)."""
    if unit.value == "object":
        if previous is not None and previous.kind in (DEST, SOURCE):
            role = LOCATION
        elif shape.main is not None:
            role = FOOD if shape.main.verb_of().frame in (SLICE, SERVE) else ITEM
        else:
            role = ANY
        return "object:" + role
    if shape.free is not None:
        return EXPECT_BY
    if previous is not None and previous.kind in (AND, BUT):
        return EXPECT_ACTION  # "... and juggle it"
    if shape.main is None:
        if not shape.subject and not shape.groups:
            return EXPECT_ACTION
        return EXPECT_STATE if shape.declarative else EXPECT_MODAL
    if shape.groups and not shape.groups[-1].dests and shape.main.verb_of().frame == MOVE:
        return EXPECT_DEST
    return EXPECT_GAP


def shape_of(units: list[Unit], end: int) -> Shape:
    """The shape of a clause's units (`end`: the token after them, for errors at the clause's end)."""
    shape = Shape(end=end)
    joined = False  # a connective since the last mention or place
    previous: Unit | None = None
    at = 0
    while at < len(units):
        unit = units[at]
        kind = unit.kind
        if kind == FILLER:
            pass
        elif kind == PARTICLE:
            if not shape.verbs or previous is None or previous.kind not in (VERB, MENTION):
                raise Unplaced(unit.start, EXPECT_GAP)  # "... and back": a direction with no verb to go with
        elif kind == GLUE_WORD:
            if not shape.verbs:
                shape.declarative = True
                shape.glue.append(unit.text)
        elif kind in (AND, COMMA, BUT):
            joined = True
            previous = unit
            at += 1
            continue
        elif kind == NOT:
            shape.negations.append(unit)
        elif kind == EXIST:
            shape.exist = True
        elif kind == CLEFT:
            shape.cleft = True
            shape.subject, shape.groups = shape.groups, []
        elif kind == VERB:
            _verb(shape, unit, joined, previous)
            joined = False
        elif kind == MENTION:
            _mention(shape, unit, joined)
            joined = False
        elif kind in (DEST, SOURCE, WITH, FOR):
            following = units[at + 1] if at + 1 < len(units) else None
            if following is None or following.kind != MENTION:
                where = following.start if following is not None else end
                if following is not None and following.kind == UNKNOWN:
                    raise Unplaced(where, _expected(shape, following, unit))
                raise Unplaced(where, "object:location" if kind in (DEST, SOURCE) else "object:any")
            at += 1
            if kind == FOR:
                shape.beneficiaries.append(following.mention_of())
            elif kind == WITH:
                if shape.free is not None:
                    raise Unplaced(unit.start, EXPECT_BY)
                shape.withs.append(following.mention_of())
            else:
                place = Place(kind, following.mention_of(), unit.text)
                if shape.negations and shape.negations[-1].end == unit.start:
                    shape.negated_places.append(place)
                else:
                    _place(shape, place)
            joined = False
            previous = following
            at += 1
            continue
        elif kind == BY:
            rest = units[at + 1:]
            if not rest or rest[0].kind != VERB or rest[0].verb_of().form != GERUND:
                raise Unplaced(rest[0].start if rest else end, EXPECT_GERUND)
            shape.means = rest
            break
        elif kind == FREE:
            last = _last_mention(shape)
            if last is None or previous is None or previous.kind not in (MENTION, GLUE_WORD):
                raise Unplaced(unit.start, EXPECT_ACTION if shape.main is None else EXPECT_GAP)
            shape.free = last
        elif kind in (HERE, AWAY_WORD, IN_WAY, COND, RESULT):
            shape.markers.append(unit)
            target = (shape.groups or shape.subject)
            if target and kind != COND and kind != RESULT:
                target[-1].markers.append(unit)
        elif kind == OR:
            raise InstructionError(f"'{unit.text}' leaves a choice the reader will not make for you: say which one you "
                                   "mean", words=unit.text)
        elif kind == UNKNOWN:
            raise Unplaced(unit.start, _expected(shape, unit, previous))
        else:
            raise Unplaced(unit.start, EXPECT_GAP)
        previous = unit
        at += 1
    return shape


def _last_mention(shape: Shape) -> Mention | None:
    for group in reversed(shape.all_groups()):
        if group.places:
            return group.places[-1].mention
        if group.items:
            return group.items[-1]
    return None


def _verb(shape: Shape, unit: Unit, joined: bool, previous: Unit | None) -> None:
    verb = unit.verb_of()
    if not shape.verbs:
        shape.verbs.append(unit)
        shape.negated = bool(shape.negations) and shape.negations[-1].end <= unit.start
        if not shape.cleft:  # after "is where", the subject is already the place
            shape.subject, shape.groups = shape.groups, []
        return
    main = shape.verbs[-1].verb_of()
    objects = any(group.items for group in shape.groups)
    if main.causative and objects and not any(group.places for group in shape.groups) and (
            verb.form == PARTICIPLE or unit.text in _AMBIGUOUS_PARTICIPLES):
        shape.verbs = [unit]  # "get the apple cut": the apple is what is cut
        shape.subject, shape.groups = shape.subject + shape.groups, []
        return
    if verb.frame == SLICE and (verb.form == PARTICIPLE or unit.text in _AMBIGUOUS_PARTICIPLES) and (
            objects or shape.subject):
        shape.secondary_sliced = True  # "serve the apple, sliced, on the plate"
        return
    if joined and not objects and not any(group.places for group in shape.groups):
        shape.verbs.append(unit)  # "slice and serve the cucumber"
        return
    raise Unplaced(unit.start, EXPECT_GAP)


def _mention(shape: Shape, unit: Unit, joined: bool) -> None:
    mention = unit.mention_of()
    if mention.pronoun == "there" and ((shape.groups and shape.groups[-1].items) or (
            not shape.groups and shape.subject and shape.main is not None)):
        _place(shape, Place(DEST, mention, ""))  # "put the apple there"
        return
    groups = shape.groups
    if not groups:
        groups.append(Group([mention]))
        return
    last = groups[-1]
    if last.places:
        if not joined and last.items:
            raise Unplaced(unit.start, EXPECT_GAP)
        if last.items:
            groups.append(Group([mention]))
        else:
            last.items.append(mention)  # "on the plate, put the apple": the place came first
        return
    if last.items and not joined:
        raise Unplaced(unit.start, EXPECT_GAP)
    last.items.append(mention)


def _place(shape: Shape, place: Place) -> None:
    if not shape.groups and shape.subject and shape.subject[-1].items and shape.main is not None \
            and shape.main.verb_of().intransitive:
        shape.subject[-1].places.append(place)  # "the carrot goes on the plate"
        return
    if not shape.groups:
        shape.groups.append(Group())
    shape.groups[-1].places.append(place)

