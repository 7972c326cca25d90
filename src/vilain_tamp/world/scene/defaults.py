"""What a scene gets when its file leaves something out: the two arms, the table, the colours.

A scene file may omit robots, fixtures and colours; the reader fills them in from here, and
the example scenes and the benchmark builder use the same defaults, so one kitchen is meant.
"""

from __future__ import annotations

import math

from vilain_tamp.world.scene.types import Fixture, Pose, Robot

#: colour of a named food, else of its kind (location, fixture, tool or food kind)
DEFAULT_RGBA: dict[str, tuple[float, float, float, float]] = {
    # foods
    "cucumber": (0.16, 0.52, 0.14, 1.0),
    "carrot": (0.98, 0.50, 0.05, 1.0),
    "apple": (0.66, 0.04, 0.09, 1.0),
    "tomato": (1.00, 0.30, 0.10, 1.0),
    "lemon": (0.98, 0.90, 0.15, 1.0),
    "eggplant": (0.35, 0.12, 0.40, 1.0),
    "potato": (0.72, 0.56, 0.33, 1.0),
    "banana": (0.98, 0.85, 0.25, 1.0),
    # location kinds
    "tray": (0.12, 0.30, 0.65, 1.0),
    "board": (0.80, 0.62, 0.38, 1.0),
    "plate": (0.96, 0.96, 0.94, 1.0),
    "bowl": (0.98, 0.98, 1.00, 1.0),
    "holder": (0.42, 0.27, 0.15, 1.0),
    "region": (0.70, 0.85, 0.70, 1.0),
    # fixtures and tools
    "table": (0.62, 0.62, 0.60, 1.0),
    "box": (0.55, 0.45, 0.65, 1.0),
    "tool": (0.10, 0.10, 0.10, 1.0),
    "food": (0.60, 0.70, 0.20, 1.0),
}


def default_robots() -> tuple[Robot, ...]:
    """The two arms of DESIGN.md section 5, facing each other across the table."""
    return (
        Robot("a_bot", Pose((0.0, -0.527, 0.75), math.pi / 2)),
        Robot("b_bot", Pose((0.0, 0.525, 0.75), -math.pi / 2)),
    )


def default_table() -> Fixture:
    """The kitchen table: 1.2 x 0.9 m, top at z = 0.77, centred on the workspace origin."""
    return Fixture("table", "table", (1.2, 0.9, 0.77), Pose((0.0, 0.0, 0.385), 0.0), DEFAULT_RGBA["table"])
