"""The words of a generated problem: an instruction and two paraphrases, from the phrasing corpus.

The goal is turned back into frames (`Task.of_goal`) and three phrasings of different template
families are drawn for it (vilain_tamp.interpreter.rules.phrasing), against the problem's layout: the
foods where they stand, the locations, the knife in its holder, so that sides in the camera
image ("the plate on the right"), categories ("the fruit") and relations ("the other plate") are
said only where they name the right object. Once the scene is built, `misread` reads each
wording back with the rules interpreter's reader: a generated instruction must read to its goal.
"""

from __future__ import annotations

import functools

import numpy as np

from vilain_tamp.benchmark.catalogue import FIXED_LOCATIONS, KNIFE
from vilain_tamp.interpreter.rules.goal import InstructionError, parse_goal
from vilain_tamp.interpreter.rules.phrasing import Setting, Task, draw
from vilain_tamp.symbolic.knowledge import DomainKnowledge, load_knowledge
from vilain_tamp.world.scene.types import Scene

__all__ = ["words_for", "misread"]

#: a food of a draft: name, the support it stands on, (x, y), yaw
Food = tuple[str, str, tuple[float, float], float]


@functools.cache
def _knowledge() -> DomainKnowledge:
    return load_knowledge()


def words_for(rng: np.random.Generator, goal: tuple[str, ...], locations: dict[str, tuple[float, float]],
              foods: tuple[Food, ...]) -> tuple[str, ...]:
    """The instruction and two paraphrases of `goal` in a layout (the draft's location centres and foods)."""
    items = {name: ("food", on, xy) for name, on, xy, _ in foods}
    items[KNIFE["name"]] = ("tool", KNIFE["on"], tuple(KNIFE["pose"]["xyz"][:2]))
    centres = {location["name"]: tuple(location["centre"]) for location in FIXED_LOCATIONS}
    centres.update(locations)
    setting = Setting.of_layout(centres, items, _knowledge())
    return tuple(phrasing.text for phrasing in draw(Task.of_goal(goal), setting, rng))


def misread(instructions: tuple[str, ...], scene: Scene, goal: tuple[str, ...]) -> str | None:
    """The first wording the reader does not read to `goal` in `scene`, and what it read; None if all do."""
    setting = Setting.of_scene(scene, _knowledge())
    wanted = sorted(goal)
    for text in instructions:
        try:
            parsed = parse_goal(text, knowledge=_knowledge(), **setting.reading_inputs())
        except InstructionError as error:
            return f"the reader refuses '{text}': {error}"
        got = sorted(str(literal) for literal in parsed.literals)
        if got != wanted:
            return f"the reader reads '{text}' as {' '.join(got)}, not {' '.join(wanted)}"
    return None
