"""The viewer's panel: the timeline over the plan's actions and stages, playback, failed stages.

The frame slider is the one source of truth for what the scene shows while the plan plays; the
action and stage lists jump to their first frame and follow the slider as it moves. Picking a
failed stage pauses playback and shows its snapshot pose with the collision pair painted red,
until the slider is moved or "back to the plan" is pressed. Every callback holds one lock, since
viser calls them from its own threads and playback runs in another.
"""

from __future__ import annotations

import re
import threading
from typing import Any

from vilain_tamp.viewer.episode import ViewerEpisode
from vilain_tamp.viewer.failures import FailedStage
from vilain_tamp.viewer.scene import KitchenScene

__all__ = ["FPS", "SPEEDS", "ViewerControls"]

FPS = 30.0
SPEEDS = {"0.25×": 0.25, "0.5×": 0.5, "1×": 1.0, "2×": 2.0, "4×": 4.0}
NO_FAILURE = "(pick a failed stage)"


def md(text: Any) -> str:
    """Text from a record shown literally in viser's markdown (its special characters escaped)."""
    return re.sub(r"([\\`*_{}\[\]<>()#+\-!|~])", r"\\\1", str(text))


class ViewerControls:
    """The GUI of one viewer: built once, then driven by the user and by `tick`."""

    def __init__(self, server: Any, episode: ViewerEpisode, scene: KitchenScene) -> None:
        self.episode, self.scene = episode, scene
        self.timeline = episode.timeline
        self.lock = threading.RLock()
        self.playing = False
        self._syncing = False
        self._carry = 0.0
        gui = server.gui
        gui.configure_theme(control_width="large", show_share_button=False)
        gui.add_markdown(self._header())
        last = max(1, self.timeline.frames - 1)
        with gui.add_folder("Plan timeline"):
            marks = tuple((a.first, str(a.position)) for a in self.timeline.actions) or None
            self.frame = gui.add_slider("frame", min=0, max=last, step=1, initial_value=0, marks=marks,
                                        disabled=self.timeline.frames < 2)
            self.play = gui.add_button("Play", disabled=self.timeline.frames < 2)
            self.speed = gui.add_dropdown("speed", tuple(SPEEDS), initial_value="1×")
            self.action_labels = [f"{a.position}. {a.text}" for a in self.timeline.actions] or ["(no plan)"]
            self.action = gui.add_dropdown("action", self.action_labels)
            self.stage_labels = [f"{i + 1}. step {s.action + 1} · {s.name}" for i, s in enumerate(self.timeline.stages)]
            self.stage = gui.add_dropdown("stage", self.stage_labels or ["(no stages)"])
            self.now = gui.add_markdown(self._now(0))
        count = len(episode.failures)
        with gui.add_folder(f"Failed stages ({count}{'+' if episode.failures_left_out else ''})"):
            self.failure_labels = [f"{i + 1}. {f.label()}" for i, f in enumerate(episode.failures)]
            self.failure = gui.add_dropdown("failed stage", [NO_FAILURE] + self.failure_labels, disabled=not count)
            self.failure_text = gui.add_markdown(self._failure_list() if count else "No stage failed.")
            self.back = gui.add_button("Back to the plan", disabled=True)
        self.frame.on_update(lambda _: self._on_frame())
        self.play.on_click(lambda _: self.toggle())
        self.action.on_update(lambda _: self._jump(self.action_labels, self.action.value, "action"))
        self.stage.on_update(lambda _: self._jump(self.stage_labels, self.stage.value, "stage"))
        self.failure.on_update(lambda _: self._on_failure())
        self.back.on_click(lambda _: self.show_plan())

    # ------------------------------------------------------------------ text
    def _header(self) -> str:
        record = self.episode.record
        verdict = "**succeeded**" if record.success else f"**failed** ({md(record.failure_mode or 'no plan')})"
        return (f"### {md(self.episode.name)}\n\n"
                f"{md(record.instruction)}\n\nThe episode {verdict} after {len(record.attempts)} attempts "
                f"(#TP {record.tp_attempts}, #MP {record.mp_attempts}). Shown: {md(self.episode.note)}.")

    def _now(self, frame: int) -> str:
        stage = self.timeline.stage_at(frame)
        if stage is None:
            return f"Frame {frame + 1} of {self.timeline.frames}: the start state."
        action = self.timeline.actions[stage.action]
        comment = f"  \n{md(stage.comment)}" if stage.comment else ""
        return (f"Frame {frame + 1} of {self.timeline.frames}  \n**{action.position}. {md(action.text)}**  \n"
                f"{md(stage.path)} ({md(stage.kind)}{', ' + md(stage.robot) if stage.robot else ''}){comment}")

    def _failure_list(self) -> str:
        lines = [f"{i + 1}. {md(f.label(200))}" for i, f in enumerate(self.episode.failures[:12])]
        more = len(self.episode.failures) - 12 + self.episode.failures_left_out
        return "\n".join(lines) + (f"\n\n… and {more} more in the list above" if more > 0 else "")

    def _failure_text(self, failure: FailedStage, where: str, painted: list[str]) -> str:
        pairs = ", ".join(f"{md(a)} – {md(b)}" for a, b in failure.collisions) or "none"
        return (f"**Attempt {failure.attempt}**, step {failure.step or '–'} {md(failure.action or '')}  \n"
                f"Stage: {md(failure.stage)}  \nKind: {md(failure.kind)}; arm: {md(failure.robot or '–')}; "
                f"objects: {md(', '.join(failure.objects) or '–')}  \n{md(failure.comment)}  \n"
                f"Collision pairs: {pairs}  \nIn red: {md(', '.join(painted) or 'nothing')}  \n"
                f"Pose shown: {md(where)}.")

    # ------------------------------------------------------------------ actions
    def goto(self, frame: int) -> None:
        """Show `frame` of the timeline and bring the lists in line with it."""
        with self.lock:
            frame = min(max(0, int(frame)), self.timeline.frames - 1)
            self.scene.highlight(())
            self.scene.show_targets(())
            self.scene.show(self.timeline.poses(frame))
            self._syncing = True
            try:
                if self.frame.value != frame:
                    self.frame.value = frame
                stage = self.timeline.stage_at(frame)
                if stage is not None:
                    self.action.value = self.action_labels[stage.action]
                    self.stage.value = self.stage_labels[int(self.timeline.frame_stage[frame])]
                if self.failure.value != NO_FAILURE:
                    self.failure.value = NO_FAILURE
                    self.back.disabled = True
                self.now.content = self._now(frame)
            finally:
                self._syncing = False

    def _on_frame(self) -> None:
        if not self._syncing:
            self.goto(int(self.frame.value))

    def _jump(self, labels: list[str], value: str, what: str) -> None:
        if self._syncing or value not in labels:
            return
        index = labels.index(value)
        spans = self.timeline.actions if what == "action" else self.timeline.stages
        if index < len(spans):
            self.goto(spans[index].first)

    def toggle(self) -> None:
        """Play or pause; playing from the last frame starts again from the first."""
        with self.lock:
            self.playing = not self.playing
            self.play.label = "Pause" if self.playing else "Play"
            if self.playing and int(self.frame.value) >= self.timeline.frames - 1:
                self.goto(0)

    def tick(self) -> None:
        """One tick of playback (FPS a second): advance by the chosen speed, stop at the end."""
        with self.lock:
            if not self.playing:
                return
            self._carry += SPEEDS.get(self.speed.value, 1.0)
            step, self._carry = int(self._carry), self._carry % 1.0
            if step:
                frame = int(self.frame.value) + step
                if frame >= self.timeline.frames - 1:
                    frame = self.timeline.frames - 1
                    self.toggle()
                self.goto(frame)

    def _on_failure(self) -> None:
        if self._syncing:
            return
        value = self.failure.value
        if value in self.failure_labels:
            self.show_failure(self.failure_labels.index(value))

    def show_failure(self, index: int) -> list[str]:
        """Pause, show failed stage `index` in its snapshot pose, its collision pair in red."""
        with self.lock:
            if self.playing:
                self.toggle()
            failure = self.episode.failures[index]
            poses, where, targets = self.episode.snapshot(failure)
            self.scene.show(poses)
            painted = self.scene.highlight(failure.collision_bodies())
            if self.scene.show_targets(targets):
                where += "; the axes mark the target pose that had no IK solution"
            self._syncing = True
            try:
                self.failure.value = self.failure_labels[index]
            finally:
                self._syncing = False
            self.failure_text.content = self._failure_text(failure, where, painted)
            self.back.disabled = False
            return painted

    def show_plan(self) -> None:
        """Leave the failure shown and return to the timeline's frame."""
        self.goto(int(self.frame.value))
        if self.episode.failures:
            self.failure_text.content = self._failure_list()
