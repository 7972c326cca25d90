"""Sampled plate layouts stay in the reachable workspace, apart, and the scene reader takes them."""

from __future__ import annotations

import numpy as np

from vilain_tamp.benchmark.spec import FAR, NEAR, SERVING_BOWL, ProblemSpec
from vilain_tamp.curation.build import scene_for
from vilain_tamp.curation.generate.layout import BOWL_X, PLATE_X, PLATE_Y, draw_layout, sampled_layout


def test_sampled_layouts_stay_in_bounds_apart_and_are_read() -> None:
    rng = np.random.default_rng(3)
    for _ in range(40):
        for bowl in (0.16, SERVING_BOWL[0]):
            locations = sampled_layout(rng, bowl)
            for plate in ("plate", "plate2"):
                x, y = locations[plate]
                assert PLATE_X[0] <= x <= PLATE_X[1] and PLATE_Y[0] <= abs(y) <= PLATE_Y[1] + 1e-9
                assert abs(y - locations["bowl"][1]) >= bowl / 2 + 0.1
            assert BOWL_X[0] <= locations["bowl"][0] <= BOWL_X[1]
            sizes = {"bowl": SERVING_BOWL} if bowl > 0.16 else {}
            scene_for(ProblemSpec("pick_and_place", 1, (("apple", "tray", (0.14, 0.0), 0.0),), locations,
                                  ("(At apple plate)",), ("x", "y", "z"), sizes=sizes))  # the reader accepts it


def test_the_benchmark_layouts_are_drawn_as_they_are_and_near_never_with_a_serving_bowl() -> None:
    rng = np.random.default_rng(1)
    drawn = {draw_layout(rng)[0] for _ in range(30)}
    assert drawn == {"near", "far", "sampled"}
    assert draw_layout(rng, ("near",))[1] == NEAR and draw_layout(rng, ("far",))[1] == FAR
    assert all(draw_layout(rng, ("near", "far"), SERVING_BOWL[0])[0] == "far" for _ in range(10))
