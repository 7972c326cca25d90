"""Videos of executions: frames from the front camera every 1/fps simulated seconds.

MP4 through imageio with the ffmpeg that the imageio-ffmpeg wheel ships; a `.gif` path, or a
machine without imageio-ffmpeg, gets an animated GIF through Pillow instead.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
from PIL import Image

from vilain_tamp.execution.physics_model import PhysicsModel
from vilain_tamp.execution.simulator import Simulator
from vilain_tamp.perception.pose_reading import PhysicsCamera

__all__ = ["VideoRecorder", "write_video"]


class VideoRecorder:
    """Collects frames of a simulation; use `hook` as the simulator's frame hook."""

    def __init__(self, physics: PhysicsModel, fps: float = 10.0, size: Sequence[int] = (640, 360)) -> None:
        if fps <= 0:
            raise ValueError("fps must be positive")
        self.fps = float(fps)
        self.camera = PhysicsCamera(physics, size, shadows=1024, samples=0)
        self.frames: list[np.ndarray] = []

    @property
    def period(self) -> float:
        return 1.0 / self.fps

    def hook(self, sim: Simulator) -> None:
        self.frames.append(self.camera.render(sim.d).rgb)

    def write(self, path: str | Path) -> Path:
        return write_video(self.frames, path, self.fps)


def write_video(frames: Sequence[np.ndarray], path: str | Path, fps: float) -> Path:
    """Write frames as MP4 (imageio-ffmpeg) or GIF (Pillow); returns the path written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not frames:
        raise ValueError("no frames to write")
    if path.suffix.lower() != ".gif":
        try:
            import imageio.v2 as imageio
            import imageio_ffmpeg  # noqa: F401 - the bundled ffmpeg binary
        except ImportError:
            path = path.with_suffix(".gif")
        else:
            with imageio.get_writer(str(path), fps=fps, codec="libx264", macro_block_size=8,
                                    ffmpeg_log_level="error") as writer:
                for frame in frames:
                    writer.append_data(np.ascontiguousarray(frame))
            return path
    images = [Image.fromarray(np.ascontiguousarray(f)) for f in frames]
    images[0].save(str(path), save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return path
