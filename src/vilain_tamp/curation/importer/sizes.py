"""Food sizes from the authors' boxes: a camera fitted to the fixed objects, then each food to its box.

The authors' boxes are normalised to their photo (x right, y down); the photo's size in pixels
comes from the header of `observations/problemN.png|jpg` (photo.py), so that a pixel is
as wide as it is tall (theirs are 1920 x 1080). Everything below is in pixels.

The camera is this kitchen's camera model (perception/camera_geometry.py): a pinhole with square
pixels and its principal point at the image centre, in front of the table facing it squarely
(no roll, no yaw), as our front camera is. Three things are unknown: its height above the table,
its pitch and its focal length. The references are the fixed objects whose sizes this kitchen
knows (catalogue.FIXED_LOCATIONS: tray 0.28 x 0.40 m, cutting board 0.20 x 0.30 m, knife holder),
as solids standing on the table, each at an unknown place; and the problem's plates and bowls,
as discs of unknown place and diameter (a disc's box says how steeply the camera looks down,
not how large anything is). The camera and the places are fitted together (Levenberg-Marquardt
on the box edges, in pixels; an edge on the photo's border is cut off and not used), from our
camera and a few other starts. So perspective is the pinhole's: a thing nearer the camera is
larger in the image, and a length along the view direction is foreshortened by how steeply the
camera looks at it. With three references or more, each is measured by the camera the others
give; the one without which the others agree best is left out when it measures more than 25 %
off this kitchen's size, and the estimate says so (the authors' knife holder measures about 1.4
times ours, and is left out of every photo of theirs).

Then each food: its catalogue shape and proportions (a cucumber a capsule 4.7 times as long as it
is thick), scaled by one factor and lying at some place and yaw on its location's surface, such
that the projected shape's box matches its box. The estimate (length of an elongated food,
diameter of a round one) replaces the catalogue size when it is plausible (0.5 to 2 times the
catalogue's, the box fitted within 10 % of its size), the food's support stands where the fit
assumes (not the cutting board, which stands on a rack in the authors' photos) and this kitchen's
gripper can still take it (the authors' robots grasped every food they posed; against our tray and
board their apples measure 8 to 9.3 cm, wider than our gripper's 7.7 cm); otherwise the catalogue
size stays and a warning says why. The plates' and bowls' diameters are reported, not applied: the kitchen's
plates and bowls keep their sizes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from vilain_tamp.benchmark.catalogue import FIXED_LOCATIONS, FOODS, location_kind, surface_of
from vilain_tamp.curation.importer.shapes import TABLE_Z, Box, box_of, disc_points, food_points, solid_points
from vilain_tamp.perception.camera_geometry import CameraGeometry
from vilain_tamp.world.model.scenery import CAMERA_EYE, CAMERA_FOVY, CAMERA_TARGET
from vilain_tamp.world.pose import look_at
from vilain_tamp.world.robots import GRIPPER_OPEN

#: how far a food's estimate may be from the catalogue's and still be believed
PLAUSIBLE = (0.5, 2.0)
#: a food's box residual (RMS, as a fraction of the box's larger side) beyond which the fit is not believed
MAX_FOOD_RESIDUAL = 0.10
#: m: the widest food this kitchen's gripper closes around (its opening less the motion level's margin,
#: motion/grasps.py; tests/benchmark keep them equal)
GRIP_WIDTH = GRIPPER_OPEN - 0.008
_BORDER = 0.004  # a box edge this close to the photo's border (normalised) is cut off
#: supports whose height in a photo the fit cannot know: a food on one is measured as if it stood at
#: this kitchen's height, reported, not applied (the authors' board stands on a rack in their photos,
#: and foods on it measure 1.4 to 1.75 times the same foods on the tray)
UNKNOWN_HEIGHT = {"cutting_board": "the cutting board stands higher in the authors' photos (on a rack) than the "
                  "fit assumes, so foods on it read large: the catalogue's size is kept"}
_REFERENCES = {loc["name"]: tuple(loc["size"]) for loc in FIXED_LOCATIONS}


@dataclass(frozen=True)
class CameraFit:
    """The camera fitted to one photo's reference boxes, and what it says of the plates and bowls."""

    photo: tuple[int, int]  # width, height in pixels
    height_m: float  # above the table
    pitch_deg: float  # below the horizontal
    focal_px: float
    references: tuple[str, ...]  # the fixed objects used
    left_out: tuple[str, ...]  # fixed objects whose boxes disagree with the others
    residual_px: float  # RMS over the reference edges used
    diameters: dict[str, float] = field(default_factory=dict)  # plates and bowls, estimated (not applied)
    #: each reference's size, as a multiple of this kitchen's, measured by the camera the others give
    factors: dict[str, float] = field(default_factory=dict)
    #: where the fit puts the references and the plates and bowls (centres, in the fitted camera's world)
    places: dict[str, tuple[float, float]] = field(default_factory=dict)

    def offset(self, estimate: "SizeEstimate", location: str, diameter: float | None) -> tuple[float, float] | None:
        """Where the food stands relative to its location's centre, as the photo shows it (in this
        kitchen's metres: scaled to `diameter` for a plate or bowl); None where the fit cannot say."""
        if location not in self.places or location in UNKNOWN_HEIGHT:
            return None
        scale = diameter / self.diameters[location] if diameter and location in self.diameters else 1.0
        (x, y), (cx, cy) = estimate.xy, self.places[location]
        return (x - cx) * scale, (y - cy) * scale

    def camera(self) -> CameraGeometry:
        return _camera(self.photo, self.height_m, math.radians(self.pitch_deg), self.focal_px)

    def to_dict(self) -> dict:
        return {"photo": list(self.photo), "height_m": round(self.height_m, 3), "pitch_deg": round(self.pitch_deg, 1),
                "focal_px": round(self.focal_px, 1), "references": list(self.references),
                "left_out": list(self.left_out), "residual_px": round(self.residual_px, 1),
                "diameters_m": {k: round(v, 3) for k, v in self.diameters.items()},
                "reference_factors": {k: round(v, 3) for k, v in self.factors.items()}}


