"""Names of the bodies the model adds to a scene: a location's walls, a food's slices.

The scene reader reserves these suffixes, the model builder creates the bodies, and the
motion and TAMP layers look them up; one definition keeps the three in step.
"""

from __future__ import annotations


def wall_name(location: str) -> str:
    """Name of the body holding a location's walls or rim (trays, bowls, knife holders).

    A location is two bodies: the location's own body is its support surface (what an item
    placed there may touch), this one the walls around it, which nothing may touch.
    """
    return f"{location}_wall"


def slices_name(food: str) -> str:
    """Name of the pre-allocated body holding the slices of `food`."""
    return f"{food}_slices"
