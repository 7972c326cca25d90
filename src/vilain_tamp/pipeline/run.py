"""Algorithm 1 (ViLaIn-TAMP planning) as an episode: the first proposal, TAMP, then up to N_CP,max revisions.

`run_episode` runs any proposer through the one corrective loop (`interpreter/corrective.py`): a
problem proposal goes to TAMP, a plan proposal (the VLM-as-a-planner baseline's) to the motion
level, and every round becomes an `Attempt` of the record. A model call that fails (`ModelError`) ends the episode with the outcome `model_unavailable`: the
attempts before it are kept, a last attempt holds the calls of the failed interpretation, its
time and feedback from the source "model", and `stop` says which request failed and why.
The `Protocol` (pipeline/protocol.py) says when corrective planning stops and whether an unusable
answer is planned on its best-effort text or is a failed task-planning attempt as it stands. A
`GivenProblem` starts Algorithm 1 from that problem instead of ViLaIn-INITIAL (a recorded wrong
interpretation, say): corrective planning then repairs it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Any, Callable

from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.contract.stats import Stats, Times
from vilain_tamp.contract.stop import Stop, StopKind
from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import EpisodeContext, Interpreter, Proposal, Proposer
from vilain_tamp.interpreter.corrective import Round, corrective_loop
from vilain_tamp.models.base import ModelError
from vilain_tamp.motion.feedback import with_perceived
from vilain_tamp.perception.observation import ImageSource, Observation
from vilain_tamp.pipeline.episode import Attempt, EpisodeRecord, EpisodeSpec
from vilain_tamp.pipeline.failure_modes import (
    MODEL_UNAVAILABLE,
    classify_failure,
    model_unavailable_feedback,
    model_unavailable_stop,
)
from vilain_tamp.pipeline.protocol import DEFAULT_PROTOCOL, PROTOCOLS, Protocol
from vilain_tamp.pipeline.reading import instruction_read
from vilain_tamp.symbolic.compare import compare_problems
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge, load_knowledge
from vilain_tamp.symbolic.plans import PlanStep, validate_plan
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.tamp.solve import KitchenCache, PrefixStore, TampBudget, TampResult, realise_plan, solve
from vilain_tamp.world.scene.io import to_dict as scene_to_dict

Progress = Callable[[Attempt], None]


@dataclass(frozen=True)
class GivenProblem:
    """A problem Algorithm 1 starts from instead of ViLaIn-INITIAL, and where it came from (the
    record names it: a file, or a benchmark problem's recorded failure)."""

    text: str
    source: str


def _interpreter_feedback(proposal: Proposal) -> Feedback:
    """An interpreter that could not produce a problem reports it as task-planner feedback."""
    return Feedback(
        source=FeedbackSource.TASK_PLANNER,
        kind=FeedbackKind.INVALID_PROBLEM,
        summary=f"The interpreter produced no usable problem: {proposal.error}",
        trace="",
        message=f"Task planning has failed: no valid PDDL problem was produced ({proposal.error}).",
        issues=(),
        details={"interpreter_error": proposal.error},
    )


def _tamp(domain: Domain, proposal: Proposal, spec: EpisodeSpec, budget: TampBudget,
          cache: KitchenCache, protocol: Protocol, prefixes: PrefixStore) -> TampResult:
    text = proposal.problem_text or ""
    if proposal.error and (protocol.unusable_fails or not text.strip()):
        fb = _interpreter_feedback(proposal)
        return TampResult(False, (), (), fb, Stats(tp_attempts=1))
    if spec.planning is None:
        return solve(domain, text, spec.scene, budget, cache=cache, prefixes=prefixes)
    result = solve(domain, text, spec.planning.scene, budget, cache=cache, perceived=spec.planning.sentences(),
                   prefixes=prefixes)
    poses = tuple(pose.as_recorded() for pose in spec.planning.poses.values())
    return replace(result, stats=replace(result.stats, perceived_poses=poses))


def _defaults(domain, knowledge, budget, cache, seed):
    return (domain or load_domain(), knowledge or load_knowledge(), budget or TampBudget(seed=seed),
            cache or KitchenCache())


def run_episode(
    proposer: Proposer,
    spec: EpisodeSpec,
    *,
    method: str = "vilain-tamp",
    max_cp: int = 3,
    seed: int = 0,
    budget: TampBudget | None = None,
    domain: Domain | None = None,
    knowledge: DomainKnowledge | None = None,
    image_png: bytes | None = None,
    image_source: ImageSource | None = None,
    progress: Progress | None = None,
    cache: KitchenCache | None = None,
    perceive: Callable[[Any], EpisodeSpec] | None = None,
    protocol: Protocol | None = None,
    initial_problem: GivenProblem | None = None,
) -> EpisodeRecord:
    """Run Algorithm 1 for one instruction in one scene and return the episode record.

    The proposer's problems go to TAMP, its plans (the baseline's) to the motion level; `method`
    names the method in the record. `perceive`, given the boxes the interpreter detected
    (`EpisodeContext.data["boxes"]`), returns the spec planning on the poses perceived from them
    (`--poses perceived` with a model). `protocol` says how corrective planning runs (None: the
    default, robust); `initial_problem` replaces ViLaIn-INITIAL (a problem proposer only)."""
    domain, knowledge, budget, cache = _defaults(domain, knowledge, budget, cache, seed)
    protocol = protocol or PROTOCOLS[DEFAULT_PROTOCOL]
    began = time.perf_counter()
    observation = Observation(image_png=image_png, scene=spec.scene, robots=spec.robots, source=image_source)
    finish: dict[str, Any] = dict(protocol=protocol.name,
                                  initial_problem=initial_problem.source if initial_problem else None)

    if initial_problem is not None:
        initial = _given(proposer, initial_problem)
    else:
        try:
            initial = proposer.initial(spec.instruction, observation, knowledge)  # ViLaIn-INITIAL
        except ModelError as error:
            return _unavailable_at_start(proposer.name, method, spec, error, max_cp, seed, began, domain, progress,
                                         finish)
    context = _context(proposer, initial, spec.instruction, observation, knowledge)
    if perceive is not None and context.data.get("boxes"):  # plan where the model saw the objects
        spec = perceive(context.data["boxes"])
    attempts: list[Attempt] = []

    def record(done: Round[TampResult]) -> None:
        attempts.append(_attempt(done))
        if progress:
            progress(attempts[-1])

    prefixes = PrefixStore()  # the rounds' motion checkpoints: a revision resumes its unchanged prefix
    loop = corrective_loop(proposer, context, initial,
                           lambda proposal: _realise(domain, proposal, spec, budget, cache, protocol, prefixes),
                           max_cp, policy=protocol.policy, key=proposal_key(domain), on_round=record)
    attempts[-1].notes.extend(loop.closing_notes)
    stop = loop.stop
    if loop.error is not None:  # a failed model call: the attempt it ended holds its calls
        stop = model_unavailable_stop(loop.error, len(attempts) - 1)
        attempts.append(_unavailable_attempt(len(attempts), loop.error))
        if progress:
            progress(attempts[-1])
    return _with_solution(_finish(proposer.name, method, spec, attempts, loop.result, max_cp, seed, began, domain,
                                  final_problem_text=loop.proposal.problem_text, stop=stop, **finish), loop.result,
                          spec, cache)


def run_baseline_episode(planner: Proposer, spec: EpisodeSpec, **options: Any) -> EpisodeRecord:
    """The VLM-as-a-planner baseline: `run_episode` with a plan proposer, recorded as method "baseline"."""
    return run_episode(planner, spec, method="baseline", **options)


def _given(proposer: Proposer, given: GivenProblem) -> Proposal:
    """The given problem as the first proposal; only a proposer of problems can revise one."""
    if not isinstance(proposer, Interpreter):
        raise InputError(f"the {proposer.name} proposes plans, not problems: it cannot start from a given problem",
                         argument="initial_problem")
    return Proposal(problem_text=given.text, notes=(f"initial problem given ({given.source}), not interpreted",))


def _context(proposer: Proposer, initial: Proposal, instruction: str, observation: Observation,
             knowledge: DomainKnowledge) -> EpisodeContext:
    """The episode's context from INITIAL (a proposer that sets none gets the default one)."""
    if initial.context is not None:
        return initial.context
    if isinstance(proposer, Interpreter):
        return proposer.resume(instruction, observation, knowledge, initial.problem_text or "")
    return EpisodeContext(instruction, observation, knowledge, initial.problem_text or "")


def _realise(domain: Domain, proposal: Proposal, spec: EpisodeSpec, budget: TampBudget,
             cache: KitchenCache, protocol: Protocol, prefixes: PrefixStore) -> TampResult:
    """TAMP on a problem proposal; the motion level on a plan proposal (both resume the unchanged
    prefix of an earlier round's plan from `prefixes`)."""
    if proposal.plan is not None:
        return _realise_plan(proposal, spec, budget, cache, protocol, prefixes)
    return _tamp(domain, proposal, spec, budget, cache, protocol, prefixes)


def _attempt(done: Round[TampResult]) -> Attempt:
    """The record of one round: the proposal, what realising it gave, and what it cost."""
    proposal, result = done.proposal, done.result
    problem = proposal.problem_text is not None
    attempt = Attempt(
        index=done.index,
        problem_text=proposal.problem_text or "",
        plan=[str(s) for s in (result.plan if problem else proposal.plan or ())],
        success=result.success,
        feedback=result.feedback,
        notes=list(proposal.notes),
        interpreter_error=proposal.error,
        model_calls=[dict(call) for call in proposal.model_calls],
        time=Times(model_s=round(proposal.model_time_s, 6),
                   task_planning_s=float(result.stats.task_planning_s) if problem else 0.0,
                   motion_planning_s=float(result.stats.motion_planning_s)),
        stats=result.stats if problem else replace(result.stats, task_planning_s=0.0),
    )
    if done.reused is not None:  # seen before: its answer is known, it was not planned again
        attempt.notes.append(f"the same proposal as attempt {done.reused}: its result is reused, not planned again")
        attempt.stats = replace(attempt.stats, tp_attempts=0, mp_attempts=0, task_planning_s=0.0, motion_planning_s=0.0,
                                reused_attempt=done.reused)
        attempt.time = Times(model_s=attempt.time.model_s)
    return attempt


def proposal_key(domain: Domain) -> Callable[[Proposal], Any]:
    """Proposals compared by their problem's objects, facts and goal, or by their plan's steps."""
    def key(proposal: Proposal) -> Any:
        if proposal.plan is not None:
            return tuple((s.action, tuple(s.args)) for s in proposal.plan)
        text = proposal.problem_text or ""
        parsed = parse_problem(text, domain)
        if parsed.problem is None:
            return ("text", text)
        p = parsed.problem
        return (frozenset(p.objects.items()), frozenset(p.init), frozenset(map(str, p.goal)))
    return key


def _unavailable_attempt(index: int, error: ModelError) -> Attempt:
    """The attempt a failed model call ended: its calls and time, no problem, feedback from "model"."""
    return Attempt.unplanned(index, model_unavailable_feedback(error), str(error),
                             model_calls=getattr(error, "model_calls", None) or [],
                             model_s=float(getattr(error, "model_time_s", 0.0) or 0.0))


def _unavailable_at_start(interpreter_name: str, method: str, spec: EpisodeSpec, error: ModelError, max_cp: int,
                          seed: int, began: float, domain: Domain, progress: Progress | None,
                          finish: dict[str, Any]) -> EpisodeRecord:
    attempts = [_unavailable_attempt(0, error)]
    if progress:
        progress(attempts[0])
    return _finish(interpreter_name, method, spec, attempts, TampResult(False, (), (), None), max_cp, seed, began,
                   domain, final_problem_text=None, stop=model_unavailable_stop(error, -1), **finish)


def _finish(interpreter_name: str, method: str, spec: EpisodeSpec, attempts: list[Attempt], result: TampResult,
            max_cp: int, seed: int, began: float, domain: Domain, final_problem_text: str | None,
            stop: Stop | None = None, protocol: str = DEFAULT_PROTOCOL,
            initial_problem: str | None = None) -> EpisodeRecord:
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
    unavailable = stop is not None and stop.kind is StopKind.MODEL_UNAVAILABLE
    record = EpisodeRecord.from_attempts(
        spec, attempts, interpreter=interpreter_name, method=method, max_cp=max_cp, seed=seed,
        failure_mode=MODEL_UNAVAILABLE if unavailable else None,
        plan=[str(s) for s in result.plan] if plan_found else None, goal_reached=goal_reached,
        total_s=time.perf_counter() - began, scene=scene_to_dict(spec.scene), ground_truth_check=check,
        problem_quality=quality, error=stop.message if stop is not None and unavailable else None, stop=stop,
        instruction_read=None if initial_problem is not None else instruction_read(
            spec.ground_truth, attempts[0].problem_text if attempts else "", domain),
        protocol=protocol, initial_problem=initial_problem)
    if not unavailable:
        record.failure_mode = classify_failure(record.success, plan_found, goal_reached, attempts[-1].feedback)
    return record


def _with_solution(record: EpisodeRecord, result: TampResult, spec: EpisodeSpec, cache: KitchenCache) -> EpisodeRecord:
    """The record holding its verified solution's trajectories (written beside it by `write`)."""
    if record.plan_found and result.trajectories:
        from vilain_tamp.pipeline.solution import solution_document

        scene = spec.scene if spec.planning is None else spec.planning.scene  # where the motions were planned
        record.solution = solution_document(result.plan, result.trajectories, cache.world(scene).model)
    return record


def _realise_plan(proposal: Proposal, spec: EpisodeSpec, budget: TampBudget, cache: KitchenCache,
                  protocol: Protocol, prefixes: PrefixStore) -> TampResult:
    if proposal.error and (protocol.unusable_fails or not proposal.plan):
        fb = Feedback(FeedbackSource.TASK_PLANNER, FeedbackKind.INVALID_PLAN, f"No usable plan: {proposal.error}", "",
                      f"Planning has failed: the proposed plan could not be read ({proposal.error}).")
        return TampResult(False, (), (), fb)
    steps = [PlanStep(s.action, tuple(s.args)) for s in proposal.plan or ()]
    if spec.planning is None:
        return realise_plan(steps, spec.scene, budget, cache=cache, prefixes=prefixes)
    result = realise_plan(steps, spec.planning.scene, budget, cache=cache, prefixes=prefixes)
    return replace(result, feedback=with_perceived(result.feedback, spec.planning.sentences()))


__all__ = ["GivenProblem", "run_episode", "run_baseline_episode", "proposal_key", "InputError"]
