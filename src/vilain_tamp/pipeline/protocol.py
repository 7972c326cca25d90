"""The protocols an episode may run corrective planning under: the paper's Algorithm 1, or the
robust loop this project runs by default.

Why two: numbers meant to stand beside the paper's Table 1 must come from the loop the paper
describes, where every model answer is one task-planning attempt and the loop makes exactly
N_CP,max revisions unless a plan is found. The robust loop spends fewer planner calls and more
model calls: an answer that fails validation is sent back inside its estimator or revision (not a
round of corrective planning, not counted in #TP), and the loop stops early, reusing earlier
results, when retrying cannot help (docs/design.md, section 1). A sweep runs one protocol.
"""

from __future__ import annotations

from dataclasses import dataclass

from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.corrective import PAPER, STOP_EARLY, Policy

__all__ = ["DEFAULT_PROTOCOL", "PROTOCOLS", "Protocol", "protocol_named"]


@dataclass(frozen=True)
class Protocol:
    """How corrective planning runs: when it stops, and what an unusable model answer is."""

    name: str
    policy: Policy
    #: how often an estimator or the reviser sends an unusable answer back before giving up
    answer_retries: int
    #: a proposal that says it is unusable (`Proposal.error`) is a failed task-planning attempt as it
    #: stands, not planned on its best-effort text
    unusable_fails: bool
    description: str


PROTOCOLS: dict[str, Protocol] = {
    "robust": Protocol("robust", STOP_EARLY, answer_retries=2, unusable_fails=False,
                       description="unusable answers re-asked up to 2 times inside a stage; corrective planning "
                                   "stops early when retrying cannot help and reuses earlier results"),
    "paper": Protocol("paper", PAPER, answer_retries=0, unusable_fails=True,
                      description="Algorithm 1 as written: an unusable answer is a failed task-planning attempt, "
                                  "exactly N_CP,max revisions unless a plan is found, every revision planned"),
}
DEFAULT_PROTOCOL = "robust"


def protocol_named(name: str) -> Protocol:
    """The protocol of that name; `InputError` naming the choices otherwise."""
    protocol = PROTOCOLS.get(name)
    if protocol is None:
        raise InputError(f"unknown protocol '{name}' (protocols: {', '.join(PROTOCOLS)})", argument="protocol")
    return protocol
