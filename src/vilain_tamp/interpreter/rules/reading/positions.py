"""Which of several things a side names: "the plate on the right" as seen in the camera image.

Sides are read from the image places of the scene's objects (world/camera_view.py: left and right
across the image, front and back by the distance from the camera). A side picks the extreme
candidate only when it is clearly apart from the next one (SIDE_MARGIN of the image width, or
DEPTH_MARGIN metres); two plates side by side at nearly the same place are not told apart by
"left", and the reader says so rather than guess. One candidate must itself be on that side of
the image ("the plate on the left" when the only plate is in the middle is refused).
"""

from __future__ import annotations

from typing import Mapping, Sequence

from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.world.camera_view import ImagePlace

__all__ = ["SIDE_MARGIN", "DEPTH_MARGIN", "by_side", "side_of"]

SIDE_MARGIN = 0.06  # of the image width
DEPTH_MARGIN = 0.08  # m
_CENTRE = 0.5


def _key(side: str, place: ImagePlace) -> float:
    """Smaller is more on `side`."""
    return {"left": place.x, "right": -place.x, "front": place.depth, "back": -place.depth,
            "middle": abs(place.x - _CENTRE)}[side]


def _margin(side: str) -> float:
    return DEPTH_MARGIN if side in ("front", "back") else SIDE_MARGIN


def by_side(candidates: Sequence[str], side: str, places: Mapping[str, ImagePlace] | None, words: str) -> str:
    """The candidate `side` names, or InstructionError saying why none can be told."""
    if places is None or any(name not in places for name in candidates):
        raise InstructionError(f"'{words}': the reader was not given where things stand in the image, so it cannot "
                               f"tell which is on the {side}; name it instead ({', '.join(candidates)})", words=words)
    ranked = sorted(candidates, key=lambda name: _key(side, places[name]))
    if len(ranked) == 1:
        (only,) = ranked
        if side_of(places[only]) not in (side, None) and side in ("left", "right", "middle"):
            raise InstructionError(f"'{words}': the only candidate, {only}, is not on the {side} of the image",
                                   words=words)
        return only
    if side == "middle" and len(ranked) < 3:
        raise InstructionError(f"'{words}': with {len(ranked)} candidates ({', '.join(candidates)}) none is in the "
                               "middle; say left or right", words=words)
    first, second = ranked[0], ranked[1]
    if _key(side, places[second]) - _key(side, places[first]) < _margin(side):
        raise InstructionError(f"'{words}': {first} and {second} are about as far {side} in the image; name the one "
                               "you mean", words=words)
    return first


def side_of(place: ImagePlace) -> str | None:
    """"left", "right" or "middle" of the image, or None near the borders between them."""
    if place.x < _CENTRE - SIDE_MARGIN:
        return "left"
    if place.x > _CENTRE + SIDE_MARGIN:
        return "right"
    if abs(place.x - _CENTRE) < SIDE_MARGIN / 2:
        return "middle"
    return None
