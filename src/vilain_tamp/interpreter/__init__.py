"""Interpreters: from an instruction and an observation to a PDDL problem, and its revision.

An `Interpreter` (base.py) has Algorithm 1's two operations: `initial` (ViLaIn-INITIAL) and
`revise` (ViLaIn-REVISE). `RulesInterpreter` does both without a model (an instruction reader
and a rules reviser, for offline runs and tests); `ViLaInInterpreter` asks a vision-language
model through the three estimators (`estimators/`) and the `Reviser`; `BaselinePlanner` is the
VLM-as-a-planner baseline, which writes the action sequence itself. Names are imported on
first use, so `import vilain_tamp.interpreter` loads no model client.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".base" for name in ("EpisodeContext", "History", "Interpretation", "Interpreter", "Observation")},
    "RulesInterpreter": ".rules",
    "ViLaInInterpreter": ".vilain",
    "Reviser": ".reviser",
    **{name: ".baseline" for name in ("BaselinePlanner", "PlanHistory", "PlanProposal")},
    "REACH_REASONS": ".rules_reviser",
    "revise_problem": ".rules_reviser",
    **{name: ".instructions" for name in ("GoalParse", "InstructionError", "parse_goal", "tokenize")},
    "ArmConstraint": ".constraints",
    "apply_arm_constraints": ".constraints",
    **{name: ".answers" for name in ("AnswerError", "LabelledBox", "parse_boxes", "parse_plan", "parse_problem_answer")},
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