@dataclass(frozen=True)
class SizeEstimate:
    """One food's size from its box: what was measured, against what, and whether it was applied."""

    food: str  # the object's name (apple2)
    box_px: tuple[int, int, int, int]
    measure: str  # "length" (elongated) or "diameter" (round)
    estimate_m: float
    catalogue_m: float
    scale_px_per_m: float  # the image's scale across the view at the food
    references: tuple[str, ...]
    residual_px: float
    applied: bool
    note: str = ""
    xy: tuple[float, float] = (0.0, 0.0)  # where the fit puts it, in the fitted camera's world
    #: how it lies (rad, 0 to pi/2 from the x axis: a box cannot tell a yaw from its mirror image)
    yaw: float = 0.0

    @property
    def factor(self) -> float:
        return self.estimate_m / self.catalogue_m

    def to_dict(self) -> dict:
        return {"food": self.food, "box_px": list(self.box_px), "measure": self.measure,
                "estimate_m": round(self.estimate_m, 3), "catalogue_m": self.catalogue_m,
                "factor": round(self.factor, 3), "scale_px_per_m": round(self.scale_px_per_m, 1),
                "references": list(self.references), "residual_px": round(self.residual_px, 1),
                "applied": self.applied, **({"note": self.note} if self.note else {})}

    def render(self) -> str:
        size = f"{self.measure} {self.estimate_m:.3f} m (catalogue {self.catalogue_m:.3f}, x{self.factor:.2f})"
        used = "applied" if self.applied else "not applied"
        return (f"{self.food}: box {list(self.box_px)} px -> {size}, {self.scale_px_per_m:.0f} px/m, from "
                f"{', '.join(self.references)}; {used}" + (f" ({self.note})" if self.note else ""))


# -- the pinhole camera ---------------------------------------------------------------------------
def our_camera(photo: tuple[int, int]) -> CameraGeometry:
    """This kitchen's front camera (world/model/scenery.py) for images of `photo` = (width, height)."""
    pose = look_at(CAMERA_EYE, CAMERA_TARGET)
    focal = 0.5 * photo[1] / math.tan(math.radians(CAMERA_FOVY) / 2)
    return CameraGeometry(pose[:3, 3].copy(), pose[:3, :3].copy(), int(photo[0]), int(photo[1]), focal)


