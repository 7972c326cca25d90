"""The reader's last check: in the compiled MuJoCo model nothing touches at the start that may not.

The arms at their home poses and every item at its pose must be free for the very collision
checker the planner uses (`CollisionChecker` with its default allowed pairs and tolerance), or the
planner would fail late, as "planning failed", on a scene that could never work. This is the one
check of the reader that needs MuJoCo: about 7 ms a scene (median over the benchmark's 58 scenes; the
rest of the reading takes 1 ms), after the one-time import of MuJoCo that planning and rendering pay
anyway. The prisms of `geometry` answer everything they can first, with clearer messages;
this sees what they cannot: an arm at home in a table or another arm, an item in a tray's wall.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

from vilain_tamp.world.scene.fields import FieldReader, join_path
from vilain_tamp.world.scene.types import Scene

if TYPE_CHECKING:  # the collision checker loads MuJoCo: imported only when the check runs
    from vilain_tamp.world.collision import CollisionPair

_SHOWN = 3  # contacts named in a message; the rest are counted


def check_initial_state(r: FieldReader, scene: Scene, robot_paths: Sequence[str]) -> None:
    """Fail at `robots[i].home` for a robot whose home pose touches anything, else at `items[i]` for
    an item touching what it does not stand on; a model MuJoCo will not compile fails too."""
    from vilain_tamp.world.collision import CollisionChecker
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.state import initial_state

    try:
        model = build_model(scene)
    except ValueError as error:  # MuJoCo's compiler: something the checks before should have refused
        raise r.fail("(model)", f"MuJoCo cannot compile the scene: {' '.join(str(error).split())}") from None
    pairs = CollisionChecker(model).collisions(initial_state(model))
    if not pairs:
        return
    for i, robot in enumerate(scene.robots):
        own = [p for p in pairs if robot.name in (model.owner(p.body_a), model.owner(p.body_b))]
        if own:
            which = "its home pose" if robot.home is not None else "the default home pose (robots.DEFAULT_HOME)"
            raise r.fail(join_path(robot_paths[i], "home"), f"expected a collision-free home pose for robot {robot.name!r}, "
                                                            f"but at {which} {_contacts(own)}; choose other joint angles or move things")
    item_paths = {item.name: join_path("items", i) for i, item in enumerate(scene.items)}
    for pair in pairs:
        for body in (pair.body_a, pair.body_b):
            name = model.owner(body)
            if name in item_paths:
                support = scene.item(name).on
                raise r.fail(item_paths[name], f"expected item {name!r} to touch only its support {support!r}, "
                                               f"but {_contacts([p for p in pairs if name in (p.body_a, p.body_b)])}")
    raise r.fail("(model)", f"expected nothing in contact at the start, but {_contacts(pairs)}")


def _contacts(pairs: Sequence[CollisionPair]) -> str:
    """The first contacts as `a touches b (d mm deep)`, the rest counted, for a one-line message."""
    said = ", ".join(f"{p.body_a} touches {p.body_b} ({p.penetration * 1000:.1f} mm deep)" for p in pairs[:_SHOWN])
    return said + (f" and {len(pairs) - _SHOWN} more pairs" if len(pairs) > _SHOWN else "")
