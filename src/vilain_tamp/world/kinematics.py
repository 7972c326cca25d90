"""Closed-form forward and inverse kinematics of a UR5e in world coordinates.

The motion level needs every IK branch (shoulder left/right, elbow up/down, wrist flip) in
microseconds and exactly, so we solve the standard DH chain analytically instead of iterating.
World pose = base pose x DH chain x tool offset (flange -> TCP between the finger pads).

IK outline (our own derivation for the standard DH table in robots.py): joint 1 from the wrist
centre p5 = p6 - d6 z6 lying at distance d4 from the base axis; joint 5 from the flange position
along joint 2's axis; joint 6 from the direction of that axis seen in the flange frame; joints
2-4 from the planar two-link problem left in frame 1. Each root is kept only if it lies in the
joint limits; a joint with a +-2pi range is shifted by 2pi towards the reference configuration.
"""

from __future__ import annotations

import math

import numpy as np

from vilain_tamp.world.pose import Floats, inverse
from vilain_tamp.world.robots import ARM_JOINT_LIMITS, TCP_OFFSET, UR5E_DH

__all__ = ["ARM_JOINT_LIMITS", "UR5eKinematics", "dh_transform"]

_TWO_PI = 2.0 * math.pi
_D1, _A2, _A3, _D4, _D5, _D6 = (
    UR5E_DH[0].d,
    UR5E_DH[1].a,
    UR5E_DH[2].a,
    UR5E_DH[3].d,
    UR5E_DH[4].d,
    UR5E_DH[5].d,
)


