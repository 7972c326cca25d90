"""Proposers: from an instruction and an observation to a PDDL problem (or a plan), and its revision.

A `Proposer` (base.py) has Algorithm 1's two operations: `initial` (ViLaIn-INITIAL) and `revise`
(ViLaIn-REVISE), each answering a `Proposal` (a problem text or a plan) given the `History` of
earlier rounds; `corrective_loop` (corrective.py) is Algorithm 1's loop over a proposer, under a
`Policy` that says when to stop early. The problem proposers are `Interpreter`s:
`RulesInterpreter` (`rules/`) does both without a model (an instruction reader and a rules
reviser, for offline runs and tests); `ViLaInInterpreter` (`vilain/`) asks a vision-language
model through the three estimators and the `Reviser`. `BaselinePlanner` is the VLM-as-a-planner baseline,
which proposes the action sequence itself. Names are imported on first use, so
`import vilain_tamp.interpreter` loads no model client.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".base" for name in ("EpisodeContext", "History", "Interpreter", "Proposal", "Proposer")},
    **{name: ".corrective" for name in ("STOP_EARLY", "Correction", "Policy", "Round", "corrective_loop")},
    "RulesInterpreter": ".rules.interpreter",
    "ViLaInInterpreter": ".vilain.interpreter",
    "Reviser": ".vilain.reviser",
    "BaselinePlanner": ".baseline",
    "REACH_REASONS": ".rules.reviser",
    "revise_problem": ".rules.reviser",
    **{name: ".rules.goal" for name in ("GoalParse", "InstructionError", "parse_goal", "tokenize")},
    "ArmConstraint": ".rules.constraints",
    "apply_arm_constraints": ".rules.constraints",
    **{name: ".vilain.answers" for name in ("AnswerError", "LabelledBox", "parse_boxes", "parse_plan", "parse_problem_answer")},
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
