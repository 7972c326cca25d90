"""The rules interpreter: Algorithm 1's two operations without a model, for offline runs and tests.

`interpreter` is the proposer (`RulesInterpreter`): INITIAL reads the instruction with the
semantic reader (`reading/`, whose phrasing corpus is `phrasing/`; `goal` turns its frames into
goal literals, `lexicon` names the objects an instruction mentions, `constraints` and
`arm_choice` which arms it allows) and writes the problem from the scene; REVISE is the rules
reviser (`reviser`), one rule per kind of feedback (`revision/`). Names are imported on first use.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    "RulesInterpreter": ".interpreter",
    "revise_problem": ".reviser",
    "REACH_REASONS": ".reviser",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
