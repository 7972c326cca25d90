"""The rules interpreter: ViLaIn's two operations without a model, for offline runs and tests.

It reads what a model cannot: the scene description the observation was rendered from. Objects
and initial facts come from `tamp.facts` (the one place that relates scene geometry to symbols),
the goal from the instruction reader (with where things appear in the camera image, for "the
plate on the right"), and revisions from the rules reviser. Its problems deliberately state no
reach (`CanNotReach`): like ViLaIn, it learns that from motion feedback, so the corrective loop of
Algorithm 1 is exercised rather than bypassed. Only when an instruction asks for "one arm"
without naming it does it ask the scene which arm can reach what the goal involves
(arm_choice.py), so that "one arm" means an arm that can.
"""

from __future__ import annotations

import re

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import EpisodeContext, History, Interpreter, Proposal
from vilain_tamp.interpreter.rules.arm_choice import reach_chooser
from vilain_tamp.interpreter.rules.goal import InstructionError, parse_goal
from vilain_tamp.interpreter.rules.reviser import revise_problem
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge, load_knowledge
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem
from vilain_tamp.tamp.facts import scene_facts, scene_image_places, scene_objects, scene_workspaces

__all__ = ["RulesInterpreter"]


def _problem_name(scene_name: str) -> str:
    """A PDDL name from a scene name (letters, digits, '_' and '-', starting with a letter)."""
    name = re.sub(r"[^A-Za-z0-9_-]", "_", scene_name or "scene")
    return name if name[:1].isalpha() else f"p_{name}"


class RulesInterpreter(Interpreter):
    """Scene description + instruction reader -> problem; feedback -> rule-based revision."""

    name = "rules"

    def __init__(self, domain: Domain | None = None, knowledge: DomainKnowledge | None = None) -> None:
        self.domain = domain if domain is not None else load_domain()
        self.knowledge = knowledge

    def initial(self, instruction: str, observation: Observation, knowledge: DomainKnowledge) -> Proposal:
        """Objects and initial facts from the scene, goals from the instruction; no CanNotReach facts."""
        scene = observation.scene
        if scene is None:
            raise InputError("the rules interpreter reads the scene description, but the observation has none")
        robots = observation.robots
        if robots is not None:
            unknown = [robot for robot in robots if robot not in scene.robot_names]
            if unknown:
                raise InputError(
                    f"the task allows robot(s) {', '.join(unknown)}, which scene {scene.name!r} does not have "
                    f"(it has {', '.join(scene.robot_names)})"
                )
        knowledge = knowledge if knowledge is not None else self.knowledge or load_knowledge()
        objects = scene_objects(scene, robots)
        init = scene_facts(scene, robots)
        locations_of_items = {item.name: item.on for item in scene.items if item.on in objects}
        goal = parse_goal(instruction, objects, knowledge, locations_of_items, scene_image_places(scene),
                          scene_workspaces(scene), reach_chooser(scene))
        if goal.robots is not None:  # the instruction's arm phrases ("with the right arm") restrict them further
            slicing = [lit for lit in goal.literals if lit.atom.predicate == "isSliced"]
            if slicing and len(goal.robots) < 2:  # one arm holds the food down, the other cuts
                raise InstructionError(
                    f"slicing needs both arms (one holds the food down, the other cuts), but the instruction "
                    f"allows only {', '.join(goal.robots)}")
            robots = goal.robots
            objects = scene_objects(scene, robots)
            init = scene_facts(scene, robots)
        problem = Problem(_problem_name(scene.name), self.domain.name, objects, frozenset(init), goal.literals)
        text = write_problem(problem)
        notes = [
            f"objects from scene {scene.name!r}: {len(objects)} ({', '.join(objects)})",
            f"initial state from the scene: {len(init)} facts; no CanNotReach facts (they are learnt from "
            "motion feedback)",
        ]
        if robots is not None:
            source = "the instruction" if goal.robots is not None else "the task"
            notes.append(f"arms restricted to {', '.join(robots)} (by {source})")
        notes.append("goal: " + " ".join(str(literal) for literal in goal.literals))
        notes.extend(goal.notes)
        error = None
        parsed = parse_problem(text, self.domain)
        if not parsed.ok:  # a bug here, or a scene/instruction the domain cannot express
            error = "the problem does not validate: " + "; ".join(issue.render() for issue in parsed.issues[:3])
            notes.append(error)
        context = self.resume(instruction, observation, knowledge, text)
        return Proposal(problem_text=text, notes=tuple(notes), error=error, context=context)

    def resume(self, instruction: str, observation: Observation, knowledge: DomainKnowledge | None,
               initial_problem: str) -> EpisodeContext:
        """The episode's context: REVISE tells an unknown object from a step's other arguments by
        the scene's names, and whether a goal location may move by the instruction's words."""
        context = EpisodeContext(instruction, observation, knowledge, initial_problem)
        scene = observation.scene
        if scene is not None:
            context.data["scene_objects"] = frozenset(
                [robot.name for robot in scene.robots] + list(scene.location_names) + list(scene.item_names))
        return context

    def revise(self, context: EpisodeContext, feedback: Feedback, history: History) -> Proposal:
        """Apply the rules reviser to the latest problem; the notes list every fact added or removed.

        A task that cannot be done as instructed is reported as `infeasible` (the problem text is
        still the best effort), so the corrective loop stops and the record says why.
        """
        if not isinstance(context, EpisodeContext):
            raise TypeError("revise() takes the episode's context (Proposal.context from initial(), or resume())")
        revision = revise_problem(
            context.initial_problem,
            feedback,
            history,
            self.domain,
            scene_objects=context.data.get("scene_objects"),
            instruction=context.instruction,
        )
        infeasible = f"the task cannot be done as instructed: {revision.infeasible}" if revision.infeasible else None
        return Proposal(problem_text=revision.problem_text, notes=revision.notes, error=revision.error,
                        infeasible=infeasible, context=context)
