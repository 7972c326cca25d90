"""Corrective planning without a model: the feedback of a failed attempt becomes an edited problem.

ViLaIn-REVISE asks a model to read the feedback and rewrite the problem; the rules reviser makes
the edits the paper describes by rule, so the corrective loop (Algorithm 1) can run offline and
its behaviour is known exactly:

- motion failure (unreachable pose, collision, ...) -> add the `CanNotReach` fact of the failed
  phase, so the planner chooses another arm; a fact that is already there (the same failure
  again) or was withdrawn as making the problem unsolvable is skipped for the next candidate;
  an arm–arm collision or one with a location's wall is named in the note (`revise_rules.reach`);
- a step the world contradicts (`state_mismatch`) -> the wrong initial `At` fact replaced by the
  world's location, or, when another arm holds the object, a `CanNotReach` fact for the acting
  arm (`revise_rules.state`);
- an object that comes to rest nowhere in its target (a `PLACEMENT_KINDS` cause: slides off, rests on
  the rim, falls out, no room) -> the goal moved to another free location
  when the instruction leaves the location open, else the task is declared infeasible
  (`Edit.infeasible`) and the goal kept (`revise_rules.fit`);
- a finished plan the dense re-check rejected (`validation`) -> nothing: a motion planner fault;
- invalid problem -> apply the validator's suggestions, drop facts naming undeclared objects and
  `CanNotReach` facts of the wrong arity;
- unsolvable -> withdraw the `CanNotReach` facts the previous revision added;
- unknown object (grounding) -> drop the object and every fact that mentions it.

Every revision returns the whole problem and notes naming each fact added or removed and why;
nothing is changed silently and a revision that changes nothing says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Collection, Iterable, Sequence

from vilain_tamp.contract.failures import PLACEMENT_KINDS, FailureKind
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.contract.issues import Issue
from vilain_tamp.interpreter.base import History
from vilain_tamp.interpreter.rules.revision.draft import (
    CAN_NOT_REACH,
    Draft,
    Edit,
    drop_objects,
    parse_latest,
    parsed,
    reach_facts,
    replace_problem,
)
from vilain_tamp.interpreter.rules.revision.fit import revise_for_fit
from vilain_tamp.interpreter.rules.revision.reach import REACH_REASONS, add_reach_fact
from vilain_tamp.interpreter.rules.revision.state import correct_state
from vilain_tamp.symbolic import issues as issue_kinds
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol, read

__all__ = ["Edit", "revise_problem", "REACH_REASONS"]

_MAX_FIX_ROUNDS = 3


def revise_problem(
    initial_problem: str,
    feedback: Feedback,
    history: History,
    domain: Domain,
    *,
    scene_objects: Collection[str] | None = None,
    instruction: str | None = None,
) -> Edit:
    """Revise the latest problem (the last of `history.problems`, else the initial one) from feedback.

    `scene_objects`, when known, names what the scene really has; it tells an unknown object
    apart from the other arguments of a failed step. `instruction`, when known, decides whether
    a goal location may change (an object that does not fit where the instruction says stays a
    failure); without it no goal is moved.
    """
    chain = [initial_problem, *history.problems]
    draft = Draft(chain[-1])
    round_name = "the initial problem" if len(chain) == 1 else f"revision {len(chain) - 1}"
    draft.notes.append(f"revising {round_name} after {feedback.source} feedback '{feedback.kind}'")
    motion = feedback.source is FeedbackSource.MOTION
    task_planner = feedback.source is FeedbackSource.TASK_PLANNER
    if feedback.kind is FeedbackKind.UNKNOWN_OBJECT or feedback.reason is FailureKind.UNKNOWN_OBJECT:
        _drop_unknown_objects(draft, feedback, domain, scene_objects)
    elif motion and (feedback.kind is FeedbackKind.VALIDATION or feedback.reason is FailureKind.VALIDATION):
        draft.notes.append(
            "the finished plan failed the independent dense re-check of its motions"
            + (f" ({feedback.failures[0].comment})" if feedback.failures and feedback.failures[0].comment else "")
            + ": a fault of the motion planner, not of the problem; the rules reviser cannot fix it, so nothing "
            "is changed"
        )
    elif motion and feedback.reason is FailureKind.STATE_MISMATCH:
        correct_state(draft, feedback, chain, domain)
    elif motion and feedback.reason in PLACEMENT_KINDS:
        revise_for_fit(draft, feedback, history.feedbacks, chain, domain, instruction)
    elif motion:
        add_reach_fact(draft, feedback, chain, domain)
    elif task_planner and feedback.kind is FeedbackKind.INVALID_PROBLEM:
        _fix_invalid(draft, feedback, domain)
    elif task_planner and feedback.kind is FeedbackKind.UNSOLVABLE:
        _undo_reach_facts(draft, chain, domain)
    elif feedback.kind is FeedbackKind.TIMEOUT:
        draft.notes.append(
            "the task planner ran out of time; the problem itself is not known to be wrong, so nothing is changed"
        )
    else:
        draft.notes.append(
            f"the rules reviser has no rule for {feedback.source} feedback of kind '{feedback.kind}'; nothing is changed"
        )
    return draft.done()


# --------------------------------------------------------------------------------- unsolvable
def _undo_reach_facts(draft: Draft, chain: Sequence[str], domain: Domain) -> None:
    latest = parse_latest(draft, domain)
    if latest is None:
        return
    if len(chain) < 2:
        draft.notes.append(
            "the initial problem is unsolvable and no CanNotReach fact was added by a revision; the rules reviser "
            "has nothing to undo"
        )
        return
    # The most recent revision that changed the CanNotReach facts (revisions that changed nothing
    # are skipped: the unsolvability still came after that change).
    now = reach_facts(latest, domain)
    added: list[Atom] = []
    by = ""
    for index in range(len(chain) - 2, -1, -1):
        previous = parsed(chain[index], domain)
        if previous is None:
            continue
        before = reach_facts(previous, domain)
        if before != now:
            added, by = sorted(now - before), f"revision {index + 1}"
            break
    if not added:
        draft.notes.append(
            "the problem is unsolvable, but the last revision added no CanNotReach fact; the rules reviser has "
            "nothing to undo"
        )
        return
    replace_problem(draft, latest.with_init_removed(added))
    for fact in added:
        draft.removed.append(fact)
        draft.notes.append(
            f"removed {fact}: the problem became unsolvable after {by} added it, so the restriction is withdrawn"
        )


# --------------------------------------------------------------------------------- unknown objects
def _unknown_names(feedback: Feedback, problem: Problem, scene_objects: Collection[str] | None) -> list[str]:
    """The objects the feedback says do not exist, in the problem's spelling."""
    named: list[str] = list(feedback.unknown_objects)
    for failure in feedback.failures:
        if failure.kind is FailureKind.UNKNOWN_OBJECT:
            named.extend(failure.objects)
    if not named:
        if scene_objects is not None:
            named = [name for name in feedback.objects if name not in scene_objects]
        elif len(feedback.objects) == 1:
            named = list(feedback.objects)
    if scene_objects is not None:
        named = [name for name in named if name not in scene_objects]
    found: list[str] = []
    for name in named:
        declared = problem.object_name(name)
        if declared is not None and declared not in found:
            found.append(declared)
    return found


