"""The traps a generated problem may be built with, mirroring spec.py's hand-built ones.

* reach: the FAR layout, with the target or the food's start on a plate only one arm reaches;
* arm-collision: the other arm parked with its gripper 18 cm above the target plate (as
  B_BOT_OVER_PLATE2; the pose is the closed-form IK's first branch nearest the usual home, which
  for b_bot over NEAR's plate2 is B_BOT_OVER_PLATE2 itself), so the arm that goes there runs into it;
* transit-obstacle: a row of tall boxes between the tray and the plates (pick_and_place 12), or,
  for the pick tasks, a partition with a gripper-narrow gap between one arm and the tray (13);
* fit: a food too long for the 16 cm bowl put into it, or (Slice and Serve) slices too wide for
  its floor, or two servings into it;
* occupied: the target holds another food (spec.py's `_obstacle`); for Slice Food the cutting
  board does.

A problem draws none, one or two of the enabled traps that apply to its task and go together.
Whether a trap bites is for the labelling to find out (label.py).
"""

from __future__ import annotations

import math

import numpy as np

from vilain_tamp.benchmark.catalogue import FOODS, ROBOTS
from vilain_tamp.curation.generate.draft import Draft
from vilain_tamp.curation.generate.params import TRAPS, Params

APPLICABLE = {
    "pick_and_place": TRAPS,
    "pick_obstacle_dual": ("reach", "arm-collision", "transit-obstacle", "fit"),  # the target is occupied anyway
    "pick_obstacle_single": ("reach", "transit-obstacle", "fit"),
    "slice_food": ("reach", "occupied"),
    "slice_and_serve": TRAPS,
}
#: pairs that ask different things of the layout or of the target
CONFLICTS = frozenset(frozenset(pair) for pair in (
    ("reach", "arm-collision"), ("reach", "transit-obstacle"), ("arm-collision", "transit-obstacle"),
    ("arm-collision", "fit"), ("transit-obstacle", "fit")))
#: how many traps a problem draws, with these odds
HOW_MANY = (0.3, 0.5, 0.2)
#: foods longer than the 16 cm bowl's usable 14.4 cm: placing them there fails its fit check
LONG_FOODS = ("banana", "carrot", "cucumber")
#: foods whose slices the 16 cm bowl's floor has no room for (measured: serving them there fails the fit check)
WIDE_SLICES = ("apple", "orange", "tomato")
#: foods whose slices are thin discs (3.4 to 4.5 cm): two servings, one of them of these, share the serving bowl
THIN_SLICES = ("banana", "carrot", "cucumber")
#: where a food is known not to fit, whole or sliced, unless a fit trap asks for it (the eggplant fits the
#: 16 cm bowl neither way, and no arm reaches it there; the 21 cm cucumber is longer than a plate's 20 cm)
MISFITS = {("bowl", False): LONG_FOODS + ("eggplant",), ("bowl", True): WIDE_SLICES + ("eggplant",),
           ("plate", False): ("cucumber",), ("plate2", False): ("cucumber",)}
#: foods small enough to stand in the middle of a bowl's floor (an occupant there)
BOWL_OCCUPANTS = tuple(sorted(name for name, (shape, _) in FOODS.items() if shape != "capsule"))
#: m: world z of a parked gripper's TCP (18.5 cm above a plate, as B_BOT_OVER_PLATE2)
PARK_Z = 0.97
#: the box row of pick_and_place 12: 5 x 50 x 55 cm between the tray and the plates
BOX_ROW = ("box_row", (0.05, 0.5, 0.55), (0.30, 0.0))
#: the partition of pick_and_place 13, a 1 m wall with a 12 cm gap, on a_bot's side (y < 0) or b_bot's
PARTITION = (("wall_l", (0.5, 0.04, 1.0), (-0.19, 0.22)), ("wall_r", (0.12, 0.04, 1.0), (0.24, 0.22)))
#: whose side of the table a plate is on in FAR (plate only a_bot reaches, plate2 only b_bot)
OWNER = {"plate": "a_bot", "plate2": "b_bot"}
OTHER = {"a_bot": "b_bot", "b_bot": "a_bot"}


def fits(food: str, target: str, sliced: bool) -> bool:
    """Not known to be too big for `target` (whole, or as its slices)."""
    return food not in MISFITS.get((target, sliced), ())


