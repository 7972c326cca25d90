"""The VLM-as-a-planner baseline (paper V-A): the model writes the action sequence itself.

From the objects O (ViLaIn's object estimator, so both methods see the same objects), the
instruction L and the domain D (predicates and actions with their descriptions, object characteristics), the
model answers with a JSON list of actions. The list is read strictly and every step checked
against the domain (action name, arity, argument types) and the objects; a step that does not
fit is sent back with the reason and a suggestion, a bounded number of times. No PDDL problem
and no task planner are involved: the pipeline runs the motion level on the proposal, and its
feedback drives the same corrective loop (`revise`). Errors follow ViLaIn's rules: an
unusable answer is a proposal with `error` set; a failed model call raises `ModelError`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from typing import Any, Sequence

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import EpisodeContext, History, Proposal
from vilain_tamp.interpreter.vilain.answers.plans import PLAN_FORM, PLAN_SCHEMA, parse_plan
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, converse, model_speakers
from vilain_tamp.interpreter.vilain.estimators.examples import parse_examples
from vilain_tamp.interpreter.vilain.estimators.objects import FIXED_LOCATIONS, ObjectEstimate, ObjectEstimator
from vilain_tamp.interpreter.vilain.estimators.prompting import (
    describe_actions,
    describe_objects,
    describe_predicates,
    describe_types,
    render,
)
from vilain_tamp.models.base import ChatMessage, ChatModel, ImagePart
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge, load_knowledge
from vilain_tamp.symbolic.plans import PlanStep

PLANNER_PURPOSE = "baseline_planner"
REVISER_PURPOSE = "baseline_reviser"
EXPECTED = f"Answer again with only the JSON object, like {PLAN_FORM}, using only the listed actions and objects."


@dataclass(frozen=True)
class PlanExample:
    """An in-context example: an instruction, its problem's objects and a plan that solves it."""

    instruction: str
    objects: dict[str, str]
    plan: tuple[PlanStep, ...]


@dataclass(frozen=True)
class _Task:
    instruction: str
    knowledge: DomainKnowledge
    objects: ObjectEstimate


def plan_lines(steps: Sequence[PlanStep]) -> str:
    return "\n".join(f"{number}. {step}" for number, step in enumerate(steps, start=1)) or "(no steps)"