def _drop_unknown_objects(
    draft: Draft, feedback: Feedback, domain: Domain, scene_objects: Collection[str] | None
) -> None:
    problem = parse_latest(draft, domain)
    if problem is None:
        return
    unknown = _unknown_names(feedback, problem, scene_objects)
    if not unknown:
        draft.notes.append(
            f"the feedback reports an unknown object, but names none the problem declares "
            f"(objects={list(feedback.objects)}, details={feedback.to_dict()['details']}); "
            "nothing is dropped"
        )
        return
    drop_objects(draft, problem, unknown, "the scene has no such object")


# --------------------------------------------------------------------------------- invalid problems
@dataclass(frozen=True)
class _Edit:
    start: int
    end: int
    replacement: str
    note: str


def _issues_of(feedback: Feedback) -> list[Issue] | None:
    """The task planner's issues as the symbolic level's (None when it reported none)."""
    if feedback.issues is None:
        return None
    return [Issue(i.kind, i.message, i.line, i.column, i.text, i.suggestion) for i in feedback.issues]


def _parsed(text: str, domain: Domain) -> tuple[Problem | None, list[Issue]]:
    result = parse_problem(text, domain)
    return result.problem, result.issues


def _fix_invalid(draft: Draft, feedback: Feedback, domain: Domain) -> None:
    issues = _issues_of(feedback)
    if issues is None:
        _, issues = _parsed(draft.text, domain)
        draft.notes.append("the feedback carries no issues; using the validator's issues for the latest problem")
    for round_number in range(_MAX_FIX_ROUNDS + 1):
        edits, unfixed = _plan_edits(draft.text, issues, domain)
        if round_number > 0 and edits:
            draft.notes.append(f"re-checking the fixed problem found {len(issues)} more issue(s)")
        draft.notes.extend(unfixed)
        if not edits:
            break
        draft.text = _apply(draft.text, edits)
        draft.changed = True
        draft.notes.extend(edit.note for edit in sorted(edits, key=lambda edit: edit.start))
        problem, issues = _parsed(draft.text, domain)
        if problem is not None:
            draft.text = write_problem(problem)
            draft.notes.append("the fixed problem is valid")
            return
    problem, issues = _parsed(draft.text, domain)
    if problem is not None:
        draft.text = write_problem(problem)
        return
    draft.error = "the problem is still invalid: " + "; ".join(issue.render() for issue in issues[:3])
    draft.notes.append(draft.error)


