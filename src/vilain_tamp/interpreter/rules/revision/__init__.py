"""The rules of the rules reviser, one kind of feedback per module.

`reviser.revise_problem` (one level up) chooses the rule; `draft` holds the revision being built and
the edits the rules share; `reach` turns a motion failure into a `CanNotReach` fact; `state`
corrects initial facts the world contradicts; `fit` answers an object too large for its target;
`wording` tells which locations an instruction names. Names are imported on first use.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    "Draft": ".draft",
    "Edit": ".draft",
    **{name: ".reach" for name in (
        "REACH_REASONS", "Collision", "add_first_reach_fact", "add_reach_fact", "reach_pairs", "read_collision",
    )},
    **{name: ".state" for name in ("Mismatch", "correct_state", "read_mismatch")},
    **{name: ".fit" for name in ("Fit", "read_fit", "revise_for_fit")},
    **{name: ".wording" for name in ("LocationWords", "family_of", "location_words")},
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
