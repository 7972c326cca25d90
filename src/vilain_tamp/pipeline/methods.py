"""Building the method an episode runs: the rules interpreter, model-driven ViLaIn, or the baseline.

`METHODS` and `INTERPRETERS` are small registries: each entry knows whether it needs a model and
how to make its proposer; `run_with` makes the settings' proposer and runs it through the one
corrective loop. `run`, `demo` and `eval` share this, so an episode means the same thing from
every command.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Callable, Sequence

from vilain_tamp.contract.stop import Stop, StopKind
from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.episode import Attempt, EpisodeRecord, EpisodeSpec
from vilain_tamp.pipeline.failure_modes import MODEL_UNAVAILABLE
from vilain_tamp.pipeline.model_usage import ModelUsage, Prompting, Sampling
from vilain_tamp.pipeline.reading import REFUSED
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge, load_knowledge

if TYPE_CHECKING:  # the planner and MuJoCo are loaded by run_with, not by whoever reads the settings
    from vilain_tamp.interpreter.base import Proposer
    from vilain_tamp.pipeline.observation_image import ShownImage
    from vilain_tamp.pipeline.run import GivenProblem
    from vilain_tamp.tamp.solve import KitchenCache, TampBudget


@dataclass(frozen=True)
class MethodSettings:
    """Which method, which interpreter, and how to reach a model if one is needed."""

    method: str = "vilain-tamp"
    interpreter: str = "rules"
    icl: int = 0
    model_flags: dict[str, Any] = field(default_factory=dict)
    detector_flags: dict[str, Any] = field(default_factory=dict)
    config_file: str | None = None
    cache_dir: str | None = None
    record: str | None = None
    replay: str | None = None
    sample: int = 0  # the sample index of a repeated experiment: keys its model answers apart
    limits_dir: str | None = None  # where the endpoint limits live (a sweep's, shared by its workers)
    poses: str = "truth"  # what TAMP plans on: the scene's true poses, or "perceived" from boxes + depth
    box_noise: float = 0.0  # with perceived poses: std of the boxes' shift (normalised units, seeded)
    #: what a model is shown: "photo" (the problem's, the default where it has one) or "render"
    observation: str | None = None
    prompt_style: str = "project"  # or "authors": the authors' way of asking (interpreter/vilain/interpreter.py)
    box_format: str | None = None  # the detector's answer: normalised, qwen, auto (None: by the style)
    protocol: str = "robust"  # how corrective planning runs (pipeline/protocol.py): "paper" or "robust"
    icl_source: str = "same"  # where in-context examples come from: "same" task, "other" tasks, or a task's name

    def needs_model(self) -> bool:
        method, interpreter = METHODS.get(self.method), INTERPRETERS.get(self.interpreter)
        return bool(method and method.needs_model) or bool(interpreter and interpreter.needs_model)

    def check(self) -> None:
        """Say in one line why this combination cannot run, before anything starts."""
        method = METHODS.get(self.method)
        if method is None:
            raise InputError(f"unknown method '{self.method}' (methods: {', '.join(METHODS)})")
        if self.interpreter not in INTERPRETERS:
            raise InputError(f"unknown interpreter '{self.interpreter}' (interpreters: {', '.join(INTERPRETERS)})")
        if self.interpreter not in method.interpreters:
            raise InputError(method.refusal)
        if self.icl < 0:
            raise InputError(f"--icl must be 0 or more, got {self.icl}")
        from vilain_tamp.interpreter.vilain.answers.boxes import BOX_FORMATS
        from vilain_tamp.interpreter.vilain.estimators.initial_state import PROMPT_STYLES
        from vilain_tamp.pipeline.icl import check_icl_source
        from vilain_tamp.pipeline.observation_image import check_observation
        from vilain_tamp.pipeline.protocol import protocol_named

        protocol_named(self.protocol)
        check_icl_source(self.icl_source)
        from vilain_tamp.pipeline.planning_poses import check_poses

        check_poses(self.poses, self.box_noise)
        check_observation(self.observation)
        if self.prompt_style not in PROMPT_STYLES:
            raise InputError(f"unknown prompt style '{self.prompt_style}' (styles: {', '.join(PROMPT_STYLES)})")
        if self.box_format is not None and self.box_format not in BOX_FORMATS:
            raise InputError(f"unknown box format '{self.box_format}' (formats: {', '.join(BOX_FORMATS)})")
        if self.method == "baseline" and self.prompt_style != "project":
            raise InputError("--prompt-style authors is ViLaIn's: the baseline asks in the project's style only")

    def prompting(self) -> Prompting:
        """How the model is asked: the prompt style and the box format asked for (by default the
        style's own: Qwen's pixel boxes for the authors' prompts)."""
        return Prompting(self.prompt_style, self.box_format or ("qwen" if self.prompt_style == "authors" else "normalised"))


def render_observation_png(scene: Any) -> bytes:
    """The camera image of a scene as PNG bytes (what a vision-language model is shown)."""
    from vilain_tamp.pipeline.observation_image import render_with_boxes

    return render_with_boxes(scene)[0]


@dataclass(frozen=True)
class Models:
    """The models a method asks (the detector may be the same one), their names and sampling."""

    model: Any  # a models.base.ChatModel
    detector: Any
    model_name: str
    detector_name: str
    temperature: float
    top_p: float | None
    vision: bool  # False: a text-only model, shown the detector's boxes but never the image

    def sampling(self, sample: int) -> Sampling:
        """How answers are sampled: what the proposer is given and every record says."""
        return Sampling(self.temperature, self.top_p, sample)


def _models(settings: MethodSettings, log: Any) -> Models:
    from vilain_tamp.models import build_chat_model
    from vilain_tamp.models.config import resolve_model_settings

    if settings.replay:
        model = build_chat_model(None, replay_from=settings.replay, log=log)
        flags = settings.model_flags
        name = flags.get("model") or "gpt-4o"
        return Models(model, model, name, settings.detector_flags.get("model") or name,
                      float(flags.get("temperature") or 0.0), flags.get("top_p"), bool(flags.get("vision", True)))
    resolved = resolve_model_settings(settings.model_flags, detector_flags=settings.detector_flags,
                                      config_file=settings.config_file)
    from vilain_tamp.models import ModelTimeBudget

    # one budget of model time for the episode, drawn on by the model and the detector alike
    budget = ModelTimeBudget(resolved.model.episode_model_time_s)
    kwargs = {"cache_dir": settings.cache_dir, "record_to": settings.record, "log": log, "budget": budget,
              "limits_dir": settings.limits_dir}
    model = build_chat_model(resolved.model, **kwargs)
    detector = build_chat_model(resolved.detector, **kwargs)
    return Models(model, detector, resolved.model.model, resolved.detector.model, resolved.model.temperature,
                  resolved.model.top_p, resolved.model.vision)


@dataclass(frozen=True)
class Setup:
    """What a proposer is made from: the settings, the domain, and for a model method its models
    and in-context examples."""

    settings: MethodSettings
    domain: Domain
    knowledge: DomainKnowledge
    seed: int
    models: Models | None = None
    examples: Sequence[tuple[str, str, Sequence[Any]]] = ()  # (instruction, problem text, plan steps)
    shown: ShownImage | None = None  # the image the model is shown, with the fixed objects' boxes on it
    answer_retries: int = 2  # re-asks of an unusable answer inside a stage (the protocol's)


def _rules(setup: Setup) -> Proposer:
    from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter

    return RulesInterpreter(setup.domain, setup.knowledge)


def _vilain(setup: Setup) -> Proposer:
    from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter

    m = setup.models
    assert m is not None
    prompting, sampling = setup.settings.prompting(), m.sampling(setup.settings.sample)
    return ViLaInInterpreter(m.model, m.detector, setup.domain, setup.knowledge,
                             icl_examples=[(i, p) for i, p, _ in setup.examples],
                             max_answer_retries=setup.answer_retries, model_name=m.model_name,
                             detector_model_name=m.detector_name, seed=setup.seed, vision=m.vision,
                             prompt_style=prompting.prompt_style, box_format=prompting.box_format,
                             fixed_boxes=dict(setup.shown.fixed_boxes) if setup.shown else None,
                             temperature=sampling.temperature, top_p=sampling.top_p, sample=sampling.sample)


def _baseline(setup: Setup) -> Proposer:
    from vilain_tamp.interpreter.baseline import BaselinePlanner

    m = setup.models
    assert m is not None
    sampling = m.sampling(setup.settings.sample)
    return BaselinePlanner(m.model, m.detector, setup.domain, setup.knowledge, icl_examples=setup.examples,
                           max_answer_retries=setup.answer_retries, model_name=m.model_name,
                           detector_model_name=m.detector_name, seed=setup.seed,
                           box_format=setup.settings.prompting().box_format,
                           temperature=sampling.temperature, top_p=sampling.top_p, sample=sampling.sample)


@dataclass(frozen=True)
class InterpreterChoice:
    """An interpreter ViLaIn-TAMP may run: whether it needs a model, and how to make it."""

    needs_model: bool
    make: Callable[[Setup], Proposer]


@dataclass(frozen=True)
class Method:
    """A method of the paper's comparison: how it makes its proposer, and with which interpreters it runs."""

    name: str
    make: Callable[[Setup], Proposer]
    needs_model: bool = False  # whatever the interpreter
    interpreters: tuple[str, ...] = ("rules", "vilain")
    refusal: str = ""  # why it cannot run with another interpreter


INTERPRETERS: dict[str, InterpreterChoice] = {
    "rules": InterpreterChoice(needs_model=False, make=_rules),
    "vilain": InterpreterChoice(needs_model=True, make=_vilain),
}
METHODS: dict[str, Method] = {
    # the interpreter writes the problem, TAMP plans it
    "vilain-tamp": Method("vilain-tamp", lambda setup: INTERPRETERS[setup.settings.interpreter].make(setup)),
    # VLM-as-a-planner: the model writes the plan (and ViLaIn's object estimator finds the objects)
    "baseline": Method("baseline", _baseline, needs_model=True, interpreters=("vilain",),
                       refusal="the baseline has a model write the plan: it needs --interpreter vilain and a model "
                               "endpoint"),
}


def run_with(
    settings: MethodSettings,
    spec: EpisodeSpec,
    *,
    max_cp: int,
    seed: int,
    budget: TampBudget | None = None,
    domain: Domain | None = None,
    knowledge: DomainKnowledge | None = None,
    image_png: bytes | None = None,
    progress: Any = None,
    cache: KitchenCache | None = None,
    image_source: str = "given",
    initial_problem: GivenProblem | None = None,
) -> EpisodeRecord:
    """One episode of the chosen method, under the settings' protocol, from ViLaIn-INITIAL or from
    `initial_problem`. Model failures end the episode as a recorded error.

    `image_png` is shown to a model unless the problem's photo is (`settings.observation`);
    `image_source` says what it is for the record ("render" when the caller rendered the scene)."""
    settings.check()
    from vilain_tamp.pipeline.icl import icl_pairs, icl_problems
    from vilain_tamp.pipeline.protocol import protocol_named
    from vilain_tamp.pipeline.run import run_episode
    from vilain_tamp.tamp.solve import TampBudget

    method = METHODS[settings.method]
    domain = domain or load_domain()
    knowledge = knowledge or load_knowledge()
    budget = budget or TampBudget(seed=seed)
    perceive = _perceiver(spec, settings, seed)
    if perceive is not None:
        spec = perceive(None)  # the scene's own boxes, until a model detects its own
    protocol = protocol_named(settings.protocol)
    common = dict(method=method.name, max_cp=max_cp, seed=seed, budget=budget, domain=domain, knowledge=knowledge,
                  progress=progress, cache=cache, perceive=perceive, protocol=protocol, initial_problem=initial_problem)
    setup = Setup(settings, domain, knowledge, seed, answer_retries=protocol.answer_retries)
    if not settings.needs_model():
        return run_episode(method.make(setup), spec, image_png=image_png, **common)

    from vilain_tamp.models import CallLog, ModelError
    from vilain_tamp.pipeline.observation_image import shown_image

    log = CallLog()
    models = _models(settings, log)
    shown = shown_image(spec, settings.observation, image_png, image_source)
    if perceive is not None and shown.source.kind == "photo":  # the model's boxes are on the photo
        common["perceive"] = _perceiver(spec, settings, seed, on_photo=True)
    icl_shown = icl_problems(spec.task, spec.problem_id, settings.icl, settings.icl_source, spec.benchmark)
    examples = icl_pairs(spec.task, spec.problem_id, settings.icl, domain, settings.icl_source, spec.benchmark)
    setup = replace(setup, models=models, examples=examples, shown=shown)
    try:
        record = run_episode(method.make(setup), spec, image_png=shown.data, image_source=shown.source, **common)
    except ModelError as error:
        record = _errored(settings, spec, max_cp, seed, str(error))
    # which model answered, how it was sampled and asked: every episode says so (sweeps group by it)
    record.model_usage = ModelUsage(models.model_name, models.detector_name, models.sampling(settings.sample),
                                    settings.prompting(), log.totals())
    record.observation = shown.source
    record.icl_examples = [problem.id for problem in icl_shown]  # which problems the model was shown, in order
    return record


def _perceiver(spec: EpisodeSpec, settings: MethodSettings, seed: int, on_photo: bool = False
               ) -> Callable[[Sequence[tuple[str, Sequence[float]]] | None], EpisodeSpec] | None:
    """With `--poses perceived`: boxes (None: the scene's own) -> the spec planning on the poses
    perceived from them, noise added as set; None for the truth. `on_photo`: the model's boxes are
    on the problem's photo, placed by the camera fitted to it."""
    if settings.poses == "truth":
        return None
    from vilain_tamp.pipeline.planning_poses import with_poses

    def perceive(boxes: Sequence[tuple[str, Sequence[float]]] | None) -> EpisodeSpec:
        return with_poses(spec, settings.poses, box_noise=settings.box_noise, seed=seed, boxes=boxes,
                          on_photo=on_photo)

    return perceive


def unread_instruction(settings: MethodSettings, spec: EpisodeSpec, max_cp: int, seed: int,
                       error: InputError) -> EpisodeRecord:
    """The record of an episode whose interpreter could not read the instruction at all.

    Why a record and not an error: in a sweep the instruction is the benchmark's, not the user's,
    so an interpreter that cannot read it has failed that problem (a task-planning failure: no
    problem was written), and the sweep must record it like any other failure instead of leaving
    it unrun for every resume to retry. `vilain-tamp run` still answers a user's unreadable
    instruction with exit 2."""
    from vilain_tamp.contract.failures import FailureKind
    from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource

    message = " ".join(str(error).split())
    feedback = Feedback(source=FeedbackSource.INTERPRETER, kind=FeedbackKind.ERROR, summary="", trace="",
                        message=f"The interpreter could not read the instruction, so no problem was written: {message}",
                        reason=FailureKind.UNREAD_INSTRUCTION)
    return EpisodeRecord.from_attempts(spec, [Attempt.unplanned(0, feedback, message)], interpreter=settings.interpreter,
                                       method=settings.method, max_cp=max_cp, seed=seed, failure_mode="task_planning",
                                       error=message, instruction_read=REFUSED if spec.ground_truth is not None else None)


def _errored(settings: MethodSettings, spec: EpisodeSpec, max_cp: int, seed: int, message: str) -> EpisodeRecord:
    return EpisodeRecord.from_attempts(spec, [], interpreter=settings.interpreter, method=settings.method, max_cp=max_cp,
                                       seed=seed, failure_mode=MODEL_UNAVAILABLE, error=message,
                                       stop=Stop(StopKind.MODEL_UNAVAILABLE, message, -1))
