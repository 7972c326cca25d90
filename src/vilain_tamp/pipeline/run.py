"""Algorithm 1 (ViLaIn-TAMP planning): initial problem, TAMP, then up to N_CP,max revisions.

The baseline (VLM-as-a-planner) runs the same loop on action sequences instead of problems.
A model call that fails (`ModelError`) ends the episode with the outcome `model_unavailable`: the
attempts before it are kept, a last attempt holds the calls of the failed interpretation, its
time and feedback from the source "model", and `stop` says which request failed and why.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any, Callable

from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import History, Interpretation, Interpreter, Observation
from vilain_tamp.models.base import ModelError
from vilain_tamp.contract.feedback import Feedback, FeedbackSource
from vilain_tamp.contract.stats import Stats
from vilain_tamp.contract.stop import Stop, StopKind
from vilain_tamp.motion.feedback import with_perceived
from vilain_tamp.pipeline.episode import Attempt, EpisodeRecord, EpisodeSpec
from vilain_tamp.pipeline.failure_modes import (
    MODEL_UNAVAILABLE,
    classify_failure,
    model_unavailable_feedback,
    model_unavailable_stop,
)
from vilain_tamp.symbolic.compare import compare_problems
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge, load_knowledge
from vilain_tamp.symbolic.plans import PlanStep, validate_plan
from vilain_tamp.symbolic.problem import parse_problem
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, TampResult, realise_plan, solve
from vilain_tamp.world.scene import to_dict as scene_to_dict

Progress = Callable[[Attempt], None]


def _interpreter_feedback(interpretation: Interpretation) -> Feedback:
    """An interpreter that could not produce a problem reports it as task-planner feedback."""
    return Feedback(
        source="task_planner",
        kind="invalid_problem",
        summary=f"The interpreter produced no usable problem: {interpretation.error}",
        trace="",
        message=f"Task planning has failed: no valid PDDL problem was produced ({interpretation.error}).",
        details={"issues": [], "interpreter_error": interpretation.error},
    )


def _tamp(domain: Domain, text: str, spec: EpisodeSpec, budget: TampBudget, cache: KitchenCache,
          interpretation: Interpretation) -> TampResult:
    if interpretation.error and not text.strip():
        return TampResult(False, (), (), _interpreter_feedback(interpretation), Stats(tp_attempts=1))
    if spec.planning is None:
        return solve(domain, text, spec.scene, budget, cache=cache)
    result = solve(domain, text, spec.planning.scene, budget, cache=cache, perceived=spec.planning.sentences())
    poses = tuple(pose.to_dict() for pose in spec.planning.poses.values())
    return replace(result, stats=replace(result.stats, perceived_poses=poses))


def _attempt(index: int, interpretation: Interpretation, result: TampResult) -> Attempt:
    return Attempt(
        index=index,
        problem_text=interpretation.problem_text,
        plan=[str(s) for s in result.plan],
        success=result.success,
        feedback=result.feedback,
        notes=list(interpretation.notes),
        interpreter_error=interpretation.error,
        model_calls=list(interpretation.model_calls),
        time={
            "model_s": round(interpretation.model_time_s, 6),
            "task_planning_s": float(result.stats.task_planning_s),
            "motion_planning_s": float(result.stats.motion_planning_s),
        },
        stats=result.stats,
    )


def _defaults(domain, knowledge, budget, cache, seed):
    return (domain or load_domain(), knowledge or load_knowledge(), budget or TampBudget(seed=seed),
            cache or KitchenCache())


def run_episode(
    interpreter: Interpreter,
    spec: EpisodeSpec,
    *,
    max_cp: int = 3,
    seed: int = 0,
    budget: TampBudget | None = None,
    domain: Domain | None = None,
    knowledge: DomainKnowledge | None = None,
    image_png: bytes | None = None,
    progress: Progress | None = None,
    cache: KitchenCache | None = None,
    perceive: Callable[[Any], EpisodeSpec] | None = None,
) -> EpisodeRecord:
    """Run Algorithm 1 for one instruction in one scene and return the episode record.

    `perceive`, given the boxes the interpreter detected (`EpisodeContext.data["boxes"]`), returns
    the spec planning on the poses perceived from them (`--poses perceived` with a model)."""
    domain, knowledge, budget, cache = _defaults(domain, knowledge, budget, cache, seed)
    began = time.perf_counter()
    observation = Observation(image_png=image_png, scene=spec.scene, robots=spec.robots)

    try:
        initial = interpreter.initial(spec.instruction, observation, knowledge)
    except ModelError as error:
        return _unavailable_at_start(interpreter.name, "vilain-tamp", spec, error, max_cp, seed, began, domain, progress)
    history = History()
    # the episode's context from INITIAL (an interpreter that sets none gets the default one)
    context = initial.context or interpreter.resume(spec.instruction, observation, knowledge, initial.problem_text)
    if perceive is not None and context.data.get("boxes"):  # plan where the model saw the objects
        spec = perceive(context.data["boxes"])

    def revise(feedback: Feedback) -> Interpretation:
        nonlocal history
        revised = interpreter.revise(context, feedback, history)
        history = history.appended(revised.problem_text, feedback)  # H_P and H_E of Algorithm 1
        return revised

    def tamp(interpretation: Interpretation) -> TampResult:
        return _tamp(domain, interpretation.problem_text, spec, budget, cache, interpretation)

    attempts, result, last, stop = _corrective_loop(initial, revise, tamp, _attempt, max_cp, progress,
                                                    key=_problem_key(domain))
    return _with_solution(_finish(interpreter.name, "vilain-tamp", spec, attempts, result, max_cp, seed, began, domain,
                                  final_problem_text=last.problem_text, stop=stop), result, spec, cache)


def _corrective_loop(first: Any, revise: Callable[[Feedback], Any], realise: Callable[[Any], TampResult],
                     record: Callable[[int, Any, TampResult], Attempt], max_cp: int,
                     progress: Progress | None, key: Callable[[Any], Any] | None = None,
                     ) -> tuple[list[Attempt], TampResult, Any, Stop | None]:
    """Algorithm 1's loop: realise a proposal; while it fails and rounds remain, revise and retry.

    A proposal is a problem (ViLaIn-TAMP) or a plan (the baseline); the loop does not care. A
    revision that brings back a proposal already tried is not planned again: its earlier result
    is the round's answer (a reviser may withdraw a fact and try the next one from there). The
    loop stops early, with the reason as data, when retrying cannot help: the interpreter says
    the task is infeasible as instructed; a revision changes nothing, or brings the same proposal
    back a second time; or three attempts in a row fail at the same step for the same cause
    (`no_progress`). `key` makes proposals comparable (None: never compared).
    """
    proposal = first
    result = realise(proposal)
    attempts = [record(0, proposal, result)]
    tried: dict[Any, tuple[int, TampResult]] = {}
    returns: dict[Any, int] = {}

    def remember(index: int, candidate: Any, outcome: TampResult) -> None:
        k = _key(key, candidate)
        if k is not None:
            tried.setdefault(k, (index, outcome))

    remember(0, proposal, result)
    stop: Stop | None = None
    if progress:
        progress(attempts[-1])
    while not result.success and len(attempts) - 1 < max_cp:
        assert result.feedback is not None  # every failed TAMP call carries feedback
        try:
            revised = revise(result.feedback)
        except ModelError as error:  # no revision can fix an endpoint: the episode ends here
            stop = model_unavailable_stop(error, len(attempts) - 1)
            attempts.append(_unavailable_attempt(len(attempts), error))
            if progress:
                progress(attempts[-1])
            break
        infeasible = getattr(revised, "infeasible", None)
        k = _key(key, revised)
        if infeasible:  # the interpreter says retrying cannot help
            stop = Stop(StopKind.INFEASIBLE, infeasible, len(attempts) - 1)
        elif k is not None and k == _key(key, proposal):
            stop = Stop(StopKind.NO_PROGRESS, "the revision changes nothing", len(attempts) - 1)
        elif k is not None and k in tried and returns.get(k, 0) >= 1:
            stop = Stop(StopKind.NO_PROGRESS,
                        f"the revision brings back the proposal of attempt {tried[k][0]} a second time", len(attempts) - 1)
        if stop is not None:
            attempts[-1].notes.extend(list(getattr(revised, "notes", [])) + [f"corrective planning stopped: {stop.message}"])
            break
        proposal = revised
        if k is not None and k in tried:  # seen before: its answer is known, no need to plan it again
            returns[k] = returns.get(k, 0) + 1
            earlier, result = tried[k]
            attempt = record(len(attempts), proposal, result)
            attempt.notes.append(f"the same proposal as attempt {earlier}: its result is reused, not planned again")
            attempt.stats = replace(attempt.stats, tp_attempts=0, mp_attempts=0, task_planning_s=0.0,
                                    motion_planning_s=0.0, reused_attempt=earlier)
            attempt.time = {**attempt.time, "task_planning_s": 0.0, "motion_planning_s": 0.0}
        else:
            result = realise(proposal)
            attempt = record(len(attempts), proposal, result)
            remember(len(attempts), proposal, result)
        attempts.append(attempt)
        if progress:
            progress(attempts[-1])
        causes = [_cause(a.feedback) for a in attempts[-3:]]
        if not result.success and len(causes) == 3 and causes[0] is not None and len(set(causes)) == 1:
            cause = causes[0]
            stop = Stop(StopKind.NO_PROGRESS, f"three attempts in a row failed at '{cause[0]}' for the same reason "
                                              f"({cause[1]}{', ' + ' - '.join(cause[2]) if cause[2] else ''})",
                        len(attempts) - 1)
            attempts[-1].notes.append(f"corrective planning stopped: {stop.message}")
            break
    return attempts, result, proposal, stop


def _key(key: Callable[[Any], Any] | None, proposal: Any) -> Any:
    """The proposal's comparison key; None (never equal to another) for a proposal that carries
    an error, since two failures to produce anything are not the same answer."""
    if key is None or getattr(proposal, "error", None):
        return None
    return key(proposal)


def _cause(feedback: Feedback | None) -> tuple[str, str, tuple[str, ...]] | None:
    """What a motion failure is: the failed step, the reason and the pair (None for other feedback)."""
    if feedback is None or feedback.source is not FeedbackSource.MOTION or feedback.failed_action is None:
        return None
    robot = feedback.details.get("step_robot") or feedback.robot or ""
    step = " ".join([feedback.failed_action, str(robot), *feedback.objects])
    return step, str(feedback.reason), tuple(feedback.collision or ())


def _problem_key(domain: Domain) -> Callable[[Any], Any]:
    """Proposals (interpretations) compared by their problem's objects, facts and goal."""
    def key(interpretation: Any) -> Any:
        parsed = parse_problem(interpretation.problem_text, domain)
        if parsed.problem is None:
            return ("text", interpretation.problem_text)
        p = parsed.problem
        return (frozenset(p.objects.items()), frozenset(p.init), frozenset(map(str, p.goal)))
    return key


