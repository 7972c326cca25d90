"""Instructions with their expected goals, composed from template families, references and wrappers.

For a task and a scene, each family that fits (templates.py) is filled with references to the
objects (referring.py: names, categories, ordinals, sides, relations) and wrapped in politeness;
the expected goal comes from the task's frames (tasks.py), never from the reader. `phrasings`
gives every composition (the corpus the tests read); `draw` picks a few of different families
with a random generator (the instructions `dataset generate` writes). `extended` also phrases
the task's variants: keeping a spare item where it is, doing it with one arm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vilain_tamp.interpreter.rules.phrasing.referring import Reference, item_references, place_references, spoken
from vilain_tamp.interpreter.rules.phrasing.setting import Setting
from vilain_tamp.interpreter.rules.phrasing.tasks import Task
from vilain_tamp.interpreter.rules.phrasing.templates import ENDINGS, FAMILIES, WRAPPERS

__all__ = ["Phrasing", "phrasings", "draw"]


@dataclass(frozen=True)
class Phrasing:
    """One instruction, the family it came from ("move/put/please/side"), the task and its goal."""

    text: str
    family: str
    task: Task
    goal: tuple[str, ...]


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]


def _on(place: str) -> tuple[str, str]:
    return ("in", "into") if place.startswith("bowl") else ("on", "onto")


def _pick(references: list[Reference], variant: int) -> Reference:
    return references[variant % len(references)]


def _slots(task: Task, setting: Setting, variant: int) -> dict[str, str] | None:
    """The slot words of a task for one variant of its references (None if the task has no such slots)."""
    slots: dict[str, str] = {}
    pairs = list(task.moves) or list(task.serves)
    foods = [food for food, _ in task.serves] or list(task.slices) or [item for item, _ in task.moves]
    if not foods:
        return None
    first = foods[0]
    if len(foods) > 2 and task.kind == "together":
        head = ", ".join(_pick(item_references(food, setting), variant).text for food in foods[:-1])
        slots.update(food=head, food_word=", ".join(spoken(food) for food in foods[:-1]))
        foods = [foods[0], foods[-1]]
    else:
        reference = _pick(item_references(first, setting), variant)
        slots.update(food=reference.text, food_word=spoken(first))
    slots["item"] = slots["food"]
    if len(foods) > 1:
        slots.update(food2=_pick(item_references(foods[1], setting), variant + 1).text, food2_word=spoken(foods[1]))
    if pairs:
        item, place = pairs[0]
        slots["place"] = _pick(place_references(place, setting, item), variant).text
        slots["on"], slots["onto"] = _on(place)
        obstacle = next((name for name, at in setting.locations_of_items.items() if at == place and name != item), None)
        if obstacle is not None:
            slots["obstacle"] = f"the {spoken(obstacle)}"
            slots["an_obstacle"] = ("an " if spoken(obstacle)[0] in "aeiou" else "a ") + spoken(obstacle)
        if len(pairs) > 1 and pairs[1][1] != place:
            slots["place2"] = _pick(place_references(pairs[1][1], setting, pairs[1][0]), variant + 1).text
            slots["on2"] = _on(pairs[1][1])[0]
    if task.keeps:
        slots["spare"] = f"the {spoken(task.keeps[0])}"
    for name in ("item", "food", "place", "obstacle", "spare", "food_word", "food2_word"):
        if name in slots:
            slots[_capital(name)] = _capital(slots[name])
    return slots


def _kinds(task: Task, setting: Setting, extended: bool) -> list[tuple[str, Task]]:
    """The template kinds that fit a task, each with the task it phrases."""
    kind = task.kind
    kinds = [(kind, task)] if kind in FAMILIES else []
    if kind == "move":
        item, place = task.moves[0]
        occupied = any(at == place and name != item for name, at in setting.locations_of_items.items())
        if occupied:
            kinds.append(("obstacle", task))
        if extended:
            spare = next((name for name, at in setting.locations_of_items.items() if name != item and at != place), None)
            if spare is not None:
                kinds.append(("keep", task.with_keep(spare)))
            kinds.append(("one-arm", task.with_one_arm()))
    return kinds


def _compose(kind: str, family: str, index: int, task: Task, setting: Setting, variant: int) -> Phrasing | None:
    mode, template = FAMILIES[kind][family]
    slots = _slots(task, setting, variant + index * 3 if variant else 0)  # the first variant names things plainly
    if slots is None:
        return None
    try:
        body = _capital(template.format(**slots)) if mode == "sentence" else template.format(**slots)
    except KeyError:
        return None  # the family needs a slot this task has not got
    if mode == "request":
        name = list(WRAPPERS)[(index + variant) % len(WRAPPERS)]
        text = WRAPPERS[name].format(s=body, S=_capital(body))
    elif body.endswith("?"):
        name, text = "question", _capital(body)
    else:
        name = list(ENDINGS)[(index + variant) % len(ENDINGS)]
        text = ENDINGS[name].format(S=_capital(body))
    return Phrasing(text, f"{kind}/{family}/{name}", task, task.goal(setting))


def phrasings(task: Task, setting: Setting, *, extended: bool = True, variants: int = 2) -> list[Phrasing]:
    """Every composition of the task's families (`variants` reference choices each), without repeats."""
    found: dict[str, Phrasing] = {}
    for kind, phrased in _kinds(task, setting, extended):
        for index, family in enumerate(FAMILIES[kind]):
            for variant in range(variants):
                phrasing = _compose(kind, family, index, phrased, setting, variant)
                if phrasing is not None:
                    found.setdefault(phrasing.text, phrasing)
    return list(found.values())


def draw(task: Task, setting: Setting, rng: np.random.Generator, count: int = 3) -> list[Phrasing]:
    """`count` phrasings of the task itself (no keep or one-arm variant), of different families."""
    every = phrasings(task, setting, extended=False, variants=3)
    by_family: dict[str, list[Phrasing]] = {}
    for phrasing in every:
        by_family.setdefault(phrasing.family.split("/")[1], []).append(phrasing)
    families = sorted(by_family)
    if len(families) < count:
        raise ValueError(f"only {len(families)} families phrase a {task.kind} task")
    chosen = rng.choice(len(families), size=count, replace=False)
    return [by_family[families[i]][int(rng.integers(len(by_family[families[i]])))] for i in chosen]
