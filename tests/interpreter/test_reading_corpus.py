"""The phrasing corpus read against every benchmark scene: each instruction to its expected goal.

The corpus (vilain_tamp.interpreter.rules.phrasing) composes template families with references to the
scene's objects (names, categories, ordinals, sides in the camera image, relations), politeness,
order words, coreference and ellipsis; the expected goal comes from the task's frames, not from
the reader. Every instruction must read to exactly that goal (and "one arm" to one robot).
"""

from __future__ import annotations

import functools
from collections import Counter

import pytest

from tests.interpreter.heldout_phrasings import HELD_OUT
from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.interpreter.rules.goal import InstructionError, parse_goal
from vilain_tamp.interpreter.rules.phrasing import Phrasing, Setting, Task, draw, phrasings
from vilain_tamp.symbolic import load_knowledge


@functools.cache
def _knowledge():
    return load_knowledge()


@functools.cache
def corpus() -> tuple[tuple[str, Setting, Phrasing], ...]:
    found = []
    for problem in list_problems():
        setting = Setting.of_scene(problem.scene(), _knowledge(), problem.robots)
        task = Task.of_goal(str(literal) for literal in problem.ground_truth().goal)
        found += [(problem.id, setting, phrasing) for phrasing in phrasings(task, setting)]
    return tuple(found)


def outcome(setting: Setting, phrasing: Phrasing) -> tuple[str, str]:
    try:
        parsed = parse_goal(phrasing.text, knowledge=_knowledge(), **setting.reading_inputs())
    except InstructionError as error:
        return "refused", str(error)
    got = tuple(sorted(str(literal) for literal in parsed.literals))
    if got != phrasing.goal:
        return "wrong", " ".join(got)
    if phrasing.task.one_arm and (parsed.robots is None or len(parsed.robots) != 1):
        return "wrong", f"robots {parsed.robots}"
    return "right", ""


def test_the_corpus_is_large_and_varied() -> None:
    texts = [phrasing.text for _, _, phrasing in corpus()]
    assert len(texts) >= 600 and len(set(texts)) >= 600
    families = {phrasing.family.split("/")[1] for _, _, phrasing in corpus()}
    kinds = Counter(phrasing.family.split("/")[0] for _, _, phrasing in corpus())
    assert set(kinds) == {"move", "obstacle", "keep", "one-arm", "slice", "serve", "serve2", "together"}
    assert len(families) >= 60
    lowered = [text.lower() for text in texts]
    for words in ("please", "could you", " then ", "after you have", "before you put", " it ", " them ", "the slices",
                  "on the right", "the left plate", "the other plate", "where it is", "make some room", "one arm"):
        assert any(words in text for text in lowered), words


def test_every_corpus_instruction_reads_to_its_goal() -> None:
    tally: Counter[str] = Counter()
    wrong = []
    for problem, setting, phrasing in corpus():
        result, detail = outcome(setting, phrasing)
        tally[result] += 1
        if result != "right":
            wrong.append(f"{result}: {problem} {phrasing.family} {phrasing.text!r}: {detail}")
    assert not wrong, f"{tally}: " + "\n".join(wrong[:20])


def test_the_held_out_families_are_not_in_the_corpus() -> None:
    """The held-out check measures phrasings the reader was not tuned on: none may be a corpus text."""
    held = {template.split("{")[0].strip().lower() for family in HELD_OUT.values() for template in family.values()}
    held.discard("")
    corpus_texts = {phrasing.text.lower() for _, _, phrasing in corpus()}
    heads = {text.split(" the ")[0] for text in corpus_texts}
    assert not [head for head in held if len(head) > 12 and head in heads]


@pytest.mark.parametrize("kind", ["move", "slice", "serve", "together"])
def test_draw_gives_different_families(kind: str) -> None:
    import numpy as np

    problem = next(p for p in list_problems()
                   if Task.of_goal(str(literal) for literal in p.ground_truth().goal).kind == kind)
    setting = Setting.of_scene(problem.scene(), _knowledge(), problem.robots)
    task = Task.of_goal(str(literal) for literal in problem.ground_truth().goal)
    drawn = draw(task, setting, np.random.default_rng(3))
    assert len({phrasing.family.split("/")[1] for phrasing in drawn}) == 3
    assert all(outcome(setting, phrasing)[0] == "right" for phrasing in drawn)
