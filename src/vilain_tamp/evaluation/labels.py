"""Human names for tasks and settings in figures and tables, matching the paper's wording."""

from __future__ import annotations

TASK_LABELS = {
    "pick_and_place": "Pick and Place",
    "pick_obstacle_dual": "Pick Obstacle Dual",
    "pick_obstacle_single": "Pick Obstacle Single",
    "slice_food": "Slice Food",
    "slice_and_serve": "Slice and Serve",
    "reachability": "Reachability",
    "overall": "Overall",
}
METHOD_LABELS = {"vilain-tamp": "ViLaIn-TAMP", "baseline": "Baseline"}
MODE_LABELS = {
    "nonexistent_object": "(1) non-existing object/location",
    "manipulation_planning": "(2) manipulation planning failure",
    "task_planning": "(3) task planning failure",
    "wrong_goal": "(4) plan found, wrong goal",
}


def task_label(task: str) -> str:
    return TASK_LABELS.get(task, task)


def percent(value: float) -> str:
    """A fraction as the tables write it: 0.905 -> "90.5"."""
    return f"{100 * value:.1f}"


RULES_LABEL = "rules, true state"


def method_label(method: str, interpreter: str, icl: int, show_icl: bool, model: str = "") -> str:
    """E.g. "ViLaIn-TAMP (rules, true state)", "Baseline (vilain, ICL=1)" or, in a model study,
    "ViLaIn-TAMP (vilain, gpt-4o)". The rules interpreter reads the scene's true state (an oracle for
    perception), and every label of its rows says so, so they never pass for a model's."""
    name = METHOD_LABELS.get(method, method)
    extra = (RULES_LABEL if interpreter == "rules" else interpreter) if method != "baseline" else "model"
    if model:
        extra += f", {model}"
    if show_icl:
        extra += f", ICL={icl}"
    return f"{name} ({extra})"


def cp_label(max_cp: int) -> str:
    """The paper's names: No-CP for N_CP,max = 0, CP with the number of rounds otherwise."""
    return "No-CP" if max_cp == 0 else f"CP (N={max_cp})"
