"""The words of a generated problem: an instruction and two paraphrases, from varied templates.

Each task has several templates; a problem draws three different ones (in a drawn order), so its
instruction and paraphrases never repeat each other. Slice and Serve says one clause per food
("slice the carrot and serve it on the plate"), joined with "and", or, for several foods served
into one container, names them together ("slice the carrot and the cucumber and serve them in
the bowl"), as spec.py's `_serve` and `_serve_together` do.
"""

from __future__ import annotations

import numpy as np

from vilain_tamp.benchmark.spec import _on, _say

#: {f} the food, {o} "on"/"in", {t} the target as said
PICK_TEMPLATES = (
    "Put the {f} {o} the {t}.",
    "Move the {f} to the {t}.",
    "Please place the {f} {o}to the {t}.",
    "Could you put the {f} {o} the {t}?",
    "Place the {f} {o} the {t}.",
    "Pick up the {f} and put it {o} the {t}.",
    "Take the {f} and place it {o} the {t}.",
)
SLICE_TEMPLATES = (
    "Slice the {f}.",
    "Cut the {f} into slices.",
    "Please slice the {f}.",
    "Could you slice the {f}?",
    "Cut the {f}.",
    "Please cut the {f} into slices.",
)
#: (sentence, clause): {c} the clauses joined ({C} capitalised); each clause names {f}, {o}, {t}
SERVE_TEMPLATES = (
    ("{C}.", "slice the {f} and serve it {o} the {t}"),
    ("Please {c}.", "cut the {f} and put the slices {o} the {t}"),
    ("Could you {c}?", "slice the {f} and serve it {o} the {t}"),
    ("{C}.", "cut the {f} into slices and serve them {o} the {t}"),
    ("Please {c}.", "slice the {f} and put the slices {o} the {t}"),
    ("I would like you to {c}.", "slice the {f} and serve it {o} the {t}"),
    ("{C}, please.", "cut up the {f} and serve it {o} the {t}"),
)
#: {fs} the foods ("the carrot and the cucumber"), {all} "both" or "all of them", {w} "in the bowl"
TOGETHER_TEMPLATES = (
    "Slice {fs} and serve them {w}.",
    "Cut {fs} and put all the slices {w}.",
    "Could you slice {fs} and serve {all} {w}?",
    "Please slice {fs} and put the slices together {w}.",
    "Cut up {fs} and serve them together {w}.",
    "Slice {fs}, then serve {all} {w}.",
)


def _three(rng: np.random.Generator, count: int) -> list[int]:
    return [int(i) for i in rng.choice(count, size=3, replace=False)]


def pick_words(rng: np.random.Generator, food: str, target: str) -> tuple[str, ...]:
    """Put the food at the target: the instruction, then two paraphrases."""
    return tuple(PICK_TEMPLATES[i].format(f=food, o=_on(target), t=_say(target)) for i in _three(rng, len(PICK_TEMPLATES)))


def slice_words(rng: np.random.Generator, food: str) -> tuple[str, ...]:
    return tuple(SLICE_TEMPLATES[i].format(f=food) for i in _three(rng, len(SLICE_TEMPLATES)))


def _and(parts: list[str]) -> str:
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def serve_words(rng: np.random.Generator, pairs: list[tuple[str, str]]) -> tuple[str, ...]:
    """Slice each food and serve it at its target, one clause per food."""
    out = []
    for i in _three(rng, len(SERVE_TEMPLATES)):
        sentence, clause = SERVE_TEMPLATES[i]
        joined = ", and ".join(clause.format(f=f, o=_on(t), t=_say(t)) for f, t in pairs)
        out.append(sentence.format(c=joined, C=joined[0].upper() + joined[1:]))
    return tuple(out)


def together_words(rng: np.random.Generator, foods: list[str], target: str) -> tuple[str, ...]:
    """Slice several foods and serve them all into one container."""
    words = {"fs": _and([f"the {f}" for f in foods]), "all": "both" if len(foods) == 2 else "all of them",
             "w": f"{_on(target)} the {_say(target)}"}
    return tuple(TOGETHER_TEMPLATES[i].format(**words) for i in _three(rng, len(TOGETHER_TEMPLATES)))
