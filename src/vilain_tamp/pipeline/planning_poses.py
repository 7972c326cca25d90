"""Which poses an episode plans on: the scene file's truth (default) or the camera's perception.

With `poses="perceived"` the planning scene's item positions come from boxes and the rendered
depth image (perception/perceived_scene.py); the boxes are the scene's own (those the segmentation of
the rendered image gives, as the benchmark's boxes.json holds), shifted by `box_noise`
(normalised image units, seeded) to study how detection error turns into planning failures.
The interpreter still reads the true scene, so a wrong box shows up as a motion failure.

When the model was shown an imported problem's photo, its boxes are on the photo, not on this
kitchen's render: they are placed by the camera the importer fitted to that photo
(perception/photo_poses.py), the same camera model that placed the foods at import. This module is
the episode's side of it: the settings checked, and the spec given its planning scene.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Sequence

from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.episode import EpisodeSpec

POSES = ("truth", "perceived")


def check_poses(poses: str, box_noise: float) -> None:
    """Say in one line why these settings cannot run."""
    if poses not in POSES:
        raise InputError(f"unknown poses '{poses}' (poses: {', '.join(POSES)})")
    if box_noise < 0:
        raise InputError(f"--box-noise must be 0 or more, got {box_noise}")
    if box_noise > 0 and poses != "perceived":
        raise InputError("--box-noise shifts the boxes poses are perceived from: it needs --poses perceived")


def with_poses(spec: EpisodeSpec, poses: str, *, box_noise: float = 0.0, seed: int = 0,
               boxes: Sequence[tuple[str, Sequence[float]]] | None = None, on_photo: bool = False) -> EpisodeSpec:
    """`spec` planning on perceived poses when asked (unchanged for the truth). `on_photo`: the
    boxes were drawn on the problem's photo (placed by its fitted camera, when it has one)."""
    check_poses(poses, box_noise)
    if poses == "truth":
        return spec
    camera = spec.photo.camera if on_photo and spec.photo is not None else None
    if boxes is not None and camera is not None:
        from vilain_tamp.perception.photo_poses import perceived_on_photo

        return replace(spec, planning=perceived_on_photo(camera, spec.scene, boxes, box_noise=box_noise, seed=seed))
    from vilain_tamp.perception.perceived_scene import perceive

    return replace(spec, planning=perceive(spec.scene, boxes, box_noise=box_noise, seed=seed))