def dh_transform(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """Standard DH link transform Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def _dh(i: int, theta: float) -> np.ndarray:
    row = UR5E_DH[i]
    return dh_transform(theta, row.d, row.a, row.alpha)


def _wrap(angle: float) -> float:
    """Angle in (-pi, pi]."""
    wrapped = math.fmod(angle + math.pi, _TWO_PI)
    if wrapped <= 0.0:
        wrapped += _TWO_PI
    return wrapped - math.pi


def _clamp_unit(value: float, tol: float = 1e-10) -> float | None:
    """Clamp a cosine/sine that rounding pushed just past +-1; None if really out of range."""
    if value > 1.0:
        return 1.0 if value <= 1.0 + tol else None
    if value < -1.0:
        return -1.0 if value >= -1.0 - tol else None
    return value


class UR5eKinematics:
    """FK/IK of one UR5e mounted at `base` (world <- DH frame 0) with TCP at `tool` (flange <- TCP)."""

    def __init__(
        self,
        base: np.ndarray | None = None,
        tool: np.ndarray | None = None,
        limits: np.ndarray | None = None,
    ) -> None:
        self.base = np.array(np.eye(4) if base is None else base, dtype=float)
        self.tool = np.array(TCP_OFFSET if tool is None else tool, dtype=float)
        self.limits = np.array(ARM_JOINT_LIMITS if limits is None else limits, dtype=float)
        self._base_inv = inverse(self.base)
        self._tool_inv = inverse(self.tool)
        for array in (self.base, self.tool, self.limits):
            array.setflags(write=False)

    # ---------------------------------------------------------------- forward kinematics
    def link_frames(self, q: Floats) -> list[np.ndarray]:
        """World poses of DH frames 0..6 (base, then one per joint; frame 6 is the flange)."""
        frames = [self.base]
        T = self.base
        for i in range(6):
            T = T @ _dh(i, float(q[i]))
            frames.append(T)
        return frames

    def flange(self, q: Floats) -> np.ndarray:
        """World pose of the tool flange (DH frame 6)."""
        T = self.base
        for i in range(6):
            T = T @ _dh(i, float(q[i]))
        return T

    def fk(self, q: Floats) -> np.ndarray:
        """World pose of the TCP (between the finger pads; z = approach, y = closing axis)."""
        return self.flange(q) @ self.tool

    def within_limits(self, q: Floats, tol: float = 1e-12) -> bool:
        """True if every joint lies inside the limits."""
        qa = np.asarray(q, dtype=float)
        return bool(np.all(qa >= self.limits[:, 0] - tol) and np.all(qa <= self.limits[:, 1] + tol))

    # ---------------------------------------------------------------- inverse kinematics
    def ik(self, T: np.ndarray, q_ref: Floats | None = None) -> list[np.ndarray]:
        """All joint solutions (at most 8) putting the TCP at world pose `T`, within limits.

        Each joint of a solution is the representative (angle + 2 pi k) closest to `q_ref`
        (default: all zeros, i.e. angles in (-pi, pi]) that lies inside the limits. Solutions are
        sorted by distance to `q_ref`, then lexicographically. Unreachable poses give [].
        """
        ref = np.zeros(6) if q_ref is None else np.asarray(q_ref, dtype=float)
        T06 = self._base_inv @ np.asarray(T, dtype=float) @ self._tool_inv
        raw = self._ik_flange(T06, float(ref[5]))
        if not raw:
            return []
        Q = np.array(raw)
        # Verify every branch at once; polish the rare ones that rounding near a singularity spoilt.
        err = np.max(np.abs(_flange_batch(Q)[:, :3, :] - T06[:3, :]), axis=(1, 2))
        rows = []
        for q, e in zip(Q, err):
            if e > 1e-11:
                q = self._polish(q, T06)
                if q is None:
                    continue
            rows.append(q)
        if not rows:
            return []
        chosen = _nearest_in_limits(np.array(rows), ref, self.limits)
        chosen = chosen[~np.isnan(chosen[:, 0])]
        if len(chosen) > 1:
            # drop duplicates (a wrist singularity makes two branches coincide)
            diff = np.max(np.abs(chosen[:, None, :] - chosen[None, :, :]), axis=2)
            keep = [i for i in range(len(chosen)) if not np.any(diff[i, :i] < 1e-9)]
            chosen = chosen[keep]
            dist = np.round(np.linalg.norm(chosen - ref, axis=1), 12)
            rounded = np.round(chosen, 12)
            order = np.lexsort(tuple(rounded[:, j] for j in range(5, -1, -1)) + (dist,))
            chosen = chosen[order]
        return list(chosen)

    def _ik_flange(self, T06: np.ndarray, theta6_free: float) -> list[list[float]]:
        """Raw analytic branches for a flange pose in the base frame (angles wrapped)."""
        p6 = T06[:3, 3]
        z6 = T06[:3, 2]
        p5 = p6 - _D6 * z6
        r = math.hypot(p5[0], p5[1])
        if r < abs(_D4) or r == 0.0:
            return []
        phi = math.atan2(p5[1], p5[0])
        psi = math.asin(_D4 / r)
        out: list[list[float]] = []
        for theta1 in (phi + psi, phi + math.pi - psi):
            s1, c1 = math.sin(theta1), math.cos(theta1)
            c5 = _clamp_unit((p6[0] * s1 - p6[1] * c1 - _D4) / _D6)
            if c5 is None:
                continue
            acos5 = math.acos(c5)
            # joint-2 axis (z1) seen in the flange frame is (s5 c6, -s5 s6, c5)
            wx = T06[0, 0] * s1 - T06[1, 0] * c1
            wy = T06[0, 1] * s1 - T06[1, 1] * c1
            T1_6 = _dh_inverse(0, theta1) @ T06
            for theta5 in (acos5, -acos5):
                s5 = math.sin(theta5)
                theta6 = theta6_free if abs(s5) < 1e-10 else math.atan2(-wy / s5, wx / s5)
                T14 = T1_6 @ _dh_inverse(5, theta6) @ _dh_inverse(4, theta5)
                px, py = T14[0, 3], T14[1, 3]
                c3 = _clamp_unit((px * px + py * py - _A2 * _A2 - _A3 * _A3) / (2.0 * _A2 * _A3))
                if c3 is None:
                    continue
                acos3 = math.acos(c3)
                theta234 = math.atan2(T14[1, 0], T14[0, 0])
                for theta3 in (acos3, -acos3):
                    s3 = math.sin(theta3)
                    theta2 = math.atan2(py, px) - math.atan2(_A3 * s3, _A2 + _A3 * c3)
                    theta4 = theta234 - theta2 - theta3
                    out.append([_wrap(v) for v in (theta1, theta2, theta3, theta4, theta5, theta6)])
        return out

    def _polish(self, q: np.ndarray, T06: np.ndarray) -> np.ndarray | None:
        """Remove rounding error of a branch near a singularity with Gauss-Newton steps."""
        for _ in range(6):
            F = self._base_inv @ self.flange(q)
            err = _pose_error(F, T06)
            if float(np.max(np.abs(err))) < 1e-13:
                break
            step, *_ = np.linalg.lstsq(self._jacobian(q), err, rcond=None)
            q = q + step
        F = self._base_inv @ self.flange(q)
        if float(np.max(np.abs(F[:3, :] - T06[:3, :]))) < 1e-11:
            return np.array([_wrap(v) for v in q])
        return None

    def _jacobian(self, q: np.ndarray) -> np.ndarray:
        """Geometric Jacobian of the flange in the base frame (rows: linear, angular)."""
        T = np.eye(4)
        origins = [T[:3, 3].copy()]
        axes = [T[:3, 2].copy()]
        for i in range(6):
            T = T @ _dh(i, float(q[i]))
            origins.append(T[:3, 3].copy())
            axes.append(T[:3, 2].copy())
        p_end = origins[-1]
        J = np.zeros((6, 6))
        for i in range(6):
            J[:3, i] = np.cross(axes[i], p_end - origins[i])
            J[3:, i] = axes[i]
        return J


def _dh_inverse(i: int, theta: float) -> np.ndarray:
    """Inverse of link i's DH transform, written out (R^T, -R^T p)."""
    row = UR5E_DH[i]
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(row.alpha), math.sin(row.alpha)
    return np.array(
        [
            [ct, st, 0.0, -row.a],
            [-st * ca, ct * ca, sa, -row.d * sa],
            [st * sa, -ct * sa, ca, -row.d * ca],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


_D = np.array([row.d for row in UR5E_DH])
_A = np.array([row.a for row in UR5E_DH])
_CA = np.array([math.cos(row.alpha) for row in UR5E_DH])
_SA = np.array([math.sin(row.alpha) for row in UR5E_DH])


def _flange_batch(Q: np.ndarray) -> np.ndarray:
    """Flange poses in the base frame for a batch of configurations, shape (n, 4, 4)."""
    n = Q.shape[0]
    c, s = np.cos(Q), np.sin(Q)
    A = np.zeros((n, 6, 4, 4))
    A[:, :, 0, 0] = c
    A[:, :, 0, 1] = -s * _CA
    A[:, :, 0, 2] = s * _SA
    A[:, :, 0, 3] = _A * c
    A[:, :, 1, 0] = s
    A[:, :, 1, 1] = c * _CA
    A[:, :, 1, 2] = -c * _SA
    A[:, :, 1, 3] = _A * s
    A[:, :, 2, 1] = _SA
    A[:, :, 2, 2] = _CA
    A[:, :, 2, 3] = _D
    A[:, :, 3, 3] = 1.0
    T = A[:, 0]
    for i in range(1, 6):
        T = T @ A[:, i]
    return T


def _nearest_in_limits(Q: np.ndarray, ref: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """Shift each joint by 2 pi k to the representative nearest `ref` inside the limits.

    Rows with a joint that has no representative inside the limits become NaN.
    """
    lo, hi = limits[:, 0] - 1e-12, limits[:, 1] + 1e-12
    C = Q + _TWO_PI * np.round((ref - Q) / _TWO_PI)
    C = np.where(C > hi, C - _TWO_PI, C)
    C = np.where(C < lo, C + _TWO_PI, C)
    bad = np.any((C < lo) | (C > hi), axis=1)
    C[bad] = np.nan
    return C


def _pose_error(F: np.ndarray, T: np.ndarray) -> np.ndarray:
    """6-vector (position, small-angle rotation) taking F to T, both in the same frame."""
    dp = T[:3, 3] - F[:3, 3]
    R = T[:3, :3] @ F[:3, :3].T
    dw = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return np.concatenate([dp, dw])
