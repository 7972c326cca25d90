"""The inputs of one episode: what who poses a problem (the benchmark, the API, the CLI) hands to
who runs it (the pipeline). Plain data, typed loosely to keep the layers apart: the scene is a
`world.scene.Scene`, the ground truth a `symbolic.problem.Problem`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["EpisodeSpec", "Photo"]


@dataclass(frozen=True)
class Photo:
    """A photo of the problem's scene kept with it (an imported problem's authors' photo), which a
    model is shown instead of the rendered scene: the file, its size in pixels, and the fixed
    objects' boxes on it (normalised to it, as the authors give them), the camera fitted to it."""

    path: str
    size: tuple[int, int] | None = None
    fixed_boxes: tuple[tuple[str, tuple[float, float, float, float]], ...] = ()
    #: the camera the import fitted to the photo (a perception.photo_camera.PhotoCamera), which places
    #: boxes drawn on the photo in this kitchen for perceived poses; None when none was fitted
    camera: Any | None = None


@dataclass(frozen=True)
class EpisodeSpec:
    """The inputs of one episode. `ground_truth` is only used to judge, never shown.

    A benchmark problem makes its own (`BenchmarkProblem.episode_spec`)."""

    instruction: str
    scene: Any  # vilain_tamp.world.scene.Scene
    ground_truth: Any | None = None  # vilain_tamp.symbolic.problem.Problem
    robots: tuple[str, ...] | None = None
    task: str | None = None
    problem_id: int | None = None
    scene_source: str | None = None  # where the scene came from (path or benchmark id)
    #: the scene TAMP plans on when poses are perceived (a perception.perceived_scene.PerceivedScene);
    #: None: the true scene's poses. `scene` stays the truth, for the interpreter and judging
    planning: Any | None = None
    #: the photo of the scene kept with the problem (None: only the rendered scene can be shown)
    photo: Photo | None = None
    #: the benchmark directory the problem belongs to (in-context examples come from it); None: none
    benchmark: str | None = None