def _unavailable_attempt(index: int, error: ModelError) -> Attempt:
    """The attempt a failed model call ended: its calls and time, no problem, feedback from "model"."""
    return Attempt(
        index=index,
        problem_text="",
        plan=[],
        success=False,
        feedback=model_unavailable_feedback(error),
        notes=[],  # the feedback says it
        interpreter_error=str(error),
        model_calls=list(getattr(error, "model_calls", None) or []),
        time={"model_s": round(float(getattr(error, "model_time_s", 0.0) or 0.0), 6), "task_planning_s": 0.0,
              "motion_planning_s": 0.0},
        stats=Stats(),
    )


def _unavailable_at_start(interpreter_name: str, method: str, spec: EpisodeSpec, error: ModelError, max_cp: int,
                          seed: int, began: float, domain: Domain, progress: Progress | None) -> EpisodeRecord:
    attempts = [_unavailable_attempt(0, error)]
    if progress:
        progress(attempts[0])
    return _finish(interpreter_name, method, spec, attempts, TampResult(False, (), (), None), max_cp, seed, began,
                   domain, final_problem_text=None, stop=model_unavailable_stop(error, -1))


def _finish(interpreter_name: str, method: str, spec: EpisodeSpec, attempts: list[Attempt], result: TampResult,
            max_cp: int, seed: int, began: float, domain: Domain, final_problem_text: str | None,
            stop: Stop | None = None) -> EpisodeRecord:
    plan_found = result.success
    goal_reached: bool | None = None
    check: dict[str, Any] | None = None
    quality: dict[str, Any] | None = None
    if spec.ground_truth is not None:
        if plan_found:
            validation = validate_plan(domain, spec.ground_truth, result.plan)
            goal_reached = validation.valid and validation.goal_reached
            check = validation.to_dict()
        if final_problem_text is not None:
            parsed = parse_problem(final_problem_text, domain)
            if parsed.problem is not None:
                steps = result.plan if plan_found else None
                quality = compare_problems(parsed.problem, spec.ground_truth, steps, domain).to_dict()
    success = plan_found and (goal_reached is not False)
    times = {
        "total_s": round(time.perf_counter() - began, 6),
        "model_s": round(sum(a.time["model_s"] for a in attempts), 6),
        "task_planning_s": round(sum(a.time["task_planning_s"] for a in attempts), 6),
        "motion_planning_s": round(sum(a.time["motion_planning_s"] for a in attempts), 6),
    }
    last_feedback = attempts[-1].feedback
    unavailable = stop is not None and stop.kind is StopKind.MODEL_UNAVAILABLE
    return EpisodeRecord(
        instruction=spec.instruction,
        interpreter=interpreter_name,
        method=method,
        max_cp=max_cp,
        seed=seed,
        success=success,
        plan_found=plan_found,
        goal_reached_on_ground_truth=goal_reached,
        plan=[str(s) for s in result.plan] if plan_found else [],
        attempts=attempts,
        tp_attempts=sum(a.stats.tp_attempts for a in attempts),
        mp_attempts=sum(a.stats.mp_attempts for a in attempts),
        time=times,
        task=spec.task,
        problem_id=spec.problem_id,
        robots=list(spec.robots) if spec.robots else None,
        scene_source=spec.scene_source,
        scene=scene_to_dict(spec.scene),
        ground_truth_check=check,
        problem_quality=quality,
        failure_mode=MODEL_UNAVAILABLE if unavailable else classify_failure(success, plan_found, goal_reached,
                                                                            last_feedback),
        error=stop.message if stop is not None and unavailable else None,
        stop=stop,
    )


