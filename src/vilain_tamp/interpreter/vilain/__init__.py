"""ViLaIn, the model-driven interpreter (paper IV): a vision-language model writes the problem.

`interpreter` is the proposer (`ViLaInInterpreter`): INITIAL asks the three estimators
(`estimators/`: objects with their boxes, the initial state, the goal) and REVISE the `Reviser`
(`reviser`), which re-prompts with the failure feedback. Every answer is read strictly by
`answers/` before anything uses it. The prompts are the package data `interpreter/prompts/`.
Names are imported on first use, so importing the package loads no model client.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    "ViLaInInterpreter": ".interpreter",
    "Reviser": ".reviser",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
