"""Problems as PDDL text: the one way a `Problem` becomes text, deterministic and readable.

The same problem is always the same text (facts sorted, objects of one type on one line), so
texts can be compared, cached and shown to people and models alike.
"""

from __future__ import annotations

from typing import Mapping

from vilain_tamp.symbolic.logic import sorted_atoms
from vilain_tamp.symbolic.problem.value import Problem


def _object_lines(objects: Mapping[str, str]) -> list[str]:
    """Consecutive objects of one type share a line: `a_bot b_bot - robot`."""
    lines: list[str] = []
    group: list[str] = []
    group_type: str | None = None
    for name, kind in objects.items():
        if group and kind != group_type:
            lines.append(" ".join(group) + f" - {group_type}")
            group = []
        group.append(name)
        group_type = kind
    if group:
        lines.append(" ".join(group) + f" - {group_type}")
    return lines


def write_problem(problem: Problem) -> str:
    """PDDL text for a problem: deterministic (sorted facts) and indented for people."""
    indent = "    "
    out = [f"(define (problem {problem.name})", f"  (:domain {problem.domain_name})"]
    if problem.requirements:
        out.append("  (:requirements " + " ".join(problem.requirements) + ")")
    out.append("  (:objects")
    out.extend(indent + line for line in _object_lines(problem.objects))
    out.append("  )")
    out.append("  (:init")
    out.extend(indent + str(atom) for atom in sorted_atoms(problem.init))
    out.append("  )")
    out.append("  (:goal (and")
    out.extend(indent + str(literal) for literal in problem.goal)
    out.append("  ))")
    out.append(")")
    return "\n".join(out) + "\n"