def run_baseline_episode(
    planner: Any,
    spec: EpisodeSpec,
    *,
    max_cp: int = 3,
    seed: int = 0,
    budget: TampBudget | None = None,
    domain: Domain | None = None,
    knowledge: DomainKnowledge | None = None,
    image_png: bytes | None = None,
    progress: Progress | None = None,
    cache: KitchenCache | None = None,
) -> EpisodeRecord:
    """The VLM-as-a-planner baseline in the same corrective loop: plans in, motion feedback out."""
    domain, knowledge, budget, cache = _defaults(domain, knowledge, budget, cache, seed)
    began = time.perf_counter()
    observation = Observation(image_png=image_png, scene=spec.scene, robots=spec.robots)
    from vilain_tamp.interpreter.baseline import PlanHistory

    try:
        initial = planner.initial_plan(spec.instruction, observation, knowledge)
    except ModelError as error:
        return _unavailable_at_start(getattr(planner, "name", "baseline"), "baseline", spec, error, max_cp, seed, began,
                                     domain, progress)
    history = PlanHistory()

    def revise(feedback: Feedback) -> Any:
        nonlocal history
        revised = planner.revise_plan(initial.context, feedback, history)
        history = history.appended(revised.steps, feedback)
        return revised

    attempts, result, _, stop = _corrective_loop(initial, revise, lambda p: _realise(p, spec, budget, cache),
                                                 _plan_attempt, max_cp, progress,
                                                 key=lambda p: tuple((s.action, tuple(s.args)) for s in p.steps))
    return _with_solution(_finish(getattr(planner, "name", "baseline"), "baseline", spec, attempts, result, max_cp,
                                  seed, began, domain, final_problem_text=None, stop=stop), result, spec, cache)


