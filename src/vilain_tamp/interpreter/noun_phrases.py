"""Noun phrases of the instruction grammar, resolved against the problem's objects and the scene.

A mixin of the parser (`instructions._Parser`): determiners, pronouns and "the slices", heads with
modifiers, resolution of families/categories/descriptions ("the other plate", "an empty plate",
"the orange vegetable"), and the places of a clause (destination, source).
"""

from __future__ import annotations

from dataclasses import dataclass

from vilain_tamp.interpreter.lexicon import (
    DEFINITE, DEST_PREPS, FREE_WORDS, IGNORED_MODIFIERS, INDEFINITE, ITEM_TYPES, NUMBER_WORDS, ORDINALS,
    OTHER_WORDS, PRONOUNS, ROLE_FOOD, ROLE_ITEM, ROLE_LOCATION, SLICE_NOUNS, SLICED_WORDS, SOURCE_PREPS,
    InstructionError, _Entry, _split_number,
)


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

class _NounPhrases:
    """Noun phrases, resolution and places; the parser's state lives in `instructions._Parser`."""

    # -- noun phrases --------------------------------------------------------------------------
    def noun_list(self, role: str, sliced: bool = False) -> _Phrase:
        """One or more noun phrases joined by 'and' or commas; fails if there is none."""
        first = self.noun_phrase(role)
        if first is None:
            raise _Fail()
        phrases: list[_Phrase] = [first]
        while True:
            save = self.pos
            if not (self.accept(",", "and") or self.accept("and") or self.accept("as", "well", "as")
                    or self.accept(",")):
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
        self.accept("together")  # "serve them together in the bowl": several items, one place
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