def _camera(photo: tuple[int, int], height: float, pitch: float, focal: float) -> CameraGeometry:
    eye = np.array([CAMERA_EYE[0], CAMERA_EYE[1], TABLE_Z + height])
    ahead = eye + np.array([-math.cos(pitch), 0.0, -math.sin(pitch)])
    pose = look_at(eye, ahead)
    return CameraGeometry(eye, pose[:3, :3].copy(), int(photo[0]), int(photo[1]), focal)


# -- least squares ----------------------------------------------------------------------------------
def _levenberg_marquardt(residual: Callable[[np.ndarray], np.ndarray], start: np.ndarray,
                         iterations: int = 60) -> tuple[np.ndarray, float]:
    """Minimise |residual(p)|^2 from `start`; (p, cost). Forward-difference Jacobian, few parameters."""
    p = np.asarray(start, dtype=float)
    r = residual(p)
    cost = float(r @ r)
    damping = 1e-3
    for _ in range(iterations):
        steps = 1e-6 * np.maximum(1.0, np.abs(p))
        jacobian = np.stack([(residual(p + np.eye(len(p))[i] * steps[i]) - r) / steps[i] for i in range(len(p))], axis=1)
        normal, gradient = jacobian.T @ jacobian, jacobian.T @ r
        improved = False
        while damping < 1e8:
            step = np.linalg.solve(normal + damping * (np.diag(np.diag(normal)) + 1e-9 * np.eye(len(p))), -gradient)
            trial = p + step
            r_trial = residual(trial)
            c_trial = float(r_trial @ r_trial)
            if c_trial < cost:
                improved = cost - c_trial > 1e-9 * max(cost, 1e-12)
                p, r, cost, damping = trial, r_trial, c_trial, max(damping / 3, 1e-9)
                break
            damping *= 4
        if not improved:
            break
    return p, cost


_FAR = 1e4  # the residual of an edge whose points lie behind the camera


def _edge_residuals(predicted: np.ndarray | None, observed: np.ndarray, used: np.ndarray) -> np.ndarray:
    if predicted is None:
        return np.full(int(used.sum()), _FAR)
    return (predicted - observed)[used]


def _edges_used(box: Box) -> np.ndarray:
    """Which of (x0, y0, x1, y1) are real edges, not the photo's border."""
    return np.array([box.xmin > _BORDER, box.ymin > _BORDER, box.xmax < 1 - _BORDER, box.ymax < 1 - _BORDER])


def _pixels(box: Box, photo: tuple[int, int]) -> np.ndarray:
    w, h = photo
    return np.array([box.xmin * w, box.ymin * h, box.xmax * w, box.ymax * h])


def _ground_point(camera: CameraGeometry, u: float, v: float, z: float) -> tuple[float, float]:
    """Where the ray through pixel (u, v) meets the plane at height z (the camera looks down at it)."""
    ray = camera.rotation @ np.array([(u - camera.width / 2) / camera.focal, -(v - camera.height / 2) / camera.focal, -1.0])
    t = (z - camera.position[2]) / ray[2] if ray[2] < -1e-6 else 3.0
    point = camera.position + max(t, 0.1) * ray
    return float(point[0]), float(point[1])


