"""Which poses an episode plans on: the scene file's truth (default) or the camera's perception.

With `poses="perceived"` the planning scene's item positions come from boxes and the rendered
depth image (perception/perceived_scene.py); the boxes are the scene's own (those the segmentation of
the rendered image gives, as the benchmark's boxes.json holds), shifted by `box_noise`
(normalised image units, seeded) to study how detection error turns into planning failures.
The interpreter still reads the true scene, so a wrong box shows up as a motion failure.

When the model was shown an imported problem's photo, its boxes are on the photo, not on this
kitchen's render: they are placed by the camera the importer fitted to that photo
(perception/photo_poses.py), the same camera model that placed the foods at import.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Sequence

from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.episode import EpisodeSpec

if TYPE_CHECKING:
    from vilain_tamp.perception.perceived_scene import PerceivedScene
    from vilain_tamp.perception.photo_camera import PhotoCamera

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
        return replace(spec, planning=_on_photo(spec, camera, boxes, box_noise, seed))
    from vilain_tamp.perception.camera_geometry import CameraGeometry
    from vilain_tamp.perception.perceived_scene import PERCEIVE_SIZE, noisy_boxes, perceived_scene
    from vilain_tamp.world.camera import render
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.state import initial_state

    scene = spec.scene
    model = build_model(scene)
    frame = render(model, initial_state(model, scene), size=PERCEIVE_SIZE)
    chosen: Sequence[tuple[str, Sequence[float]]] = list(frame.boxes if boxes is None else boxes)
    if box_noise > 0:
        chosen = noisy_boxes(chosen, scene.item_names, box_noise, seed)
    planning = perceived_scene(scene, chosen, frame.depth, CameraGeometry.of(model, PERCEIVE_SIZE))
    return replace(spec, planning=planning)


def _on_photo(spec: EpisodeSpec, camera: PhotoCamera, boxes: Sequence[tuple[str, Sequence[float]]],
              box_noise: float, seed: int) -> PerceivedScene:
    """The planning scene with the items where the photo's fitted camera puts their boxes."""
    from vilain_tamp.perception.perceived_scene import noisy_boxes, placed_scene
    from vilain_tamp.perception.photo_poses import photo_positions

    scene = spec.scene
    chosen: Sequence[tuple[str, Sequence[float]]] = list(boxes)
    if box_noise > 0:
        chosen = noisy_boxes(chosen, scene.item_names, box_noise, seed)
    found = photo_positions(camera, scene, chosen)
    positions = {p.name: (p.xy[0], p.xy[1], p.note) for p in found if p.xy is not None}
    planning = placed_scene(scene, positions, "no box on the photo the fitted camera could place for {name}")
    unplaced = [f"perceived poses: {p.name}: {p.note}; it keeps its pose from the scene" for p in found if p.xy is None]
    return replace(planning, notes=planning.notes + unplaced)
