"""The kitchen world: scene files, the MuJoCo model, UR5e kinematics, collision checks, camera.

Modules (one idea each): `pose` (4x4 transforms), `scene` (scene files), `robots` (what a UR5e
with gripper is), `kinematics` (closed-form FK/IK), `model` (MjSpec build), `state` (immutable
WorldState), `collision` (checker and allowed-collision matrix), `gl` (offscreen GL backend),
`mjsync` (a WorldState written into MuJoCo's MjData), `camera` (observations: RGB, depth,
segmentation, boxes), `annotate` (boxes drawn on images).

Importing this package sets MUJOCO_GL=egl when it is unset, before anything imports MuJoCo's
rendering, so offscreen rendering works without a display.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
