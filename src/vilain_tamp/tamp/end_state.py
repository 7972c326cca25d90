"""The goal judged in the world a verified solution ends in, not only in the symbolic state.

Fast Downward's plan reaches the goal symbolically; the dense replay (motion/validation.py)
checks that every motion is collision-free. This closes the remaining gap: `Served carrot bowl`
must mean that the carrot's slices lie in the bowl at the end, `At apple plate` that the apple
stands on the plate. A goal the end state contradicts is a `validation` failure (a bug in the
symbolic model or the motion level), never a success.
"""

from __future__ import annotations

from typing import Callable, Sequence

from vilain_tamp.contract.failures import Failure, FailureKind
from vilain_tamp.motion.arguments import where
from vilain_tamp.motion.placement import Verdict
from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.state import WorldState

__all__ = ["goal_violations"]


#: (state, location) -> the physics verdict on what stands there (motion/placement.py `judge_resting`)
Rests = Callable[[WorldState, str], "Verdict | None"]


def _holds(literal: Literal, state: WorldState, rests: Rests | None = None) -> tuple[bool, str] | None:
    """(holds, what the world shows) for a goal literal the geometry can judge, else None; with
    `rests`, an object must also come to rest on its location in physics."""
    atom = literal.atom
    predicate, args = atom.predicate.lower(), tuple(a.lower() for a in atom.args)
    if predicate == "served" and len(args) == 2:
        food, location = args
        slices = slices_name(food)
        shown = f"the {food}'s slices are " + (where(state, slices) if state.is_present(slices) else "nowhere (it is not sliced)")
        return _resting(state.is_present(slices) and state.support_of(slices) == location, shown, state, location, rests)
    if predicate == "at" and len(args) == 2:
        obj, location = args
        name = obj if state.is_present(obj) else slices_name(obj)
        if not state.is_present(name):
            return False, f"the {obj} is nowhere"
        return _resting(state.support_of(name) == location, f"the {obj} is {where(state, name)}", state, location, rests)
    if predicate == "issliced" and len(args) == 1:
        slices = slices_name(args[0])
        return state.is_present(slices), f"the {args[0]} is {'sliced' if state.is_present(slices) else 'whole'}"
    return None


def _resting(there: bool, shown: str, state: WorldState, location: str, rests: Rests | None) -> tuple[bool, str]:
    if not there or rests is None:
        return there, shown
    verdict = rests(state, location)
    if verdict is None or verdict.stable:
        return True, shown
    return False, f"{shown}, but in physics {verdict.comment}"


def goal_violations(goal: Sequence[Literal], end: WorldState, last_action: str = "",
                    rests: Rests | None = None) -> list[Failure]:
    """A `validation` failure for each goal literal the end state contradicts (negated literals
    are judged as the absence of what their atom says); `rests` judges in physics whether what
    stands on a goal's location stays there (the judgement the place poses were chosen by)."""
    out = []
    for literal in goal:
        judged = _holds(literal, end, rests)
        if judged is None:
            continue
        holds, shown = judged
        if holds == literal.positive:
            continue
        wanted = f"{'not ' if not literal.positive else ''}{literal.atom}"
        out.append(Failure(("plan", last_action or "end state"), FailureKind.VALIDATION,
                           f"the goal {wanted} does not hold in the world the solution ends in: {shown}",
                           objects=tuple(a.lower() for a in literal.atom.args), stage_type="EndState",
                           world_shows=shown, details={"goal": str(literal)}))
    return out