def _offset(text: str, line: int | None, column: int | None) -> int | None:
    if line is None or column is None or line < 1 or column < 1:
        return None
    lines = text.split("\n")
    if line > len(lines) or column > len(lines[line - 1]) + 1:
        return None
    return sum(len(text) + 1 for text in lines[: line - 1]) + column - 1


def _walk(forms: list[Node]) -> Iterable[tuple[list[SList], Node]]:
    """(ancestors, node) pairs in document order."""
    stack: list[tuple[list[SList], Node]] = [([], form) for form in reversed(forms)]
    while stack:
        ancestors, node = stack.pop()
        yield ancestors, node
        if isinstance(node, SList):
            stack.extend((ancestors + [node], child) for child in reversed(node.items))


def _fact_to_drop(ancestors: list[SList], fact: SList) -> tuple[SList, str] | None:
    """The node to delete for a fact (its (not ...) wrapper in a goal) and the section it is in."""
    chain = ancestors + [fact]
    section = next((node.head for node in chain if node.head is not None and node.head in (":init", ":goal")), None)
    if section is None:
        return None
    target = fact
    parent = ancestors[-1] if ancestors else None
    if parent is not None and parent.head == "not":
        target = parent
    return target, section


def _plan_edits(text: str, issues: Sequence[Issue], domain: Domain) -> tuple[list[_Edit], list[str]]:
    tree = read(text)
    by_start: dict[int, tuple[list[SList], Node]] = {}
    for ancestors, node in _walk(tree.forms):
        by_start.setdefault(node.start, (ancestors, node))
    reach = domain.predicate_name(CAN_NOT_REACH) or CAN_NOT_REACH
    edits: list[_Edit] = []
    unfixed: list[str] = []
    for issue in issues:
        where = f"{issue.line}:{issue.column}" if issue.line is not None else "?"
        start = _offset(text, issue.line, issue.column)
        found = by_start.get(start) if start is not None else None
        if found is None:
            unfixed.append(f"not fixed ({where}): {issue.kind}: {issue.message}")
            continue
        ancestors, node = found
        if issue.kind == issue_kinds.WRONG_ARITY and isinstance(node, SList):
            head = node.items[0] if node.items else None
            if isinstance(head, Symbol) and domain.predicate_name(head.text) == reach:
                dropped = _fact_to_drop(ancestors, node)
                if dropped is not None:
                    edits.append(_drop_fact(text, dropped, where, f"{reach} takes three arguments (robot item location)"))
                    continue
            unfixed.append(f"not fixed ({where}): {issue.message}")
            continue
        if issue.kind == issue_kinds.UNKNOWN_OBJECT and isinstance(node, Symbol) and not issue.suggestion:
            fact = ancestors[-1] if ancestors else None
            dropped = _fact_to_drop(ancestors[:-1], fact) if fact is not None else None
            if dropped is not None:
                edits.append(_drop_fact(text, dropped, where, f"'{node.text}' is not an object of the problem"))
                continue
            unfixed.append(f"not fixed ({where}): {issue.message}")
            continue
        if issue.suggestion and issue.text and text.startswith(issue.text, node.start):
            end = node.start + len(issue.text)
            edits.append(_Edit(node.start, end, issue.suggestion,
                               f"replaced '{issue.text}' by '{issue.suggestion}' at {where} ({issue.kind}, as the "
                               "validator suggested)"))
            continue
        unfixed.append(f"not fixed ({where}): {issue.kind}: {issue.message}")
    return _without_overlaps(edits), unfixed


def _drop_fact(text: str, dropped: tuple[SList, str], where: str, why: str) -> _Edit:
    """Delete a fact found by `_fact_to_drop`, noting what it was, from which section and why."""
    target, section = dropped
    snippet = " ".join(text[target.start : target.end].split())
    return _drop(text, target, f"removed {snippet} from {section} ({where}): {why}")


def _drop(text: str, node: SList, note: str) -> _Edit:
    """Delete a node and, if it stood alone on its line, the whole line."""
    start, end = node.start, node.end
    line_start = text.rfind("\n", 0, start) + 1
    line_end = text.find("\n", end)
    line_end = len(text) if line_end < 0 else line_end
    if not text[line_start:start].strip() and not text[end:line_end].strip():
        start, end = line_start, min(line_end + 1, len(text))
    return _Edit(start, end, "", note)


def _without_overlaps(edits: list[_Edit]) -> list[_Edit]:
    """Keep the outermost of overlapping edits (dropping a fact beats renaming inside it)."""
    kept: list[_Edit] = []
    for edit in sorted(edits, key=lambda edit: (edit.start, -edit.end)):
        if kept and edit.start < kept[-1].end:
            continue
        kept.append(edit)
    return kept


def _apply(text: str, edits: list[_Edit]) -> str:
    for edit in sorted(edits, key=lambda edit: edit.start, reverse=True):
        text = text[: edit.start] + edit.replacement + text[edit.end :]
    return text