class BaselinePlanner:
    """The model as the task planner; same models, object estimator and retries as ViLaIn."""

    name = "baseline"

    def __init__(
        self,
        model: ChatModel,
        detector: ChatModel | None = None,
        domain: Domain | None = None,
        knowledge: DomainKnowledge | None = None,
        icl_examples: Sequence[tuple[str, str, Sequence[PlanStep]]] = (),
        max_answer_retries: int = 2,
        *,
        model_name: str | None = None,
        detector_model_name: str | None = None,
        temperature: float = 0.0,
        seed: int | None = None,
        max_tokens: int | None = None,
        top_p: float | None = None,
        sample: int = 0,
        fixed_locations: tuple[str, ...] = FIXED_LOCATIONS,
        include_image: bool = False,
        box_format: str = "normalised",
    ) -> None:
        self.domain = domain if domain is not None else load_domain()
        self.knowledge = knowledge
        self.retries = max_answer_retries
        self.include_image = include_image
        self.speaker, detector_speaker = model_speakers(model, detector, model_name, detector_model_name, max_answer_retries,
                                             temperature=temperature, seed=seed, max_tokens=max_tokens,
                                             top_p=top_p, sample=sample)
        self.objects = ObjectEstimator(detector_speaker, self.domain, fixed_locations=fixed_locations, retries=max_answer_retries,
                                       box_format=box_format)  # the detector's answer form (vilain/answers/boxes.py)
        self.examples = self._examples(icl_examples)

    def _examples(self, triples: Sequence[tuple[str, str, Sequence[PlanStep]]]) -> tuple[PlanExample, ...]:
        examples = []
        for number, triple in enumerate(triples, start=1):
            if not (isinstance(triple, (tuple, list)) and len(triple) == 3):
                raise InputError(f"baseline example {number} must be an (instruction, problem_text, plan_steps) triple")
            instruction, text, steps = triple
            (parsed,) = parse_examples([(instruction, text)], self.domain)
            if not all(isinstance(step, PlanStep) for step in steps):
                raise InputError(f"baseline example {number}: the plan must be a list of PlanStep")
            examples.append(PlanExample(parsed.instruction, dict(parsed.problem.objects), tuple(steps)))
        return tuple(examples)

    # -- prompts -------------------------------------------------------------------------------

    def _objects_block(self, objects: ObjectEstimate, knowledge: DomainKnowledge) -> str:
        lines = []
        for obj in objects.objects:
            entry = knowledge.objects.get(obj.label)
            where = f" Seen at [{', '.join(f'{v:.3f}' for v in obj.box)}]." if obj.box else ""
            about = f": {entry.description}" if entry is not None else ""
            place = f" It is {obj.where}." if obj.where else ""
            lines.append(f"- {obj.name} - {obj.type}{about}{where}{place}")
        return "\n".join(lines)

    def _examples_block(self) -> str:
        if not self.examples:
            return ""
        shown = [
            render(
                "example_plan",
                number=str(number),
                instruction=example.instruction,
                objects=describe_objects(example.objects),
                plan=json.dumps({"plan": [str(step) for step in example.plan]}),
            )
            for number, example in enumerate(self.examples, start=1)
        ]
        return render("examples_block", examples="\n".join(shown))

    def planner_prompt(self, instruction: str, objects: ObjectEstimate, knowledge: DomainKnowledge) -> str:
        return render(
            "baseline_planner",
            instruction=instruction.strip(),
            types=describe_types(self.domain),
            predicates=describe_predicates(self.domain, knowledge),
            actions=describe_actions(self.domain, knowledge),
            objects=self._objects_block(objects, knowledge),
            examples=self._examples_block(),
        )

    def reviser_prompt(
        self, task: _Task, initial_plan: Sequence[PlanStep], feedback: Feedback, history: History
    ) -> str:
        rounds = "\n".join(
            render("baseline_round", number=str(number), feedback=earlier.render(), revision=plan_lines(plan))
            for number, (plan, earlier) in enumerate(zip(history.plans, history.feedbacks), start=1)
        )
        return render(
            "baseline_reviser",
            instruction=task.instruction.strip(),
            types=describe_types(self.domain),
            predicates=describe_predicates(self.domain, task.knowledge),
            actions=describe_actions(self.domain, task.knowledge),
            objects=self._objects_block(task.objects, task.knowledge),
            first_plan=plan_lines(initial_plan),
            rounds=rounds or "(none: this is the first revision)",
            feedback=feedback.render(),
        )

    def revision_prompt(self, context: EpisodeContext, feedback: Feedback, history: History) -> str:
        """The reviser's user turn for an episode's context (what `revise` sends; `prompts show` prints it)."""
        task = _Task(context.instruction, context.knowledge or self.knowledge or load_knowledge(), context.data["objects"])
        return self.reviser_prompt(task, context.data["initial_plan"], feedback, history)

    # -- the two operations --------------------------------------------------------------------

    def initial(self, instruction: str, observation: Observation, knowledge: DomainKnowledge) -> Proposal:
        """Detect the objects, then ask for the plan (the answer's context holds the objects, `data["objects"]`);
        raises `ModelError` if a call fails."""
        if not isinstance(instruction, str) or not instruction.strip():
            raise InputError("the instruction is empty")
        if not observation.image_png:
            raise InputError("the baseline detects objects in the scene image, but the observation has none")
        ledger = CallLedger()
        objects = self.objects.estimate(observation.image_png, knowledge, observation.robots, ledger)
        notes = list(objects.notes)
        if objects.error is not None:
            return Proposal(plan=(), notes=tuple(notes), model_calls=tuple(ledger.dicts()), model_time_s=ledger.time_s,
                            error=f"object estimator: {objects.error}",
                            context=self.resume(instruction, observation, knowledge, objects, ()))
        parts: list[Any] = [self.planner_prompt(instruction, objects, knowledge)]
        if self.include_image:
            parts.append(ImagePart(observation.image_png))
        messages = [ChatMessage.system(render("baseline_planner_system")), ChatMessage.user(*parts)]
        templates = ("baseline_planner_system", "baseline_planner") + (("examples_block", "example_plan") if self.examples else ())
        proposal = self._ask(PLANNER_PURPOSE, messages, objects, ledger, notes, templates)
        return replace(proposal, context=self.resume(instruction, observation, knowledge, objects, proposal.plan or ()))

    def resume(self, instruction: str, observation: Observation, knowledge: DomainKnowledge | None,
               objects: ObjectEstimate, initial_plan_steps: Sequence[PlanStep]) -> EpisodeContext:
        """The episode's context (as `initial` returns it): REVISE needs the detected objects and
        the first plan again."""
        chosen = knowledge if knowledge is not None else (self.knowledge or load_knowledge())
        return EpisodeContext(instruction, observation, chosen,
                              data={"objects": objects, "initial_plan": tuple(initial_plan_steps)})

    def revise(self, context: EpisodeContext, feedback: Feedback, history: History) -> Proposal:
        """A complete revised plan from the motion-level feedback; raises `ModelError` if a call fails."""
        if not isinstance(context, EpisodeContext) or "objects" not in context.data:
            raise TypeError("revise() takes the episode's context (Proposal.context from initial(), or resume())")
        task = _Task(context.instruction, context.knowledge or self.knowledge or load_knowledge(), context.data["objects"])
        ledger = CallLedger()
        messages = [
            ChatMessage.system(render("baseline_planner_system")),
            ChatMessage.user(self.revision_prompt(context, feedback, history)),
        ]
        templates = ("baseline_planner_system", "baseline_reviser") + (("baseline_round",) if history.plans else ())
        return replace(self._ask(REVISER_PURPOSE, messages, task.objects, ledger, [], templates), context=context)

    def _ask(
        self, purpose: str, messages: list[ChatMessage], objects: ObjectEstimate, ledger: CallLedger, notes: list[str],
        templates: Sequence[str] = (),
    ) -> Proposal:
        types = objects.types
        exchange = converse(
            self.speaker,
            purpose,
            messages,
            lambda text: parse_plan(text, self.domain, types),
            ledger,
            expected=EXPECTED,
            retries=self.retries,
            json_schema=PLAN_SCHEMA,
            schema_name="plan",
            templates=templates,
        )
        if exchange.value is None:
            notes.append(f"{purpose}: no usable plan after {exchange.rounds} rounds")
            return Proposal(plan=(), notes=tuple(notes), model_calls=tuple(ledger.dicts()), model_time_s=ledger.time_s,
                            error=f"{purpose}: {exchange.error}")
        notes.append(f"{purpose}: {len(exchange.value)} steps (answer round {exchange.rounds})")
        return Proposal(plan=tuple(exchange.value), notes=tuple(notes), model_calls=tuple(ledger.dicts()),
                        model_time_s=ledger.time_s)
