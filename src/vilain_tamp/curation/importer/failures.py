"""The authors' failure_problems/: recorded wrong interpretations, attached to their problem.

A file `failure_problems/problemN.pddl` is the authors' wrong interpretation of the problem
`success_problems/problemN.pddl` (or `problems/problemN.pddl`) of the same folder: the same
scene and instruction with a fact missing (an `isNotFree`) or one too many (a `CanNotReach`).
It is not a problem of its own; it is kept in the problem's folder as
`recorded_failures/NN.pddl`, translated into this domain like the ground truth is (types,
spelling, the domain, requirements, facts of predicates this domain lacks: pddl.py), but
with the authors' facts kept as they wrote them, since they are the mistake on record: nothing is
derived from the scene. A two-argument `(CanNotReach robot object)` gets the object's location as
its third. The translation must pass the strict reader; `lacks` and `adds` say how it differs
from the authors' ground truth, translated the same way.
"""

from __future__ import annotations

from pathlib import Path

from vilain_tamp.curation.importer.layout import FileRefused, read_text
from vilain_tamp.curation.importer.pddl import Translation, TranslationFailed, translate_problem
from vilain_tamp.curation.importer.report import Change, FailureAttachment, ImportIssue
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem

FOLDER = "recorded_failures"


def authored_problem(translation: Translation, name: str) -> tuple[Problem, list[Change]]:
    """The authors' problem as they wrote it, in this domain's terms: their facts, not the scene's."""
    file, objects = translation.file, dict(translation.objects)
    changes: list[Change] = []
    init: set[Atom] = set()
    where = {a.args[0]: a.args[1] for a in translation.init if a.predicate == "At" and len(a.args) == 2}
    facts = list(translation.init)
    for args in translation.cannot_reach:
        if len(args) == 2 and args[1] in where:
            atom = Atom("CanNotReach", (*args, where[args[1]]))
            changes.append(Change(file, "cannot_reach", f"(CanNotReach {' '.join(args)})", str(atom),
                                  "two arguments: the object's location in the initial state is the third"))
            facts.append(atom)
        elif len(args) == 3:
            facts.append(Atom("CanNotReach", args))
        else:
            changes.append(Change(file, "cannot_reach", f"(CanNotReach {' '.join(args)})", "",
                                  "neither (robot, object, location) nor (robot, object) with the object at a location"))
    for atom in facts:
        gone = [arg for arg in atom.args if arg not in objects]
        if gone:
            changes.append(Change(file, "fact_removed", str(atom), "", f"mentions {', '.join(gone)}, which the problem "
                                  "may not use"))
        else:
            init.add(atom)
    return Problem(name, "cooking", objects, frozenset(init), translation.goal), changes


def _difference(mine: Problem, truth: Problem) -> tuple[tuple[str, ...], tuple[str, ...]]:
    lacks = [str(a) for a in sorted(truth.init - mine.init)]
    adds = [str(a) for a in sorted(mine.init - truth.init)]
    lacks += [f"goal {g}" for g in truth.goal if g not in mine.goal]
    adds += [f"goal {g}" for g in mine.goal if g not in truth.goal]
    lacks += [f"object {n} - {t}" for n, t in truth.objects.items() if mine.objects.get(n) != t]
    adds += [f"object {n} - {t}" for n, t in mine.objects.items() if truth.objects.get(n) != t]
    return tuple(lacks), tuple(adds)


def attach_failure(root: Path, rel: str, index: int, truth: Translation, name: str,
                   domain: Domain) -> FailureAttachment | list[ImportIssue]:
    """The failure file `rel` translated and compared with its ground truth `truth`, or why it cannot be."""
    try:
        translation = translate_problem(read_text(root, rel), rel, domain)
    except FileRefused as refused:
        return [refused.issue]
    except TranslationFailed as failed:
        return list(failed.issues)
    problem, changes = authored_problem(translation, f"{name}_recorded_failure_{index}")
    text = write_problem(problem)
    parsed = parse_problem(text, domain)
    if not parsed.ok:
        return [ImportIssue(rel, i.kind, i.message, i.line, i.column, "translated") for i in parsed.issues]
    lacks, adds = _difference(problem, authored_problem(truth, name)[0])
    return FailureAttachment(f"{FOLDER}/{index:02d}.pddl", rel, text, lacks, adds, tuple(translation.changes) + tuple(changes))


def attach_failures(root: Path, files: tuple[str, ...], truth: Translation, name: str, domain: Domain,
                    warnings: list[ImportIssue]) -> list[FailureAttachment]:
    """A problem's failure files, translated and compared with it; a warning for each that cannot be kept."""
    out: list[FailureAttachment] = []
    for rel in files:
        attached = attach_failure(root, rel, len(out) + 1, truth, name, domain)
        if isinstance(attached, FailureAttachment):
            out.append(attached)
        else:
            warnings.extend(ImportIssue(i.file, i.kind, i.message + "; this recorded failure is not kept", i.line,
                                        i.column, i.stage) for i in attached)
    return out
