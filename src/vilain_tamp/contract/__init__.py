"""The records every layer shares: failures, feedback and their kinds, the phases of an action,
what a failed stage measured (`FitMeasure`, `StateMismatch`) and what is wrong with a problem
(`Issue`),
a TAMP call's statistics and where the poses it planned on were perceived (`PerceivedPose`),
why corrective planning stopped, the inputs of an episode
(`EpisodeSpec`), a world state as plain data (`WorldSnapshot`, the moment of a failure), as enums and dataclasses with symbolic fields, and the environment fingerprint
every record names (`environment_probe.current_environment()` collects this process's).

`motion` writes failures and feedback, `tamp` adds the task planner's, `interpreter` reads them to
revise a problem, `execution` adds its own, `pipeline` stores them. Keeping the vocabulary here,
below all of them, means none of them has to import another to speak it. This package imports
nothing of vilain_tamp but `errors`.
"""

from vilain_tamp.contract.environment import EnvironmentFingerprint
from vilain_tamp.contract.episode import EpisodeSpec
from vilain_tamp.contract.failures import Failure, FailureKind, Part, Phase, collision_comment
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.contract.issues import Issue
from vilain_tamp.contract.measures import FitMeasure, Pose, StateMismatch
from vilain_tamp.contract.perceived_pose import PerceivedPose
from vilain_tamp.contract.skills import ExecutionClass, Role, SkillDeclaration
from vilain_tamp.contract.stats import ActionStats, Stats
from vilain_tamp.contract.stop import Stop, StopKind
from vilain_tamp.contract.world_snapshot import HeldObject, WorldSnapshot

__all__ = [
    "ActionStats",
    "EnvironmentFingerprint",
    "EpisodeSpec",
    "ExecutionClass",
    "Failure",
    "FailureKind",
    "Feedback",
    "FeedbackKind",
    "FeedbackSource",
    "FitMeasure",
    "HeldObject",
    "Part",
    "PerceivedPose",
    "Phase",
    "Pose",
    "Issue",
    "Role",
    "SkillDeclaration",
    "StateMismatch",
    "Stats",
    "Stop",
    "StopKind",
    "WorldSnapshot",
    "collision_comment",
]
