"""Execution of verified plans in MuJoCo physics (DESIGN.md section 8, paper Section V-D).

- `trajectory`: a solution's segments as per-action programmes (motions, gripper commands, events, skills);
- `timing`: Ruckig time parameterization within the UR5e's joint limits;
- `physics_model`: the scene's kitchen with position-controlled arms, actuated fingers, free bodies;
- `simulator`: stepping, tracking, grippers, the grasp assist (only with both fingers on the object);
- `effects`: expected effects and goals judged (what the camera reads and the belief built from it
  are perception's: perception/pose_reading.py, perception/belief.py);
- `segmentation`: (A) trackable motions and (B) skills; `executor`: adaptive execution;
- `disturb`: seeded disturbances; `records`: what an execution did; `video`: MP4 / GIF.
"""

from vilain_tamp.execution.disturb import Disturbances, parse_disturbances
from vilain_tamp.execution.executor import ExecutionSettings, Executor, execute_plan
from vilain_tamp.execution.records import ExecutionRecord
from vilain_tamp.execution.segmentation import segment_plan

__all__ = ["Disturbances", "ExecutionRecord", "ExecutionSettings", "Executor", "execute_plan",
           "parse_disturbances", "segment_plan"]