def possible_traps(task: str, params: Params) -> tuple[str, ...]:
    """The enabled traps that apply to `task` and that the allowed foods can build."""
    pool = params.food_pool()
    serving = task == "slice_and_serve"
    can = {
        "fit": bool(set(pool) & set(WIDE_SLICES if serving else LONG_FOODS))
        or (serving and params.foods[1] >= 2 and len(pool) >= 2),
        "occupied": len(pool) >= 2,
    }
    return tuple(t for t in TRAPS if t in params.traps and t in APPLICABLE[task] and can.get(t, True))


def draw_traps(rng: np.random.Generator, task: str, params: Params) -> tuple[str, ...]:
    """None, one or two of the possible traps (HOW_MANY), never two that conflict; in TRAPS order."""
    options = possible_traps(task, params)
    if not options:
        return ()
    chosen: list[str] = []
    for _ in range(int(rng.choice(len(HOW_MANY), p=np.array(HOW_MANY)))):
        free = [t for t in options if t not in chosen and all(frozenset((t, c)) not in CONFLICTS for c in chosen)]
        if not free:
            break
        chosen.append(free[int(rng.integers(len(free)))])
    return tuple(t for t in TRAPS if t in chosen)


def layouts_for(traps: tuple[str, ...]) -> tuple[str, ...]:
    """The layouts a problem with these traps may take."""
    if "reach" in traps:
        return ("far",)
    if "transit-obstacle" in traps:
        return ("near",)  # the row stands 5 mm into NEAR's plates; a sampled plate may stand in it
    if "arm-collision" in traps:
        return ("near", "sampled")  # in FAR the other arm could not reach the target anyway
    return ("near", "far", "sampled")


def parked_pose(robot: str, xy: tuple[float, float]) -> tuple[float, ...] | None:
    """Joints putting `robot`'s TCP at PARK_Z above `xy`, pointing down: the closed-form IK's
    solution nearest the usual home (None if there is none)."""
    from vilain_tamp.world.kinematics import UR5eKinematics
    from vilain_tamp.world.pose import from_xyz_yaw, rot_x
    from vilain_tamp.world.robots import DEFAULT_HOME, TCP_OFFSET

    base = next(r["base"] for r in ROBOTS if r["name"] == robot)
    kin = UR5eKinematics(from_xyz_yaw(base["xyz"], base["yaw"]), TCP_OFFSET)
    solutions = kin.ik(from_xyz_yaw((xy[0], xy[1], PARK_Z), 0.0) @ rot_x(math.pi), q_ref=DEFAULT_HOME)
    return tuple(round(float(q), 4) for q in solutions[0]) if solutions else None


def park_over(draft: Draft, target: str) -> bool:
    """arm-collision: the arm on the target's side waits above it; False if it has no such pose."""
    robot = OWNER[target]
    pose = parked_pose(robot, draft.locations[target])
    if pose is None:
        return False
    draft.homes[robot] = pose
    draft.trap("arm-collision", f"other arm parked over the target ({robot} above the {target})")
    return True


def block_transit(rng: np.random.Generator, draft: Draft, target: str, food: str) -> None:
    """transit-obstacle: the box row (the plates' arm-side approach blocked for the far arm), or for the
    pick tasks sometimes the partition between one arm and the tray (the food then starts there)."""
    if draft.task.startswith("slice") or rng.random() < 0.5:
        draft.obstacles.append(BOX_ROW)
        arm = OTHER[OWNER[target]] if target in OWNER else "either arm"
        draft.trap("transit-obstacle", f"obstacle between one arm and the target (a row of boxes; {arm} cannot reach over it)")
        return
    side = -1.0 if rng.random() < 0.5 else 1.0
    draft.obstacles.extend((name, size, (x, side * y)) for name, size, (x, y) in PARTITION)
    draft.supports[food] = "tray"
    arm = "a_bot" if side < 0 else "b_bot"
    draft.trap("transit-obstacle", f"obstacle in one arm's transit path (a partition between {arm} and the tray)")


def occupant(rng: np.random.Generator, draft: Draft, pool: list[str], where: str) -> str | None:
    """occupied: another food of the pool standing at `where` (None if none can); it joins the foods.
    It is one that fits on a plate, so that clearing it away has somewhere to go besides the tray."""
    free = [f for f in pool if f not in draft.foods and fits(f, "plate", sliced=False)
            and (not where.startswith("bowl") or f in BOWL_OCCUPANTS)]
    if not free:
        return None
    name = free[int(rng.integers(len(free)))]
    draft.foods.insert(len(draft.goal_foods), name)
    draft.supports[name] = where
    return name
