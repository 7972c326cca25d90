"""What `dataset generate` is asked for: the parameters stored with every problem, checked at the door.

The parameters decide the problems byte for byte (with the seed); how many processes label them
(`--workers`) does not, so it is not one of them. Lists given on the command line (`--shapes`,
`--traps`) are read here, strictly: an unknown name is an `InputError` naming the flag, the name
and the names there are.
"""

from __future__ import annotations

from dataclasses import dataclass

from vilain_tamp.benchmark.catalogue import FOODS
from vilain_tamp.errors import InputError

GENERATED_TASKS = ("pick_and_place", "pick_obstacle_dual", "pick_obstacle_single", "slice_food", "slice_and_serve")
#: the catalogue's food shapes, in a fixed order
SHAPES = tuple(sorted({shape for shape, _ in FOODS.values()}))
#: the traps a generated problem may be built with (traps.py), in a fixed order
TRAPS = ("reach", "arm-collision", "transit-obstacle", "fit", "occupied")
MAX_FOODS = 4
#: The modest counted budget each labelling TAMP call's motion search gets (collision queries,
#: contract/budgets.py): it decides the label, the same on a quiet or a loaded machine. About a
#: third of a planning call's (the 10 s wall-clock budget labelling had beside 30 s).
LABEL_QUERIES = 150_000
#: The wall-clock safety limit (s) of a labelling motion search: generous beside the counted budget
#: (at most about 40 s of work on the quiet development machine); a label it decided says so.
LABEL_WALL_CLOCK_S = 120.0


@dataclass(frozen=True)
class Params:
    """What the generator was asked for (stored with every problem)."""

    task: str
    n: int
    seed: int
    foods: tuple[int, int] = (1, 2)
    distractors: int = 0
    motion_s: float = LABEL_WALL_CLOCK_S  # the motion search's wall-clock safety limit (s)
    #: food shapes the foods are drawn from (all of the catalogue's by default)
    shapes: tuple[str, ...] = SHAPES
    #: traps a problem may draw (none by default)
    traps: tuple[str, ...] = ()
    #: also write observation.png, the rendered camera image
    observation: bool = False
    #: the counted budget of each labelling motion search (collision queries)
    motion_queries: int = LABEL_QUERIES

    def to_dict(self) -> dict:
        return {"task": self.task, "n": self.n, "seed": self.seed, "foods": list(self.foods),
                "distractors": self.distractors, "motion_s": self.motion_s, "shapes": list(self.shapes),
                "traps": list(self.traps), "observation": self.observation, "motion_queries": self.motion_queries}

    @staticmethod
    def from_dict(data: dict) -> "Params":
        """The parameters as `to_dict` stored them (generated.json's "parameters")."""
        return Params(data["task"], data["n"], data["seed"], tuple(data["foods"]), data["distractors"],
                      data["motion_s"], tuple(data.get("shapes", SHAPES)), tuple(data.get("traps", ())),
                      bool(data.get("observation", False)), int(data.get("motion_queries", LABEL_QUERIES)))

    def food_pool(self) -> list[str]:
        """The catalogue's foods of the allowed shapes, in name order."""
        return sorted(name for name, (shape, _) in FOODS.items() if shape in self.shapes)


def names_list(text: str, known: tuple[str, ...], flag: str) -> tuple[str, ...]:
    """A comma list of names from `known` ('all' for every one), in `known`'s order, without repeats."""
    items = [item.strip() for item in text.split(",") if item.strip()]
    if items == ["all"]:
        return known
    if not items:
        raise InputError(f"{flag} expects a comma list of {', '.join(known)} (or all), got {text!r}")
    unknown = [item for item in items if item not in known]
    if unknown:
        raise InputError(f"{flag}: unknown {'name' if len(unknown) == 1 else 'names'} {', '.join(map(repr, unknown))} "
                         f"(expected a comma list of {', '.join(known)}, or all)")
    return tuple(name for name in known if name in items)


def check_params(params: Params) -> None:
    """InputError for a request the generator cannot serve."""
    if params.task not in GENERATED_TASKS:
        raise InputError(f"--task: no task {params.task!r} to generate (expected one of {', '.join(GENERATED_TASKS)})")
    if params.n < 1:
        raise InputError(f"--n must be at least 1, got {params.n}")
    low, high = params.foods
    if not 1 <= low <= high <= MAX_FOODS:
        raise InputError(f"--foods must be MIN..MAX with 1 <= MIN <= MAX <= {MAX_FOODS}, got {low}..{high}")
    if params.motion_queries < 1:
        raise InputError(f"--motion-queries must be at least 1, got {params.motion_queries}")
    if not 0 <= params.distractors <= 3:
        raise InputError(f"--distractors must be 0 to 3, got {params.distractors}")
    bad = [s for s in params.shapes if s not in SHAPES]
    if bad or not params.shapes:
        raise InputError(f"--shapes: expected a comma list of {', '.join(SHAPES)}, got {', '.join(params.shapes) or 'none'}")
    bad = [t for t in params.traps if t not in TRAPS]
    if bad:
        raise InputError(f"--traps: unknown {', '.join(map(repr, bad))} (expected a comma list of {', '.join(TRAPS)})")
    pool = params.food_pool()
    needed = max(high, 2 if params.task.startswith("pick_obstacle") else 1)
    if len(pool) < needed:
        raise InputError(f"--shapes {','.join(params.shapes)} leaves {len(pool)} foods ({', '.join(pool)}), "
                         f"{params.task} with --foods {low}..{high} needs {needed}: allow more shapes or fewer foods")
