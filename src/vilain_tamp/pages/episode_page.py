"""The episode page: one self-contained HTML file telling what an episode did, for a person.

From top to bottom: the instruction and the observation with its boxes; per attempt the
problem (with what changed against the previous one, each change linked to the feedback that
caused it), the plan, the failure tree, the trace with [FAILURE], the message and snapshots of
the failure; the final plan as an animation with a scrubber (frames from the stored
trajectories, which a record without them says instead: a page draws the record and never plans;
the execution video too when one is given); then times, attempts and model
usage. Images are embedded (JPEG at modest sizes), so the file can be mailed or archived; no
network, no CDN. Everything is rendered offscreen, and only when a page is asked for.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Callable

from vilain_tamp.pages.episode_sections import attempt_label, attempt_section
from vilain_tamp.pages.html import data_uri, esc, image_bytes, page, table
from vilain_tamp.pages.problem_diff import diff_problems
from vilain_tamp.pipeline.episode import EpisodeRecord
from vilain_tamp.world.gl import RenderingUnavailable

__all__ = ["PAGE_NAME", "default_page", "episode_page_html", "record_file", "write_episode_page"]

PAGE_NAME = "index.html"
OBSERVATION_SIZE = (960, 540)
#: what the page says of a verified plan whose record names no trajectories file: a page draws
#: what the record holds and never plans, so there is nothing to animate
NO_TRAJECTORIES = ("The animation is not available: the record has no trajectories file "
                   "(`vilain-tamp run ... --out DIR` writes one).")

CSS = """
blockquote { font-size: 1.15em; margin: 4px 0 8px; padding: 6px 14px; border-left: 4px solid #0969da; background: #eef4fb; }
.top { display: grid; grid-template-columns: minmax(0, 1fr) 640px; gap: 18px; align-items: start; }
.top figure img, .right figure img { width: 100%; height: auto; } .top figure, .right figure { display: block; margin: 4px 0; }
.diff li.added code { color: #1a7f37; } .diff li.removed code { color: #cf222e; } .diff .why { color: #57606a; font-size: 0.85em; }
.diff ul { margin: 2px 0 6px; } .diff h4 { margin: 6px 0 0; font-size: 0.95em; } .diff p { margin: 4px 0; }
.attempt { background: #fff; border: 1px solid #d0d7de; border-radius: 6px; padding: 2px 16px 10px; margin: 12px 0; }
.attempt h2 { border: none; margin: 0.5em 0 0.2em; } .attempt h3 { margin: 0.7em 0 0.2em; } .attempt h4 { margin: 0.5em 0 0.2em; }
.cols { display: grid; grid-template-columns: minmax(0, 1fr) 600px; gap: 18px; } .cols.single { grid-template-columns: 1fr; }
ul.notes { font-size: 0.82em; color: #444; margin: 2px 0; padding-left: 1.2em; }
pre.message, pre.trace { white-space: pre-wrap; margin: 2px 0; } ol.plan li.bad code { color: #cf222e; font-weight: 600; }
.final { display: grid; grid-template-columns: 640px minmax(0, 1fr); gap: 18px; align-items: start; }
#animation .frame { display: none; border: 1px solid #d0d7de; width: 640px; height: auto; } #animation .frame.on { display: block; }
#animation .controls { margin: 6px 0; display: flex; gap: 10px; align-items: center; font-size: 0.9em; }
#scrubber { width: 540px; } #frame-label { display: block; font-size: 0.85em; color: #333; } ol.steps a { cursor: pointer; color: #0969da; } ol.steps { margin-top: 0; }
"""

SCRIPT = r"""
(function () {
  var frames = document.querySelectorAll('#animation .frame');
  if (!frames.length) return;
  var scrub = document.getElementById('scrubber'), label = document.getElementById('frame-label');
  var play = document.getElementById('play'), shown = 0, timer = null;
  function show(k) {
    frames[shown].classList.remove('on'); shown = k; frames[k].classList.add('on');
    scrub.value = k; label.textContent = (k + 1) + '/' + frames.length + ': ' + frames[k].dataset.label;
  }
  scrub.addEventListener('input', function () { show(+scrub.value); });
  play.addEventListener('click', function () {
    if (timer) { clearInterval(timer); timer = null; play.textContent = 'play'; return; }
    play.textContent = 'pause';
    timer = setInterval(function () { show((shown + 1) % frames.length); }, 350);
  });
  document.querySelectorAll('ol.steps a').forEach(function (a) {
    a.addEventListener('click', function () { show(+a.dataset.frame); });
  });
  var asked = /frame=(\d+)/.exec(location.hash);  // index.html#frame=12 opens at frame 12
  if (asked) show(Math.min(+asked[1], frames.length - 1));
})();
"""


def _scene(record: EpisodeRecord) -> Any:
    from vilain_tamp.world.scene.reader import parse as parse_scene

    return parse_scene(record.scene, "the episode's scene") if record.scene else None


def _header(record: EpisodeRecord) -> str:
    name = record.scene_source or (f"{record.task}/{record.problem_id:02d}" if record.task else "episode")
    verdict = '<span class="ok">success</span>' if record.success else '<span class="bad">no success</span>'
    rows = [("interpreter / method", f"{record.interpreter} / {record.method}"), ("N_CP,max", record.max_cp),
            ("seed", record.seed), ("plan found", "yes" if record.plan_found else "no"),
            ("goal reached on the ground truth", {True: "yes", False: "no", None: "no ground truth"}[
                record.goal_reached_on_ground_truth]),
            ("attempts", f"{len(record.attempts)} (#TP {record.tp_attempts}, #MP {record.mp_attempts})")]
    rows += [("failure mode", record.failure_mode)] if record.failure_mode else []
    rows += [("stopped early", f"{record.stop.kind}: {record.stop.message}")] if record.stop else []
    rows += [("error", record.error)] if record.error else []
    links = " · ".join(f'<a href="#attempt-{a.index + 1}">attempt {a.index + 1} '
                       f'({"ok" if a.success else "failed"})</a>' for a in record.attempts)
    return (f"<h1>{esc(name)}: {verdict}</h1>"
            f"<blockquote class=\"instruction\">{esc(record.instruction)}</blockquote>"
            f"{table(['', ''], rows)}<p>{links} · <a href=\"#final-plan\">final plan</a> · <a href=\"#times\">times</a></p>")


def _observation(scene: Any, world: Any) -> str:
    from vilain_tamp.world.camera import render
    from vilain_tamp.world.state import initial_state

    observation = render(world.model, initial_state(world.model, scene), OBSERVATION_SIZE, annotate=True)
    boxes = table(["label", "box (x min, y min, x max, y max; 0..1)"],
                  [(label, ", ".join(f"{v:.3f}" for v in box)) for label, box in observation.boxes])
    src = data_uri(image_bytes(observation.rgb, "JPEG", 85), "image/jpeg")
    return (f'<figure class="observation" id="observation"><img src="{src}" alt="the scene camera with '
            f'the objects\' boxes" width="{OBSERVATION_SIZE[0]}" height="{OBSERVATION_SIZE[1]}"><figcaption>What the '
            f"scene camera sees, with each object's box from its segmentation (the ground truth a detector is judged "
            f"by).</figcaption></figure><details><summary>{len(observation.boxes)} boxes</summary>{boxes}</details>")


def _animation(record: EpisodeRecord, record_path: Path | None, scene: Any, world: Any, video: str | None) -> str:
    from vilain_tamp.pages.frames import animation_frames
    from vilain_tamp.pipeline.solution import load_solution

    parts = ['<h2 id="final-plan">The final plan</h2>']
    if not record.plan_found:
        return parts[0] + '<p class="muted">No verified plan was found.</p>'
    solution = load_solution(record_path, record.trajectories_file) if record_path and record.trajectories_file else None
    if video:
        tag = "img" if video.lower().endswith(".gif") else "video"
        media = (f'<img src="{esc(video)}" alt="the execution">' if tag == "img"
                 else f'<video controls preload="metadata" width="640" src="{esc(video)}"></video>')
        parts.append(f'<figure class="video">{media}<figcaption>the execution in physics ({esc(video)})</figcaption></figure>')
    if solution is None or not solution.segments:
        steps = "".join(f"<li><code>{esc(step)}</code></li>" for step in record.plan)
        why = ("No trajectories to animate." if solution is not None else NO_TRAJECTORIES if not record.trajectories_file
               else f"The animation is not available: its trajectories file ({record.trajectories_file}) is read "
                    "beside the record, and the record's path was not given.")
        return "".join(parts) + f'<ol class="steps">{steps}</ol><p class="muted">{esc(why)}</p>'
    frames = animation_frames(scene, solution.plan, solution.segments, model=world.model)
    first_of: dict[int, int] = {}
    imgs = []
    for k, frame in enumerate(frames):
        first_of.setdefault(frame.action, k)
        label = f"{frame.step} — {frame.stage}" if frame.action else "start"
        imgs.append(f'<img class="frame{" on" if k == 0 else ""}" data-action="{frame.action}" data-label="{esc(label)}" '
                    f'src="{data_uri(frame.jpeg(), "image/jpeg")}" alt="frame {k + 1}" width="{frame.rgb.shape[1]}" '
                    f'height="{frame.rgb.shape[0]}">')
    steps = "".join(f'<li><a data-frame="{first_of.get(i, 0)}"><code>{esc(step)}</code></a></li>'
                    for i, step in enumerate(record.plan, 1))
    controls = (f'<div class="controls"><button id="play" type="button">play</button><input id="scrubber" type="range" '
                f'min="0" max="{len(frames) - 1}" value="0" step="1" aria-label="frame"></div><span id="frame-label">'
                f'1/{len(frames)}: start</span>')
    return ("".join(parts) + f'<div class="final"><div id="animation" data-frames="{len(frames)}">{"".join(imgs)}'
            f'{controls}</div><div><ol class="steps">{steps}</ol><p class="muted">{len(frames)} frames replayed from '
            f'the stored trajectories: one at the end of each motion and halfway along each long transit. Click a step to '
            f'jump to it, drag the scrubber, or play.</p></div></div>')


def _times(record: EpisodeRecord) -> str:
    rows = []
    for a in record.attempts:
        t, s = a.time, a.stats
        rows.append((f"{a.index + 1} ({attempt_label(a)})", "ok" if a.success else "failed",
                     *(f"{v:.2f}" for v in (t.model_s, t.task_planning_s, t.motion_planning_s)),
                     s.tp_attempts, s.mp_attempts, "" if s.stage_attempts is None else s.stage_attempts))
    t = record.time
    rows.append(("all", "success" if record.success else "no success",
                 *(f"{v:.2f}" for v in (t.model_s, t.task_planning_s, t.motion_planning_s)),
                 record.tp_attempts, record.mp_attempts, f"total {t.total_s or 0.0:.2f} s"))
    html = ('<h2 id="times">Times, attempts and model usage</h2>' + table(
        ["attempt", "result", "model (s)", "task planning (s)", "motion planning (s)", "#TP", "#MP", "stage attempts"], rows))
    usage = record.model_usage
    if not usage:
        return html + f'<p class="usage">No model calls ({esc(record.interpreter)} interpreter).</p>'
    flat = [(k, v) for k, v in usage.to_dict().items() if not isinstance(v, dict)]
    html += '<div class="usage">' + table(["model usage", ""], flat)
    for purpose, values in usage.totals.by_purpose.items():
        cells = ", ".join(f"{k} {v}" for k, v in values.items()) if isinstance(values, dict) else values
        html += f"<p>{esc(purpose)}: {esc(cells)}</p>"
    return html + "</div>"


def episode_page_html(record: EpisodeRecord, record_path: str | Path | None = None, *, video: str | None = None,
                      pictures: bool = True, progress: Callable[[str], None] | None = None) -> str:
    """The page of `record` (read beside `record_path` for its trajectories); `pictures=False`
    leaves out everything rendered (observation, snapshots, animation)."""
    from vilain_tamp.pages.snapshots import Snapshots, failure_snapshots

    say = progress or (lambda text: None)
    record_path = Path(record_path) if record_path else None
    scene = _scene(record)
    world = None
    notes: list[str] = []
    if pictures and scene is not None:
        from vilain_tamp.motion.world_view import MotionWorld
        from vilain_tamp.world.model.kitchen import build_model

        world = MotionWorld(build_model(scene))
    observation = ""
    if world is not None:
        try:
            say("observation")
            observation = _observation(scene, world)
        except RenderingUnavailable as error:
            notes.append(f"no pictures: {error}")
            world = None
    body = [f'<div class="top"><div>{_header(record)}</div><div>{observation}</div></div>']
    previous = None
    for attempt in record.attempts:
        diff = None
        if previous is not None and attempt.problem_text and previous.problem_text:
            diff = diff_problems(previous.problem_text, attempt.problem_text, attempt.notes)
        shots = None
        if world is not None and attempt.feedback:
            say(f"snapshots of attempt {attempt.index + 1}")
            try:
                shots = failure_snapshots(scene, attempt.feedback, model=world.model)
            except ValueError as error:  # a stored moment of another kitchen than the record's scene: say so
                shots = Snapshots([], f"no snapshots: {error}")
        body.append(attempt_section(attempt, diff, previous.index if previous is not None else None, shots))
        previous = attempt
    if world is not None:
        say("animation")
        body.append(_animation(record, record_path, scene, world, video))
    elif record.plan:
        body.append('<h2 id="final-plan">The final plan</h2><ol class="steps">'
                    + "".join(f"<li><code>{esc(s)}</code></li>" for s in record.plan) + "</ol>")
    body.append(_times(record))
    body += [f'<p class="muted">{esc(note)}</p>' for note in notes]
    title = f"{record.scene_source or 'episode'}: {record.instruction}"
    return page(title, "".join(body), CSS, SCRIPT)


def record_file(episode: str | Path) -> Path:
    """The record an episode argument names: `DIR/episode.json` for a directory (`run --out`),
    else the file itself (an eval's `episodes/<key>.json`)."""
    path = Path(episode)
    return path / "episode.json" if path.is_dir() else path


def default_page(record_path: Path) -> Path:
    """`index.html` beside `episode.json`; `<key>.html` beside any other record."""
    return record_path.with_name(PAGE_NAME) if record_path.name == "episode.json" else record_path.with_suffix(".html")


def write_episode_page(episode: str | Path, out: str | Path | None = None, *, video: str | None = None,
                       pictures: bool = True, progress: Callable[[str], None] | None = None) -> Path:
    """Write the page of an episode directory (its `episode.json`) or record file, by default as
    `index.html` beside `episode.json` (`<key>.html` beside an eval's record); returns its path."""
    record_path = record_file(episode)
    record = EpisodeRecord.read(record_path)
    target = Path(out) if out else default_page(record_path)
    if video:  # the page refers to the video from where the page is
        video = Path(os.path.relpath(Path(video).resolve(), target.resolve().parent)).as_posix()
    html = episode_page_html(record, record_path, video=video, pictures=pictures, progress=progress)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(target.name + ".tmp")
    tmp.write_text(html, encoding="utf-8")
    tmp.replace(target)
    return target
