"""ViLaIn: the model-driven interpreter of Algorithm 1 (ViLaIn-INITIAL and ViLaIn-REVISE).

INITIAL runs the three estimators in turn (objects from the image, then the initial state from
the image and the boxes, then the goal from the instruction) and assembles the problem with
`write_problem`. REVISE asks the reviser for a complete new problem from the feedback.

What can go wrong, and where it goes:
- an answer that stays unusable after the retries: the `Proposal` has `error` set and the
  best-effort problem text (the model's last section where it had one), which the pipeline's
  validation turns into task-planner feedback for the reviser;
- a model call that fails (`ModelError`: endpoint down, rate limit or 5xx after the backend's
  retries, time-out, the episode's model time used up, replay miss) is not the model's mistake
  and no revision can fix it: it is raised, with `error.model_calls` and `error.model_time_s`
  holding the calls made before it, and the pipeline ends the episode as `model_unavailable`
  (not one of the paper's failure modes) and goes on with the next one.
An answer too long to be one is never sent back or kept as a problem (see the conversation and the
reviser); the history shown to the reviser is capped.
The interpreter never reads `observation.scene`: it sees the scene through the image only.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Mapping, Sequence

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import EpisodeContext, History, Interpreter, Proposal
from vilain_tamp.interpreter.vilain.answers.pddl import goal_text, init_text, problem_text
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, model_speakers
from vilain_tamp.interpreter.vilain.estimators.examples import parse_examples
from vilain_tamp.interpreter.vilain.estimators.goal import GoalEstimator
from vilain_tamp.interpreter.vilain.estimators.initial_state import InitialStateEstimator
from vilain_tamp.interpreter.vilain.estimators.objects import FIXED_LOCATIONS, ObjectEstimator
from vilain_tamp.interpreter.vilain.reviser import Reviser
from vilain_tamp.models.base import ChatModel
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge, load_knowledge
from vilain_tamp.symbolic.names import is_name
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem


class ViLaInInterpreter(Interpreter):
    """Vision-language interpreter: a VLM writes O, I and G; the same or another model revises.

    `detector` is the object-detection model (the paper used Qwen2.5-VL there and GPT-4o
    elsewhere); None uses `model`. `icl_examples` are (instruction, problem_text) pairs of other
    problems of the same task, shown to the initial-state and goal estimators. `model_name` and
    `detector_model_name` are read from the backends' configs when not given (a replayed or
    scripted model has none, so pass them then).

    `prompt_style` "authors" asks as the authors' prompts do (reasoning before the answer, the
    actions as PDDL, the fixed objects' boxes, `fixed_boxes`, shown; the answer's last complete
    PDDL block read); `box_format` is the detector's answer form (normalised, qwen or auto; None:
    qwen for the authors' style, whose detector is Qwen2.5-VL, else normalised).
    """

    name = "vilain"

    def __init__(
        self,
        model: ChatModel,
        detector: ChatModel | None = None,
        domain: Domain | None = None,
        knowledge: DomainKnowledge | None = None,
        icl_examples: Sequence[tuple[str, str]] = (),
        max_answer_retries: int = 2,
        *,
        model_name: str | None = None,
        detector_model_name: str | None = None,
        temperature: float = 0.0,
        seed: int | None = None,
        max_tokens: int | None = None,
        top_p: float | None = None,
        sample: int = 0,
        vision: bool = True,
        fixed_locations: tuple[str, ...] = FIXED_LOCATIONS,
        problem_name: str = "vilain_problem",
        prompt_style: str = "project",
        box_format: str | None = None,
        fixed_boxes: Mapping[str, Sequence[float]] | None = None,
    ) -> None:
        if not is_name(problem_name):
            raise ValueError(f"problem_name must be a PDDL name, got {problem_name!r}")
        self.domain = domain if domain is not None else load_domain()
        self.knowledge = knowledge
        self.problem_name = problem_name
        self.vision = vision  # False: a text-only model, shown the detector's boxes but never the image
        speaker, detector_speaker = model_speakers(model, detector, model_name, detector_model_name, max_answer_retries,
                                             temperature=temperature, seed=seed, max_tokens=max_tokens,
                                             top_p=top_p, sample=sample)
        self.examples = parse_examples(icl_examples, self.domain)
        retries = max_answer_retries
        style = prompt_style
        box_format = box_format or ("qwen" if style == "authors" else "normalised")
        boxes = {name: tuple(float(v) for v in box) for name, box in (fixed_boxes or {}).items()}
        self.objects = ObjectEstimator(detector_speaker, self.domain, fixed_locations=fixed_locations, retries=retries,
                                       box_format=box_format)
        self.initial_state = InitialStateEstimator(speaker, self.domain, examples=self.examples, retries=retries,
                                                   style=style,
                                                   fixed_boxes=boxes)  # type: ignore[arg-type]  # 4 values a box
        self.goal = GoalEstimator(speaker, self.domain, examples=self.examples, retries=retries, style=style)
        self.reviser = Reviser(speaker, self.domain, retries=retries, style=style)

    # -- ViLaIn-INITIAL ------------------------------------------------------------------------

    def initial(self, instruction: str, observation: Observation, knowledge: DomainKnowledge) -> Proposal:
        """Write (O, I, G) from the image and the instruction; raises `ModelError` if a call fails."""
        if not isinstance(instruction, str) or not instruction.strip():
            raise InputError("the instruction is empty")
        if not observation.image_png:
            raise InputError("the ViLaIn interpreter sees the scene through its image, but the observation has none")
        ledger = CallLedger()
        notes: list[str] = []
        errors: list[str] = []
        objects = self.objects.estimate(observation.image_png, knowledge, observation.robots, ledger)
        notes += objects.notes
        types = objects.types
        if objects.error is not None:
            errors.append(f"object estimator: {objects.error}")
            text = problem_text(
                self.problem_name, self.domain.name, types, "(:init)", "(:goal (and))",
                comments=["the object estimator gave no usable answer; initial state and goal were not estimated"],
            )
            return self._answer(text, instruction, observation, knowledge, notes, ledger, errors)
        boxes = [(o.name, tuple(o.box)) for o in objects.objects if o.box is not None]

        image = observation.image_png if self.vision else None  # the detector always sees it
        init = self.initial_state.estimate(image, objects, knowledge, ledger)
        notes += init.notes
        if init.error is not None:
            errors.append(f"initial-state estimator: {init.error}")
        init_shown = init_text(init.value) if init.value is not None else (init.section or "(:init)")

        goal = self.goal.estimate(instruction, types, init.value, init_shown, knowledge, ledger, places=objects.places())
        notes += goal.notes
        if goal.error is not None:
            errors.append(f"goal estimator: {goal.error}")

        if init.value is not None and goal.value is not None:
            text = write_problem(Problem(self.problem_name, self.domain.name, types, init.value, goal.value))
        else:
            goal_shown = goal_text(goal.value) if goal.value is not None else (goal.section or "(:goal (and))")
            failed = [stage for stage, part in (("initial-state", init.value), ("goal", goal.value)) if part is None]
            text = problem_text(
                self.problem_name, self.domain.name, types, init_shown, goal_shown,
                comments=[f"best effort: the {' and '.join(failed)} estimator gave no valid answer"],
            )
        return self._answer(text, instruction, observation, knowledge, notes, ledger, errors, boxes)

    def _answer(
        self,
        text: str,
        instruction: str,
        observation: Observation,
        knowledge: DomainKnowledge,
        notes: list[str],
        ledger: CallLedger,
        errors: list[str],
        boxes: list | None = None,
    ) -> Proposal:
        context = self.resume(instruction, observation, knowledge, text)
        if boxes:  # where the object estimator saw the movable objects (for perceived poses)
            context.data["boxes"] = boxes
        return Proposal(
            problem_text=text,
            notes=tuple(notes),
            model_calls=tuple(ledger.dicts()),
            model_time_s=ledger.time_s,
            error="\n".join(errors) if errors else None,
            context=context,
        )

    def resume(self, instruction: str, observation: Observation, knowledge: DomainKnowledge | None,
               initial_problem: str) -> EpisodeContext:
        """The episode's context: REVISE asks with the instruction and the knowledge INITIAL used."""
        chosen = knowledge if knowledge is not None else (self.knowledge or load_knowledge())
        return EpisodeContext(instruction, observation, chosen, initial_problem)

    # -- ViLaIn-REVISE -------------------------------------------------------------------------

    def revise(self, context: EpisodeContext, feedback: Feedback, history: History) -> Proposal:
        """A complete revised problem from the latest feedback; raises `ModelError` if a call fails."""
        if not isinstance(context, EpisodeContext):
            raise TypeError("revise() takes the episode's context (Proposal.context from initial(), or resume())")
        knowledge = context.knowledge if context.knowledge is not None else (self.knowledge or load_knowledge())
        ledger = CallLedger()
        revision = self.reviser.revise(context.instruction, knowledge, context.initial_problem, feedback, history, ledger)
        return replace(revision, model_calls=tuple(ledger.dicts()), model_time_s=ledger.time_s, context=context)
