"""TAMP: sequence-before-satisfy over the symbolic and the motion level.

`solve.solve(domain, problem, scene, budget)` is the paper's TAMP(P): Fast Downward finds a plan
skeleton, the task constructor plans its motions, and a failure at either level comes back as
structured feedback. (The function is not re-exported here because it shares its name with
its module: use `vilain_tamp.solve`, or `from vilain_tamp.tamp.solve import solve`.) The
grounding modules relate symbols to geometry: `facts` (a scene's objects and initial facts),
`reachability` (the true `CanNotReach` facts, and the ground-truth problem a scene implies),
`end_state` (the goal judged in the world a solution ends in). Names are imported on first use.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    "KitchenCache": ".solve",
    "TampBudget": ".solve",
    "TampResult": ".solve",
    "realise_plan": ".solve",
    "scene_facts": ".facts",
    "scene_objects": ".facts",
    "ground_truth_problem": ".reachability",
    "ReachCheck": ".reachability",
    "cannot_reach_facts": ".reachability",
    "check_reach": ".reachability",
    "goal_violations": ".end_state",
    "task_planner_feedback": ".task_feedback",
    "unknown_objects_feedback": ".task_feedback",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
