"""Feedback from the task level (validation and Fast Downward) and from grounding.

The same `Feedback` type as the motion level's, so the reviser reads one kind of record: the
first layer of the paper's two-layer feedback (syntax errors, unsolvable problem, time-out).
"""

from __future__ import annotations

from typing import Any

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.symbolic.issues import render_issues
from vilain_tamp.symbolic.planner import PlannerResult

_ADVICE = {
    "unsolvable": (
        "No sequence of actions reaches the goal from the initial state. Look for facts that "
        "contradict each other or block every way to the goal (for example CanNotReach facts "
        "that leave no robot able to act, or a location wrongly marked as occupied), and for "
        "facts that are missing from the initial state."
    ),
    "timeout": "The planner ran out of time before it found a plan or proved there is none.",
    "error": "The planner failed for a reason unrelated to the problem's logic.",
}


def task_planner_feedback(result: PlannerResult) -> Feedback:
    """Feedback for a problem Fast Downward did not solve (or that did not validate)."""
    if result.status == "invalid_input":
        issues = render_issues(result.issues, "problem.pddl")
        return Feedback(
            source=FeedbackSource.TASK_PLANNER,
            kind=FeedbackKind.INVALID_PROBLEM,
            summary="Problems found in the PDDL problem:\n" + issues,
            trace="",
            message=(
                "Task planning has failed: the PDDL problem is not valid for the domain, so the "
                f"planner was not run. {len(result.issues)} problem(s) must be fixed:\n" + issues
            ),
            issues=tuple(result.issues),
            details={"status": result.status},
        )
    advice = _ADVICE.get(result.status, "")
    code = f" (exit code {result.exit_code}: {result.exit_meaning})" if result.exit_code is not None else ""
    return Feedback(
        source=FeedbackSource.TASK_PLANNER,
        kind=FeedbackKind(result.status),
        summary=f"Fast Downward status: {result.status}{code}",
        trace="",
        message=f"Task planning has failed: {result.status}{code}. {advice}".strip(),
        details={"status": result.status, "exit_code": result.exit_code, "exit_meaning": result.exit_meaning,
                 **({"limit": result.limit} if result.limit else {})},
    )


def unknown_objects_feedback(missing: list[tuple[int, str, str]], steps_text: list[str]) -> Feedback:
    """Grounding failure: the plan names objects or locations the scene does not have.

    `missing` holds (step index 1-based, action text, object name).
    """
    lines = [f"step {i} ({text}) names '{name}', which does not exist in the scene" for i, text, name in missing]
    names = sorted({name for _, _, name in missing})
    trace = "\n".join(f" {i}) {t}" + (" [FAILURE]" if i == missing[0][0] else "") for i, t in enumerate(steps_text, 1))
    return Feedback(
        source=FeedbackSource.GROUNDING,
        kind=FeedbackKind.UNKNOWN_OBJECT,
        summary="Objects of the plan that the scene does not have:\n" + "\n".join(lines),
        trace=trace,
        message=(
            "Motion planning could not start: the plan refers to "
            + ", ".join(f"'{n}'" for n in names)
            + ", which the scene does not contain. Use only objects and locations that are really there."
        ),
        failed_step=missing[0][0],
        objects=tuple(names),
        reason=FailureKind.UNKNOWN_OBJECT,
        unknown_objects=tuple(names),
    )


def undeclared_skill_feedback(steps: list[tuple[Any, Any]], steps_text: list[str]) -> Feedback:
    """The plan uses a domain action no skill realises, or one whose skill declares other
    parameters (`steps`: the step refs with their spec or None). A configuration error of the
    user's domain and skills, reported as motion feedback so the episode keeps its record."""
    lines = []
    for ref, spec in steps:
        if spec is None:
            lines.append(f"step {ref.index} ({ref.text()}): no skill is declared for the action '{ref.action}'")
        else:
            lines.append(f"step {ref.index} ({ref.text()}): the skill of '{ref.action}' takes {len(spec.parameters)} "
                         f"arguments ({', '.join(spec.parameters)}), the step has {len(ref.args)}")
    first = steps[0][0].index
    trace = "\n".join(f" {i}) {t}" + (" [FAILURE]" if i == first else "") for i, t in enumerate(steps_text, 1))
    actions = sorted({ref.action for ref, _ in steps})
    return Feedback(
        source=FeedbackSource.MOTION,
        kind=FeedbackKind.UNDECLARED_SKILL,
        summary="Actions the motion level cannot realise:\n" + "\n".join(lines),
        trace=trace,
        message=("Motion planning could not start: the domain's action " + ", ".join(f"'{a}'" for a in actions)
                 + " has no matching skill, so no motion can realise it (declare one with vilain_tamp.register_skill; "
                 "docs/adding-a-skill.md)."),
        failed_step=first,
        failed_action=steps[0][0].action,
        reason=FailureKind.UNDECLARED_SKILL,
        details={"undeclared": lines},
    )
