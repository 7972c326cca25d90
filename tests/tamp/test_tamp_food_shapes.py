"""Every food shape the scene format allows can be held down and sliced, with slices of its shape.

Real Fast Downward, MuJoCo and motion planning on the kitchen of the benchmark with one food on
the tray, for the shapes the benchmark lacks: a long ellipsoid, a cylinder lying down and one
standing up, a long box and a cube (spheres, round ellipsoids and capsules are sliced in the
benchmark's Slice Food problems, and replayed densely in test_tamp_dense_replay.py). The strategies per shape are documented in motion/pose_sources.py
(`slice_source`) and motion/grasps.py (`top_grasps`).
"""

import pytest

from vilain_tamp.benchmark.catalogue import scene_dict
from vilain_tamp.benchmark.spec import NEAR
from vilain_tamp.motion.validation import replay_solution
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem import write_problem
from vilain_tamp.tamp.reachability import ground_truth_problem
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, solve
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.state import initial_state

DOMAIN = load_domain()
HALF_PI = 1.570796

# name -> (shape, full extents, yaw on the tray, shape of its slices)
FOODS = {
    "lemon": ("ellipsoid", (0.08, 0.055, 0.055), HALF_PI, "cylinder"),  # long, 1.45 x its width
    "zucchini": ("cylinder", (0.18, 0.04, 0.04), HALF_PI, "cylinder"),  # lying down
    "cheese_wheel": ("cylinder", (0.075, 0.075, 0.04), 0.0, "cylinder"),  # standing up
    "tofu": ("box", (0.11, 0.06, 0.04), HALF_PI, "box"),
    "cheese": ("box", (0.065, 0.065, 0.045), 0.0, "box"),
}


def _scene(name: str):
    shape, size, yaw, _ = FOODS[name]
    data = scene_dict("shapes", f"a {shape} food on the tray", NEAR, [])
    data["items"].insert(0, {"name": name, "kind": "food", "shape": shape, "size": list(size),
                             "pose": {"xyz": [0.14, 0.05, round(0.78 + size[2] / 2 + 0.0005, 4)], "yaw": yaw},
                             "on": "tray"})
    return parse(data, "shapes")


@pytest.mark.parametrize("food", sorted(FOODS))
def test_every_food_shape_is_sliced_on_the_board(food):
    scene = _scene(food)
    problem = ground_truth_problem(scene, (Literal(Atom("isSliced", (food,))),), name="shapes")
    cache = KitchenCache()
    result = solve(DOMAIN, write_problem(problem), scene, TampBudget(motion_time_s=30), cache=cache)
    assert result.success, result.feedback and result.feedback.render()
    assert [s.action for s in result.plan].count("slice") == 1
    world = cache.world(scene)
    end = replay_solution(world, initial_state(world.model, scene), result.trajectories).end
    slices = slices_name(food)
    assert end.support_of(slices) == "cutting_board" and not end.is_present(food)
    assert world.model.objects[slices].shape == FOODS[food][3]
