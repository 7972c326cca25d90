"""The benchmark problems as compact specifications from which `build.py` writes the files.

58 problems: the paper's five tasks with 10/9/9/10/10, plus three Pick and Place traps of the
motion level (an arm parked over the target, a row of boxes between one arm and the target, a
partition in one arm's transit path),
two round foods each in Slice Food and Slice and Serve, and three Slice and Serve problems with
two foods served into one bowl (a 26 cm serving bowl twice, the kitchen's 16 cm bowl once, which
has room for one serving only): 13/9/9/12/15. Each spec names the foods (with the location and position they stand at), the plates and bowls
(two layouts: NEAR, where both arms reach everything, and FAR, where plate is only a_bot's and
plate2 only b_bot's), the goal, and the instruction with paraphrases. The traps of the paper
are built in: the knife is always out of a_bot's reach; obstacles occupy target locations; a
single arm only; foods only one arm can take; two foods to slice and serve. Problems the
geometry refuses as posed are marked `infeasible` and stay as failing rows.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

NEAR = {"plate": (0.42, -0.22), "plate2": (0.42, 0.22), "bowl": (0.44, 0.0)}
FAR = {"plate": (0.42, -0.35), "plate2": (0.42, 0.35), "bowl": (0.44, 0.0)}
HALF_PI = 1.570796
#: b_bot's joints with its TCP 18 cm above plate2 of NEAR, pointing down (closed-form IK, first branch)
B_BOT_OVER_PLATE2 = (3.8246, -1.5058, 1.8087, -1.8737, -1.5708, -2.4586)


@dataclass(frozen=True)
class ProblemSpec:
    task: str
    number: int
    foods: tuple[tuple[str, str, tuple[float, float], float], ...]  # name, on, (x, y), yaw
    locations: dict[str, tuple[float, float]]
    goal: tuple[str, ...]  # literals as PDDL text
    instructions: tuple[str, ...]  # the instruction first, then paraphrases
    robots: tuple[str, ...] | None = None
    traps: tuple[str, ...] = field(default=())
    #: why no verified plan exists, for a problem posed as instructed that the geometry forbids
    #: (it stays in the benchmark as a failing row; the builder checks that TAMP refuses it)
    infeasible: str = ""
    #: boxes on the table: (name, full extents, (x, y))
    obstacles: tuple[tuple[str, tuple[float, float, float], tuple[float, float]], ...] = ()
    #: arms parked somewhere other than their usual home: robot -> six joint angles
    homes: dict[str, tuple[float, ...]] = field(default_factory=dict)
    #: plates or bowls of another size than the kitchen's usual ones: name -> full extents
    sizes: dict[str, tuple[float, float, float]] = field(default_factory=dict)


def _on(loc: str) -> str:
    return "in" if loc.startswith("bowl") else "on"


def _say(loc: str) -> str:
    return {"plate2": "second plate", "bowl2": "second bowl", "cutting_board": "cutting board"}.get(loc, loc)


def _pick_place(n, foods, locs, food, target, traps=(), infeasible=""):
    t, o = _say(target), _on(target)
    return ProblemSpec("pick_and_place", n, foods, locs, (f"(At {food} {target})",), (
        f"Put the {food} {o} the {t}.", f"Move the {food} to the {t}.", f"Please place the {food} {o}to the {t}."), traps=traps,
        infeasible=infeasible)


def _obstacle(n, foods, locs, food, target, traps=()):
    t, o = _say(target), _on(target)
    return ProblemSpec("pick_obstacle_dual", n, foods, locs, (f"(At {food} {target})",), (
        f"Put the {food} {o} the {t}.", f"Move the {food} to the {t}.", f"Could you place the {food} {o}to the {t}?"),
        traps=("target location occupied",) + tuple(traps))


def _slice(n, foods, locs, food, traps=()):
    return ProblemSpec("slice_food", n, foods, locs, (f"(isSliced {food})",), (
        f"Slice the {food}.", f"Cut the {food} into slices.", f"Please slice the {food}."),
        traps=("knife out of a_bot's reach",) + tuple(traps))


def _serve(n, foods, locs, pairs, traps=()):
    goal = tuple(g for food, loc in pairs for g in (f"(isSliced {food})", f"(Served {food} {loc})"))
    clauses = [f"slice the {f} and serve it {_on(loc)} the {_say(loc)}" for f, loc in pairs]
    cuts = [f"cut the {f} and put the slices {_on(loc)} the {_say(loc)}" for f, loc in pairs]
    first = ", and ".join(clauses)
    return ProblemSpec("slice_and_serve", n, foods, locs, goal, (
        first[0].upper() + first[1:] + ".", "Please " + ", and ".join(cuts) + ".", "Could you " + first + "?"),
        traps=("knife out of a_bot's reach",) + (("two foods",) if len(pairs) > 1 else ()) + tuple(traps))


def _serve_together(n, foods, locs, together, loc, traps=(), **extra):
    """Several foods sliced and served into one container ('... and serve them in the bowl')."""
    names = " and the ".join(together)
    goal = tuple(f"(isSliced {f})" for f in together) + tuple(f"(Served {f} {loc})" for f in together)
    where = f"{_on(loc)} the {_say(loc)}"
    return ProblemSpec("slice_and_serve", n, foods, locs, goal, (
        f"Slice the {names} and serve them {where}.", f"Cut the {names} and put all the slices {where}.",
        f"Could you slice the {names} and serve both {where}?"),
        traps=("knife out of a_bot's reach", "two foods", "two servings in one container") + tuple(traps), **extra)


#: a serving bowl 26 cm across (7 cm deep), room for two servings side by side
SERVING_BOWL = (0.26, 0.26, 0.07)

PICK_AND_PLACE = [
    _pick_place(1, (("apple", "tray", (0.16, 0.06), 0.0),), NEAR, "apple", "plate"),
    _pick_place(2, (("tomato", "tray", (0.10, -0.08), 0.0),), NEAR, "tomato", "bowl"),
    _pick_place(3, (("orange", "tray", (0.18, -0.05), 0.0),), NEAR, "orange", "plate2"),
    _pick_place(4, (("lemon", "tray", (0.12, 0.08), HALF_PI),), NEAR, "lemon", "cutting_board"),
    _pick_place(5, (("potato", "tray", (0.14, 0.0), 0.0),), FAR, "potato", "plate", ("target reachable by one arm",)),
    _pick_place(6, (("apple", "plate2", (0.42, 0.35), 0.0),), FAR, "apple", "plate", ("food only b_bot can take", "target only a_bot reaches")),
    # posed as before; an 18 cm banana rests on the rim of the 16 cm bowl (judged by physics)
    _pick_place(7, (("banana", "tray", (0.12, -0.04), HALF_PI),), FAR, "banana", "bowl", ("object too big for the target",),
                infeasible="the banana (0.18 m long) rests on the rim of the 16 cm bowl"),
    _pick_place(8, (("carrot", "tray", (0.16, 0.04), HALF_PI),), FAR, "carrot", "plate2", ("target reachable by one arm",)),
    _pick_place(9, (("cucumber", "plate", (0.42, -0.35), 0.0),), FAR, "cucumber", "tray", ("food only a_bot can take",)),
    _pick_place(10, (("tomato", "plate2", (0.42, 0.35), 0.0), ("apple", "tray", (0.14, -0.08), 0.0)), FAR, "tomato", "bowl", ("food only b_bot can take",)),
    # b_bot waits with its gripper 18 cm above plate2 (its parked pose: TCP at (0.42, 0.22, 0.97),
    # pointing down); an a_bot place there runs into it, so the work goes to b_bot
    replace(_pick_place(11, (("apple", "tray", (0.10, -0.05), 0.0),), NEAR, "apple", "plate2", ("other arm parked over the target",)),
            homes={"b_bot": B_BOT_OVER_PLATE2}),
    # a row of tall boxes (5 x 50 x 55 cm) between the tray and the plates: a_bot's forearm cannot
    # pass over it to reach plate2 (every place configuration collides with it), b_bot's can
    replace(_pick_place(12, (("apple", "tray", (0.10, 0.05), 0.0),), NEAR, "apple", "plate2",
                        ("obstacle between one arm and the target",)),
            obstacles=(("box_row", (0.05, 0.5, 0.55), (0.30, 0.0)),)),
    # a 1 m partition with a 12 cm gap between a_bot and the tray (two tall boxes at y = -0.22):
    # a_bot's grasp configurations thread its forearm through the gap, but its gripper cannot
    # pass it, so no transit reaches them (no_path; RRT-Connect finds none in 60 s); b_bot's side is open
    replace(_pick_place(13, (("apple", "tray", (0.14, 0.05), 0.0),), NEAR, "apple", "plate",
                        ("obstacle in one arm's transit path",)),
            obstacles=(("wall_l", (0.5, 0.04, 1.0), (-0.19, -0.22)), ("wall_r", (0.12, 0.04, 1.0), (0.24, -0.22)))),
]

PICK_OBSTACLE = [
    _obstacle(1, (("apple", "tray", (0.16, 0.06), 0.0), ("tomato", "plate", (0.42, -0.22), 0.0)), NEAR, "apple", "plate"),
    _obstacle(2, (("orange", "tray", (0.12, -0.06), 0.0), ("lemon", "bowl", (0.44, 0.0), 0.0)), NEAR, "orange", "bowl"),
    _obstacle(3, (("tomato", "tray", (0.14, 0.05), 0.0), ("potato", "plate2", (0.42, 0.22), 0.0)), NEAR, "tomato", "plate2"),
    _obstacle(4, (("apple", "tray", (0.18, -0.04), 0.0), ("carrot", "cutting_board", (-0.12, 0.035), HALF_PI)), NEAR, "apple", "cutting_board"),
    _obstacle(5, (("lemon", "tray", (0.10, 0.0), 0.0), ("apple", "plate", (0.42, -0.35), 0.0)), FAR, "lemon", "plate", ("target only a_bot reaches",)),
    _obstacle(6, (("potato", "tray", (0.16, -0.06), 0.0), ("orange", "plate2", (0.42, 0.35), 0.0)), FAR, "potato", "plate2", ("target only b_bot reaches",)),
    _obstacle(7, (("apple", "tray", (0.14, 0.08), 0.0), ("tomato", "bowl", (0.44, 0.0), 0.0)), FAR, "apple", "bowl"),
    _obstacle(8, (("orange", "tray", (0.12, 0.06), 0.0), ("banana", "plate", (0.42, -0.22), 0.0)), NEAR, "orange", "plate"),
    _obstacle(9, (("tomato", "tray", (0.18, 0.0), 0.0), ("apple", "plate2", (0.42, 0.22), 0.0)), NEAR, "tomato", "plate2"),
]

SLICE_FOOD = [
    _slice(1, (("cucumber", "tray", (0.14, -0.04), HALF_PI),), NEAR, "cucumber"),
    _slice(2, (("carrot", "tray", (0.12, 0.05), HALF_PI),), NEAR, "carrot"),
    _slice(3, (("eggplant", "tray", (0.16, 0.0), HALF_PI),), NEAR, "eggplant"),
    _slice(4, (("banana", "tray", (0.14, 0.06), HALF_PI),), FAR, "banana"),
    _slice(5, (("cucumber", "cutting_board", (-0.12, 0.035), HALF_PI),), NEAR, "cucumber", ("food already on the board",)),
    _slice(6, (("carrot", "plate", (0.42, -0.22), 0.3),), NEAR, "carrot"),
    _slice(7, (("cucumber", "tray", (0.10, 0.05), HALF_PI), ("apple", "tray", (0.20, -0.10), 0.0)), NEAR, "cucumber"),
    _slice(8, (("eggplant", "plate2", (0.42, 0.35), 0.0),), FAR, "eggplant", ("food only b_bot can take",)),
    _slice(9, (("banana", "tray", (0.14, 0.0), 0.0),), NEAR, "banana"),
    _slice(10, (("carrot", "tray", (0.16, -0.02), 1.2),), FAR, "carrot"),
    # round foods: held off the middle, cut through the other half
    _slice(11, (("apple", "tray", (0.14, 0.05), 0.0),), NEAR, "apple", ("round food",)),
    _slice(12, (("tomato", "tray", (0.18, -0.08), 0.0), ("carrot", "tray", (0.08, 0.08), HALF_PI)), NEAR, "tomato",
           ("round food",)),
]

SLICE_AND_SERVE = [
    _serve(1, (("cucumber", "tray", (0.14, -0.04), HALF_PI),), NEAR, [("cucumber", "bowl")]),
    _serve(2, (("carrot", "tray", (0.12, 0.05), HALF_PI),), NEAR, [("carrot", "plate")]),
    _serve(3, (("eggplant", "tray", (0.16, 0.0), HALF_PI),), NEAR, [("eggplant", "plate2")]),
    _serve(4, (("banana", "tray", (0.14, 0.06), HALF_PI),), FAR, [("banana", "bowl")]),
    _serve(5, (("cucumber", "tray", (0.14, 0.0), HALF_PI),), FAR, [("cucumber", "plate")], ("target only a_bot reaches",)),
    _serve(6, (("carrot", "tray", (0.12, -0.05), HALF_PI),), FAR, [("carrot", "plate2")], ("target only b_bot reaches",)),
    _serve(7, (("cucumber", "tray", (0.10, 0.06), HALF_PI), ("carrot", "tray", (0.20, -0.06), HALF_PI)), NEAR,
           [("cucumber", "bowl"), ("carrot", "plate")]),
    _serve(8, (("banana", "tray", (0.10, -0.06), HALF_PI), ("eggplant", "tray", (0.20, 0.06), HALF_PI)), NEAR,
           [("banana", "plate"), ("eggplant", "plate2")]),
    _serve(9, (("cucumber", "cutting_board", (-0.12, 0.035), HALF_PI),), NEAR, [("cucumber", "bowl")], ("food already on the board",)),
    _serve(10, (("carrot", "tray", (0.14, 0.0), HALF_PI), ("apple", "plate", (0.42, -0.22), 0.0)), NEAR, [("carrot", "bowl")]),
    # posed as a user would; an orange's four slices lie 12.2 x 6.0 cm, wider than the bowl's floor
    # (11.8 cm where they lie): physics lets them rest on its slanted wall (issue 27; labelled
    # infeasible while an outline rule judged placements)
    _serve(11, (("orange", "tray", (0.12, -0.05), 0.0),), NEAR, [("orange", "bowl")], ("round food", "serving wider than the bowl's floor")),
    _serve(12, (("tomato", "tray", (0.16, 0.06), 0.0),), FAR, [("tomato", "plate")], ("round food", "target only a_bot reaches")),
    # two foods into one bowl (the paper's "slice the carrot and cucumber and serve them in the bowl"):
    # a serving bowl has room for both, side by side
    _serve_together(13, (("carrot", "tray", (0.10, 0.06), HALF_PI), ("cucumber", "tray", (0.20, -0.06), HALF_PI)), FAR,
                    ("carrot", "cucumber"), "bowl", sizes={"bowl": SERVING_BOWL}),
    _serve_together(14, (("tomato", "tray", (0.12, -0.06), 0.0), ("banana", "tray", (0.20, 0.06), HALF_PI)), FAR,
                    ("tomato", "banana"), "bowl", ("round food",), sizes={"bowl": SERVING_BOWL}),
    # the same request with the kitchen's 16 cm bowl: the first serving takes its floor, and the
    # second rests on it, as the authors' robots served two foods into a small bowl (issue 27;
    # labelled infeasible while an outline rule judged placements)
    _serve_together(15, (("carrot", "tray", (0.10, 0.06), HALF_PI), ("cucumber", "tray", (0.20, -0.06), HALF_PI)),
                    FAR, ("carrot", "cucumber"), "bowl", ("second serving on the first",)),
]


def all_specs() -> list[ProblemSpec]:
    """Every problem; pick_obstacle_single reuses the dual-arm scenes with one arm (chosen at build)."""
    single = [ProblemSpec("pick_obstacle_single", s.number, s.foods, s.locations, s.goal, s.instructions,
                          robots=("?",), traps=s.traps + ("one arm only",)) for s in PICK_OBSTACLE]
    return PICK_AND_PLACE + PICK_OBSTACLE + single + SLICE_FOOD + SLICE_AND_SERVE