# -- the camera fit -----------------------------------------------------------------------------------
@dataclass
class _Problem:
    photo: tuple[int, int]
    references: list[tuple[str, np.ndarray, np.ndarray]]  # name, observed pixels, edges used
    discs: list[tuple[str, str, np.ndarray, np.ndarray]]  # name, kind, observed, used
    prior: tuple[float, float, float]  # log height, pitch, log focal of our camera

    def camera(self, p: np.ndarray) -> CameraGeometry:
        return _camera(self.photo, math.exp(p[0]), p[1], math.exp(p[2]))

    def residual(self, p: np.ndarray) -> np.ndarray:
        camera = self.camera(p)
        # a weak pull towards our camera (half a pixel of a 1000-pixel-high photo per 0.5 in log height
        # and focal length, per 0.3 rad of pitch): it only decides where the boxes leave it free
        pull = 0.5 * self.photo[1] / 1000
        out = [pull * (p[0] - self.prior[0]) / 0.5, pull * (p[1] - self.prior[1]) / 0.3, pull * (p[2] - self.prior[2]) / 0.5]
        i = 3
        for name, observed, used in self.references:
            points = solid_points(_REFERENCES[name], (p[i], p[i + 1]), TABLE_Z)
            out.extend(_edge_residuals(box_of(camera, points), observed, used))
            i += 2
        for _, kind, observed, used in self.discs:
            points = disc_points(kind, math.exp(p[i + 2]), (p[i], p[i + 1]))
            out.extend(_edge_residuals(box_of(camera, points), observed, used))
            i += 3
        return np.array(out)

    def start(self, height: float, pitch: float, focal: float) -> np.ndarray:
        camera = _camera(self.photo, height, pitch, focal)
        p = [math.log(height), pitch, math.log(focal)]
        for name, observed, _ in self.references:
            sx, sy, sz = _REFERENCES[name]
            x, y = _ground_point(camera, (observed[0] + observed[2]) / 2, observed[3], TABLE_Z + sz)
            p += [x - sx / 2, y]
        for _, _kind, observed, _ in self.discs:
            x, y = _ground_point(camera, (observed[0] + observed[2]) / 2, (observed[1] + observed[3]) / 2, TABLE_Z)
            depth = float(-((np.array([x, y, TABLE_Z]) - camera.position) @ camera.rotation)[2])
            p += [x, y, math.log(max((observed[2] - observed[0]) * depth / focal, 0.02))]
        return np.array(p)

    def data_rms(self, p: np.ndarray, only_references: bool = True) -> float:
        r = self.residual(p)[3:]
        if only_references:
            r = r[: sum(int(u.sum()) for _, _, u in self.references)]
        return float(np.sqrt(np.mean(r * r))) if len(r) else 0.0


