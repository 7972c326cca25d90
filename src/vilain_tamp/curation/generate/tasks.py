"""What each generated task asks, drawn into a `Draft`: the layout, the foods, the goal's targets, the traps.

* pick_and_place: one food to a target (plate, plate2, bowl, cutting board or tray);
* pick_obstacle_dual / _single: the same, but another food stands on the target (spec.py's
  `_obstacle`); the single-arm problems share the scenes and leave the arm to the labelling, which
  tries a_bot, then b_bot, as the benchmark's builder does;
* slice_food: one food to slice;
* slice_and_serve: one or two foods, each sliced and served to a target (plate, plate2 or bowl), or
  two served together into one bowl: a 26 cm serving bowl (spec.py's SERVING_BOWL), or, as a fit
  trap, the kitchen's 16 cm bowl, which has room for one serving only. Its occupied trap puts
  another food on the (first) target, a plate, toward its rim: serving needs no free target, so
  the slices must find room beside it, which they may or may not. (An occupied board would be
  cleared onto whichever location the task planner likes, a serving target as often as not, which
  says more about the planner than about the problem.)

A food is never sent where it is known not to fit (traps.fits) unless a fit trap asks for
it. A task or trap that needs more foods than drawn (an occupant, two servings) adds them."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from vilain_tamp.benchmark.catalogue import FOODS, LOCATION_SIZES
from vilain_tamp.benchmark.spec import SERVING_BOWL
from vilain_tamp.curation.generate.draft import Draft
from vilain_tamp.curation.generate.layout import draw_layout
from vilain_tamp.curation.generate.params import Params
from vilain_tamp.curation.generate.traps import (
    BOWL_OCCUPANTS,
    LONG_FOODS,
    OWNER,
    THIN_SLICES,
    WIDE_SLICES,
    block_transit,
    draw_traps,
    fits,
    layouts_for,
    occupant,
    park_over,
)

PLATES = ("plate", "plate2")
#: Slice and Serve traps built on a plate target
PLATE_TRAPS = {"arm-collision", "transit-obstacle", "occupied"}
#: chance that a Slice and Serve problem with room for two goal foods has two, and that two are served together
TWO_FOODS, TOGETHER = 0.4, 0.3


def _one(rng: np.random.Generator, options: Iterable[str]) -> str:
    options = list(options)
    return options[int(rng.integers(len(options)))]


def _count(rng: np.random.Generator, params: Params) -> int:
    low, high = params.foods
    return int(rng.integers(low, high + 1))


def _fill(rng: np.random.Generator, draft: Draft, pool: list[str], count: int) -> None:
    """Bystanders from the pool until the scene has `count` foods."""
    while len(draft.foods) < count:
        free = [f for f in pool if f not in draft.foods]
        if not free:
            return
        draft.foods.append(_one(rng, free))


def _reach(rng: np.random.Generator, draft: Draft, food: str, target: str | None, plate_ok: bool = True) -> str | None:
    """reach, on FAR: the target is a plate only one arm reaches, or (when the target is decided
    already, the food goes on no plate, for slicing, or by a coin toss) the food starts on one;
    returns the target."""
    if target is None and plate_ok and draft.task != "slice_food" and rng.random() < 0.5:
        target = _one(rng, PLATES)
        draft.trap("reach", f"target only {OWNER[target]} reaches (the {target})")
        return target
    start = _one(rng, [p for p in PLATES if p != target])
    draft.supports[food] = start
    draft.trap("reach", f"food only {OWNER[start]} can take (the {food} starts on the {start})")
    return target


def _notes(draft: Draft) -> None:
    if draft.task.startswith("slice"):
        draft.notes.insert(0, "knife out of a_bot's reach")
    if draft.task.startswith("slice") and any(FOODS[f][0] != "capsule" for f in draft.goal_foods):
        draft.notes.append("round food")


def pick(rng: np.random.Generator, task: str, params: Params) -> Draft | None:
    """pick_and_place and pick_obstacle_*: one food to a target (occupied for pick_obstacle)."""
    pool = params.food_pool()
    traps = draw_traps(rng, task, params)
    layout, locations = draw_layout(rng, layouts_for(traps))
    count = _count(rng, params)
    target: str | None = None
    if "fit" in traps:
        target = "bowl"
    elif "arm-collision" in traps or "transit-obstacle" in traps:
        target = _one(rng, PLATES)
    candidates = [f for f in pool if f in LONG_FOODS] if "fit" in traps else [
        f for f in pool if target is None or fits(f, target, sliced=False)]
    if not candidates:
        return None
    food = _one(rng, candidates)
    draft = Draft(task, layout, locations, [food], [food])
    occupied = task.startswith("pick_obstacle") or "occupied" in traps
    can_occupy_bowl = any(f in BOWL_OCCUPANTS and f != food for f in pool)
    if "reach" in traps:
        target = _reach(rng, draft, food, target, plate_ok=fits(food, "plate", sliced=False))
    if target is None:
        long_food = FOODS[food][0] == "capsule"  # it stands on no plate, so it cannot be brought to the tray
        options = ["plate", "plate2", "bowl", "cutting_board"] + ([] if occupied or long_food else ["tray"])
        options = [o for o in options if o != draft.supports.get(food) and fits(food, o, sliced=False)
                   and not (o == "bowl" and occupied and not can_occupy_bowl)]
        target = _one(rng, options)
    draft.targets[food] = target
    if "arm-collision" in traps and not park_over(draft, target):
        return None
    if "transit-obstacle" in traps:
        block_transit(rng, draft, target, food)
    if occupied:
        other = occupant(rng, draft, pool, target)
        if other is None:
            return None
        how = f"target location occupied (the {other} stands on the {target})"
        if "occupied" in traps:
            draft.trap("occupied", how)
        else:
            draft.notes.append(how)
    if "fit" in traps:
        draft.trap("fit", f"object too big for the target (the {food}, {FOODS[food][1][0]} m long, into the 16 cm bowl)")
    if task == "pick_obstacle_single":
        draft.notes.append("one arm only")
    _fill(rng, draft, pool, count)
    return draft


def slice_food(rng: np.random.Generator, task: str, params: Params) -> Draft | None:
    """slice_food: one food to slice, wherever it starts."""
    pool = params.food_pool()
    traps = draw_traps(rng, task, params)
    layout, locations = draw_layout(rng, layouts_for(traps))
    count = _count(rng, params)
    food = _one(rng, pool)
    draft = Draft(task, layout, locations, [food], [food], board_ok=() if "occupied" in traps else (food,))
    if "reach" in traps:
        _reach(rng, draft, food, None)
    if "occupied" in traps:
        other = occupant(rng, draft, pool, "cutting_board")
        if other is None:
            return None
        draft.trap("occupied", f"cutting board occupied (the {other} stands on it)")
    _notes(draft)
    _fill(rng, draft, pool, count)
    return draft


def slice_and_serve(rng: np.random.Generator, task: str, params: Params) -> Draft | None:
    """slice_and_serve: one or two foods sliced and served, each to its target or together into a bowl."""
    pool = params.food_pool()
    traps = draw_traps(rng, task, params)
    count = _count(rng, params)
    room_for_two = params.foods[1] >= 2 and len(pool) >= 2
    fit = None
    if "fit" in traps:
        fit = _one(rng, [v for v, ok in (("two servings", room_for_two), ("wide slices", bool(set(pool) & set(WIDE_SLICES))))
                         if ok])
    two = fit == "two servings" or (fit is None and room_for_two and rng.random() < TWO_FOODS)
    together = fit == "two servings" or (two and fit is None and not set(traps) & PLATE_TRAPS and rng.random() < TOGETHER)
    sizes = {"bowl": SERVING_BOWL} if together and fit is None else {}
    layout, locations = draw_layout(rng, layouts_for(traps), sizes.get("bowl", LOCATION_SIZES["bowl"])[0])
    first = _one(rng, [f for f in pool if f in WIDE_SLICES] if fit == "wide slices" else pool)
    # two servings side by side in the serving bowl: at most one of them wider than a thin food's
    seconds = [f for f in pool if f != first and not (sizes and first not in THIN_SLICES and f not in THIN_SLICES)]
    if two and not seconds:
        return None
    goal = [first] + ([_one(rng, seconds)] if two else [])
    draft = Draft(task, layout, locations, list(goal), list(goal), sizes=sizes, board_ok=(first,), together=together)
    target: str | None = None
    if together or fit == "wide slices":
        target = "bowl"
    elif set(traps) & PLATE_TRAPS:
        target = _one(rng, PLATES)
    if "reach" in traps:
        target = _reach(rng, draft, first, target)
    if together:
        draft.targets = {f: "bowl" for f in goal}
    else:
        taken = {draft.supports.get(first)}
        for i, food in enumerate(goal):
            if i == 0 and target is not None:
                draft.targets[food] = target
                continue
            options = [t for t in ("plate", "plate2", "bowl") if t not in taken and t not in draft.targets.values()
                       and fits(food, t, sliced=True)]
            if not options:
                return None
            draft.targets[food] = _one(rng, options)
    target = draft.targets[first]
    if "arm-collision" in traps and not park_over(draft, target):
        return None
    if "transit-obstacle" in traps:
        block_transit(rng, draft, target, first)
    if "occupied" in traps:  # the target, not the board: the planner would clear the board onto whichever target it likes
        other = occupant(rng, draft, pool, target)
        if other is None:
            return None
        draft.aside = (other,)  # toward the rim: whether the slices find room beside it is the planner's to say
        draft.trap("occupied", f"target location occupied (the {other} stands on the {target})")
    if fit == "two servings":
        draft.trap("fit", "container too small for both (two servings into the 16 cm bowl)")
    elif fit == "wide slices":
        draft.trap("fit", f"object too big for the target (the {first}'s slices into the 16 cm bowl)")
    _notes(draft)
    if two:
        draft.notes.insert(1, "two foods")
    if together:
        draft.notes.insert(2, "two servings in one container")
    _fill(rng, draft, pool, count)
    return draft


SAMPLERS = {"pick_and_place": pick, "pick_obstacle_dual": pick, "pick_obstacle_single": pick,
            "slice_food": slice_food, "slice_and_serve": slice_and_serve}