def _with_solution(record: EpisodeRecord, result: TampResult, spec: EpisodeSpec, cache: KitchenCache) -> EpisodeRecord:
    """The record holding its verified solution's trajectories (written beside it by `write`)."""
    if record.plan_found and result.trajectories:
        from vilain_tamp.pipeline.solution import solution_document

        scene = spec.scene if spec.planning is None else spec.planning.scene  # where the motions were planned
        record.solution = solution_document(result.plan, result.trajectories, cache.world(scene).model)
    return record


def _realise(proposal: Any, spec: EpisodeSpec, budget: TampBudget, cache: KitchenCache) -> TampResult:
    if proposal.error and not proposal.steps:
        fb = Feedback("task_planner", "invalid_plan", f"No usable plan: {proposal.error}", "",
                      f"Planning has failed: the proposed plan could not be read ({proposal.error}).")
        return TampResult(False, (), (), fb)
    steps = [PlanStep(s.action, tuple(s.args)) for s in proposal.steps]
    if spec.planning is None:
        return realise_plan(steps, spec.scene, budget, cache=cache)
    result = realise_plan(steps, spec.planning.scene, budget, cache=cache)
    return replace(result, feedback=with_perceived(result.feedback, spec.planning.sentences()))


def _plan_attempt(index: int, proposal: Any, result: TampResult) -> Attempt:
    return Attempt(
        index=index,
        problem_text="",
        plan=[str(s) for s in proposal.steps],
        success=result.success,
        feedback=result.feedback,
        notes=list(getattr(proposal, "notes", [])),
        interpreter_error=getattr(proposal, "error", None),
        model_calls=list(getattr(proposal, "model_calls", [])),
        time={"model_s": round(getattr(proposal, "model_time_s", 0.0), 6), "task_planning_s": 0.0,
              "motion_planning_s": float(result.stats.motion_planning_s)},
        stats=result.stats,
    )


__all__ = ["run_episode", "run_baseline_episode", "InputError"]