def _solve(problem: _Problem, start: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """The best fit from our camera and three other starts (or from `start` alone)."""
    ours = our_camera(problem.photo)
    height = float(ours.position[2] - TABLE_Z)
    pitch = math.atan2(CAMERA_EYE[2] - CAMERA_TARGET[2], CAMERA_EYE[0] - CAMERA_TARGET[0])
    problem.prior = (math.log(height), pitch, math.log(ours.focal))
    starts = [start] if start is not None else [problem.start(height, pitch + dp, ours.focal * f)
                                                for dp, f in ((0.0, 1.0), (0.3, 1.0), (0.0, 0.7), (0.3, 0.7))]
    fits = [_levenberg_marquardt(problem.residual, s) for s in starts]
    return min(fits, key=lambda fit: fit[1])


def _implied_factor(camera: CameraGeometry, name: str, observed: np.ndarray, used: np.ndarray) -> float:
    """How many times this kitchen's size a reference must be to make its box, as `camera` sees it."""
    size = np.array(_REFERENCES[name])

    def residual(p: np.ndarray) -> np.ndarray:
        return _edge_residuals(box_of(camera, solid_points(tuple(size * math.exp(p[2])), (p[0], p[1]), TABLE_Z)),
                               observed, used)

    x, y = _ground_point(camera, (observed[0] + observed[2]) / 2, observed[3], TABLE_Z + size[2])
    p, _ = _levenberg_marquardt(residual, np.array([x - size[0] / 2, y, 0.0]))
    return math.exp(p[2])


def _without(problem: _Problem, p: np.ndarray, name: str) -> tuple[_Problem, np.ndarray]:
    """The problem without reference `name`, and `p` without its parameters."""
    k = [r[0] for r in problem.references].index(name)
    keep = np.r_[0:3 + 2 * k, 3 + 2 * k + 2:len(p)]
    return _Problem(problem.photo, [r for r in problem.references if r[0] != name], problem.discs, problem.prior), p[keep]


def fit_camera(boxes: dict[str, Box], photo: tuple[int, int]) -> CameraFit | None:
    """The camera of a photo from its reference boxes; None without any fixed object's box.

    With three references or more, each is measured by the camera the others give (its size
    free); the one without which the others agree best is left out if it measures more than 25 %
    off this kitchen's size.
    """
    refs = [(n, _pixels(b, photo), _edges_used(b)) for n, b in boxes.items() if n in _REFERENCES]
    discs = [(n, location_kind(n), _pixels(b, photo), _edges_used(b)) for n, b in boxes.items()
             if n not in _REFERENCES and (n.startswith("plate") or n.startswith("bowl"))]
    if not refs:
        return None
    problem = _Problem(photo, refs, discs, (0.0, 0.0, 0.0))
    p, _ = _solve(problem)
    left_out: list[str] = []
    factors: dict[str, float] = {}
    if len(refs) >= 3:
        trials = []
        for name, observed, used in refs:
            fewer, start = _without(problem, p, name)
            q, _ = _solve(fewer, start)
            factors[name] = _implied_factor(fewer.camera(q), name, observed, used)
            trials.append((fewer.data_rms(q), name, fewer, q))
        _, name, fewer, q = min(trials, key=lambda t: t[0])  # the others agree best without it
        if abs(math.log(factors[name])) > math.log(1.25):
            left_out, problem, p = [name], fewer, q
    camera = problem.camera(p)
    i = 3 + 2 * len(problem.references)
    diameters = {name: math.exp(p[i + 3 * k + 2]) for k, (name, _, _, _) in enumerate(problem.discs)}
    places = {name: (float(p[3 + 2 * k]), float(p[4 + 2 * k])) for k, (name, _, _) in enumerate(problem.references)}
    places.update({name: (float(p[i + 3 * k]), float(p[i + 3 * k + 1])) for k, (name, _, _, _) in enumerate(problem.discs)})
    return CameraFit(photo, float(camera.position[2] - TABLE_Z), math.degrees(p[1]), camera.focal,
                     tuple(r[0] for r in problem.references), tuple(left_out), problem.data_rms(p), diameters, factors,
                     places)


def estimate_food(fit: CameraFit, name: str, food: str, location: str, box: Box) -> SizeEstimate:
    """The size of the catalogue food `food` (object `name`) standing on `location`, from its box."""
    camera = fit.camera()
    observed, used = _pixels(box, fit.photo), _edges_used(box)
    surface = surface_of(location)
    shape, size = FOODS[food]
    turns = not (math.isclose(size[0], size[1]))

    def residual(p: np.ndarray) -> np.ndarray:
        points = food_points(food, math.exp(p[2]), (p[0], p[1]), p[3] if turns else 0.0, surface)
        return _edge_residuals(box_of(camera, points), observed, used)

    x, y = _ground_point(camera, (observed[0] + observed[2]) / 2, (observed[1] + observed[3]) / 2, surface)
    best: tuple[np.ndarray, float] | None = None
    for yaw in ((0.0, math.pi / 4, math.pi / 2) if turns else (0.0,)):
        p, cost = _levenberg_marquardt(residual, np.array([x, y, 0.0, yaw]) if turns else np.array([x, y, 0.0]))
        if best is None or cost < best[1]:
            best = (p, cost)
    assert best is not None
    p, cost = best
    factor = math.exp(p[2])
    measure = "length" if shape == "capsule" or max(size) > 1.15 * min(size[:2]) else "diameter"
    catalogue = max(size[:2])
    residual_px = math.sqrt(cost / max(int(used.sum()), 1))
    depth = float(-((np.array([p[0], p[1], surface]) - camera.position) @ camera.rotation)[2])
    note, applied = "", True
    across = min(size[:2]) * factor
    if location in UNKNOWN_HEIGHT:
        note, applied = UNKNOWN_HEIGHT[location], False
    elif across > GRIP_WIDTH >= min(size[:2]):
        note, applied = (f"{across:.3f} m across is wider than this kitchen's gripper takes ({GRIP_WIDTH:.3f} m), yet the "
                         "authors' robots grasped it: the catalogue's size is kept"), False
    elif not PLAUSIBLE[0] <= factor <= PLAUSIBLE[1]:
        note, applied = f"{factor:.2f} times the catalogue's is not believable: the catalogue's size is kept", False
    elif residual_px > MAX_FOOD_RESIDUAL * max(observed[2] - observed[0], observed[3] - observed[1]):
        note, applied = f"its shape does not explain its box ({residual_px:.0f} px off): the catalogue's size is kept", False
    elif not all(used):
        note = "its box is cut off by the photo's border"
    left, top, right, bottom = (int(round(v)) for v in observed)
    return SizeEstimate(name, (left, top, right, bottom), measure, catalogue * factor, catalogue,
                        camera.focal / depth if depth > 0 else 0.0, fit.references, residual_px, applied, note,
                        (float(p[0]), float(p[1])), _folded(p[3]) if turns else 0.0)


def _folded(yaw: float) -> float:
    """A yaw folded into [0, pi/2]: an elongated shape's box is the same turned by pi or mirrored."""
    yaw = yaw % math.pi
    return round(min(yaw, math.pi - yaw), 4)
