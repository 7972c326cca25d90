"""Corrective planning without a model: the feedback of a failed attempt becomes an edited problem.

ViLaIn-REVISE asks a model to read the feedback and rewrite the problem; the rules reviser makes
the edits the paper describes by rule, so the corrective loop (Algorithm 1) can run offline and
its behaviour is known exactly:

- motion failure (unreachable pose, collision, ...) -> add the `CanNotReach` fact of the failed
  phase, so the planner chooses another arm; a fact that is already there (the same failure
  again) or was withdrawn as making the problem unsolvable is skipped for the next candidate;
- invalid problem -> apply the validator's suggestions, drop facts naming undeclared objects and
  `CanNotReach` facts of the wrong arity;
- unsolvable -> withdraw the `CanNotReach` facts the previous revision added;
- unknown object (grounding) -> drop the object and every fact that mentions it.

Every revision returns the whole problem and notes naming each fact added or removed and why;
nothing is changed silently and a revision that changes nothing says so.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Collection, Iterable, Sequence

from vilain_tamp.interpreter.base import History
from vilain_tamp.motion.failures import Failure
from vilain_tamp.motion.feedback import Feedback
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.issues import Issue
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem import Problem, parse_problem, write_problem
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol, read

__all__ = ["Revision", "revise_problem", "REACH_REASONS"]

CAN_NOT_REACH = "CanNotReach"
#: Motion failure kinds that mean "this arm cannot act on that object there".
REACH_REASONS = frozenset({"no_ik", "collision", "cartesian_incomplete", "no_path", "skill_pose_infeasible"})
#: For each action, the (object, location) argument pairs a reach failure can be blamed on, as
#: indices into the step's arguments after the robot, most plausible first.
_REACH_PAIRS: dict[str, tuple[tuple[int, int], ...]] = {
    "pick": ((0, 1),),
    "place": ((0, 1),),
    "equip_tool": ((0, 1),),
    "unequip_tool": ((0, 1),),
    "fixture": ((0, 1),),
    "slice": ((1, 2),),
    "clean_up": (),
}
_SERVE_GRASP_FIRST = ((0, 1), (0, 2))
_SERVE_PLACE_FIRST = ((0, 2), (0, 1))
_GRASP_WORDS = frozenset({"grasp", "pick", "pregrasp", "approach", "lift", "grip", "grab"})
_PLACE_WORDS = frozenset({"place", "release", "lower", "put", "drop", "deposit"})
_MAX_FIX_ROUNDS = 3


@dataclass(frozen=True)
class Revision:
    """The revised problem text, what changed, and why (the notes go into the episode record)."""

    problem_text: str
    added: tuple[Atom, ...] = ()
    removed: tuple[Atom, ...] = ()
    notes: tuple[str, ...] = ()
    changed: bool = False
    error: str | None = None  # set when no usable problem could be produced


@dataclass
class _Draft:
    """A revision being built."""

    text: str
    notes: list[str] = field(default_factory=list)
    added: list[Atom] = field(default_factory=list)
    removed: list[Atom] = field(default_factory=list)
    changed: bool = False
    error: str | None = None

    def done(self) -> Revision:
        if not self.changed:
            self.notes.append("the revised problem is identical to the previous one")
        return Revision(self.text, tuple(self.added), tuple(self.removed), tuple(self.notes), self.changed, self.error)


def revise_problem(
    initial_problem: str,
    feedback: Feedback,
    history: History,
    domain: Domain,
    *,
    scene_objects: Collection[str] | None = None,
) -> Revision:
    """Revise the latest problem (the last of `history.problems`, else the initial one) from feedback.

    `scene_objects`, when known, names what the scene really has; it tells an unknown object
    apart from the other arguments of a failed step.
    """
    chain = [initial_problem, *history.problems]
    draft = _Draft(chain[-1])
    round_name = "the initial problem" if len(chain) == 1 else f"revision {len(chain) - 1}"
    draft.notes.append(f"revising {round_name} after {feedback.source} feedback '{feedback.kind}'")
    if feedback.kind == "unknown_object" or feedback.reason == "unknown_object":
        _drop_unknown_objects(draft, feedback, domain, scene_objects)
    elif feedback.source == "motion":
        _add_reach_fact(draft, feedback, chain, domain)
    elif feedback.source == "task_planner" and feedback.kind == "invalid_problem":
        _fix_invalid(draft, feedback, domain)
    elif feedback.source == "task_planner" and feedback.kind == "unsolvable":
        _undo_reach_facts(draft, chain, domain)
    elif feedback.kind == "timeout":
        draft.notes.append(
            "the task planner ran out of time; the problem itself is not known to be wrong, so nothing is changed"
        )
    else:
        draft.notes.append(
            f"the rules reviser has no rule for {feedback.source} feedback of kind '{feedback.kind}'; nothing is changed"
        )
    return draft.done()


# --------------------------------------------------------------------------------- helpers
def _parsed(text: str, domain: Domain) -> tuple[Problem | None, list[Issue]]:
    parsed = parse_problem(text, domain)
    return parsed.problem, parsed.issues


def _reach_facts(problem: Problem, domain: Domain) -> set[Atom]:
    name = domain.predicate_name(CAN_NOT_REACH) or CAN_NOT_REACH
    return {atom for atom in problem.init if atom.predicate == name}


def _replace_problem(draft: _Draft, problem: Problem) -> None:
    text = write_problem(problem)
    draft.changed = draft.changed or text != draft.text
    draft.text = text


# --------------------------------------------------------------------------------- motion
def _add_reach_fact(draft: _Draft, feedback: Feedback, chain: Sequence[str], domain: Domain) -> None:
    problem, issues = _parsed(draft.text, domain)
    if problem is None:
        draft.error = "the problem to revise does not parse: " + "; ".join(issue.render() for issue in issues[:3])
        draft.notes.append(draft.error)
        return
    action = domain.action_name(feedback.failed_action or "") or feedback.failed_action
    where = f"step {feedback.failed_step}" if feedback.failed_step is not None else "a step"
    if feedback.reason not in REACH_REASONS:
        draft.notes.append(
            f"motion failed at {where} ({action}) for reason '{feedback.reason}', which is not a reachability "
            "failure; no CanNotReach fact explains it, so nothing is added"
        )
        return
    robot = _robot(feedback, problem, domain)
    if robot is None:
        draft.notes.append(
            f"motion failed at {where} ({action}), but the feedback names no robot of the problem "
            f"(robot={feedback.robot!r}); nothing is added"
        )
        return
    pairs, why = _candidate_pairs(action, feedback)
    if why:
        draft.notes.append(why)
    if not pairs:
        if action == "clean_up":
            draft.notes.append(
                f"clean_up by {robot} failed ({feedback.reason}); clean_up acts at no location, so no CanNotReach "
                "fact can express it; nothing is added"
            )
        elif action not in _REACH_PAIRS:
            draft.notes.append(f"the rules reviser knows no reach fact for action '{action}'; nothing is added")
        return
    rejected = _withdrawn_reach_facts(chain, problem, domain)
    predicate = domain.predicate_name(CAN_NOT_REACH) or CAN_NOT_REACH
    args = tuple(feedback.objects)
    for obj_index, loc_index in pairs:
        if max(obj_index, loc_index) >= len(args):
            draft.notes.append(
                f"the feedback gives {len(args)} argument(s) after the robot for {action} ({', '.join(args) or 'none'}); "
                "too few to name the object and location"
            )
            continue
        obj = problem.object_name(args[obj_index]) or args[obj_index]
        loc = problem.object_name(args[loc_index]) or args[loc_index]
        fact = Atom(predicate, (robot, obj, loc))
        if obj not in problem.objects or loc not in problem.objects:
            draft.notes.append(f"{fact} names an object the problem does not declare; skipped")
            continue
        if fact in problem.init:
            draft.notes.append(
                f"{fact} is already in the problem: the same failure repeated; trying the next most plausible fact"
            )
            continue
        if fact in rejected:
            draft.notes.append(
                f"{fact} was withdrawn earlier because the problem became unsolvable with it; not adding it again"
            )
            continue
        _replace_problem(draft, problem.with_init_added([fact]))
        draft.added.append(fact)
        draft.notes.append(
            f"added {fact}: {action} by {robot} failed at {where} ({feedback.reason}), so {robot} is taken not to "
            f"reach {obj} at {loc} and the planner must use another arm or another way"
        )
        return
    draft.notes.append(
        f"every CanNotReach fact that could explain the failure of {action} by {robot} is already in the problem "
        "or was withdrawn; nothing is added"
    )


def _robot(feedback: Feedback, problem: Problem, domain: Domain) -> str | None:
    """The acting arm: the feedback's robot, else the robot of its failures, if the problem declares it."""
    for candidate in [feedback.robot, *(failure.robot for failure in feedback.failures)]:
        if candidate:
            name = problem.object_name(candidate)
            if name is not None and domain.is_subtype(problem.objects[name], "robot"):
                return name
    return None


def _candidate_pairs(action: str | None, feedback: Feedback) -> tuple[tuple[tuple[int, int], ...], str | None]:
    if action != "serve_food":
        return _REACH_PAIRS.get(action or "", ()), None
    phase, stage = _failed_phase(feedback.failures, action, feedback.failed_step)
    if phase == "grasp":
        return _SERVE_GRASP_FIRST, f"serve_food failed in its grasping phase (stage '{stage}'): blaming the source first"
    if phase == "place":
        return _SERVE_PLACE_FIRST, f"serve_food failed in its placing phase (stage '{stage}'): blaming the destination first"
    return _SERVE_PLACE_FIRST, "the failures do not show which phase of serve_food failed; blaming the destination first"


def _words(name: str) -> list[str]:
    """Lower-case words of a stage name or type: 'grasp_serve_food_7' and 'SimpleGrasp' alike."""
    spaced = re.sub(r"([a-z0-9])([A-Z])", r"\1 \2", name)
    return [word for word in re.split(r"[^A-Za-z0-9]+", spaced.lower()) if word]


def _stage_phase(name: str) -> str | None:
    for word in _words(name):
        if word in _GRASP_WORDS:
            return "grasp"
        if word in _PLACE_WORDS:
            return "place"
    return None


def _failed_phase(failures: Iterable[Failure], action: str, step: int | None) -> tuple[str | None, str | None]:
    """'place' if any failure lies in a placing sub-stage (the search got past grasping), else 'grasp' if one lies
    in a grasping sub-stage, else None; with the stage name that showed it."""
    container = f"{action}_{step}" if step is not None else None
    seen: dict[str, str] = {}
    for failure in failures:
        phase = None
        for name in failure.stage_path:
            if name == container or name == action:
                continue
            phase = _stage_phase(name)
            if phase:
                seen.setdefault(phase, name)
                break
        if phase is None and failure.stage_type and _stage_phase(failure.stage_type):
            seen.setdefault(_stage_phase(failure.stage_type), failure.stage_type)  # type: ignore[arg-type]
    for phase in ("place", "grasp"):
        if phase in seen:
            return phase, seen[phase]
    return None, None


def _withdrawn_reach_facts(chain: Sequence[str], latest: Problem, domain: Domain) -> set[Atom]:
    """CanNotReach facts that an earlier problem of the chain had and the latest no longer has."""
    earlier: set[Atom] = set()
    for text in chain[:-1]:
        problem, _ = _parsed(text, domain)
        if problem is not None:
            earlier |= _reach_facts(problem, domain)
    return earlier - latest.init


# --------------------------------------------------------------------------------- unsolvable
def _undo_reach_facts(draft: _Draft, chain: Sequence[str], domain: Domain) -> None:
    latest, issues = _parsed(draft.text, domain)
    if latest is None:
        draft.error = "the problem to revise does not parse: " + "; ".join(issue.render() for issue in issues[:3])
        draft.notes.append(draft.error)
        return
    if len(chain) < 2:
        draft.notes.append(
            "the initial problem is unsolvable and no CanNotReach fact was added by a revision; the rules reviser "
            "has nothing to undo"
        )
        return
    # The most recent revision that changed the CanNotReach facts (revisions that changed nothing
    # are skipped: the unsolvability still came after that change).
    now = _reach_facts(latest, domain)
    added: list[Atom] = []
    by = ""
    for index in range(len(chain) - 2, -1, -1):
        previous, _ = _parsed(chain[index], domain)
        if previous is None:
            continue
        before = _reach_facts(previous, domain)
        if before != now:
            added, by = sorted(now - before), f"revision {index + 1}"
            break
    if not added:
        draft.notes.append(
            "the problem is unsolvable, but the last revision added no CanNotReach fact; the rules reviser has "
            "nothing to undo"
        )
        return
    _replace_problem(draft, latest.with_init_removed(added))
    for fact in added:
        draft.removed.append(fact)
        draft.notes.append(
            f"removed {fact}: the problem became unsolvable after {by} added it, so the restriction is withdrawn"
        )


# --------------------------------------------------------------------------------- unknown objects
def _unknown_names(feedback: Feedback, problem: Problem, scene_objects: Collection[str] | None) -> list[str]:
    """The objects the feedback says do not exist, in the problem's spelling."""
    details = feedback.details or {}
    named: list[str] = []
    for key in ("unknown_objects", "unknown_object", "object"):
        value = details.get(key)
        if isinstance(value, str):
            named.append(value)
        elif isinstance(value, (list, tuple)):
            named.extend(str(item) for item in value)
    for failure in feedback.failures:
        if failure.kind == "unknown_object":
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
    draft: _Draft, feedback: Feedback, domain: Domain, scene_objects: Collection[str] | None
) -> None:
    problem, issues = _parsed(draft.text, domain)
    if problem is None:
        draft.error = "the problem to revise does not parse: " + "; ".join(issue.render() for issue in issues[:3])
        draft.notes.append(draft.error)
        return
    unknown = _unknown_names(feedback, problem, scene_objects)
    if not unknown:
        draft.notes.append(
            f"the feedback reports an unknown object, but names none the problem declares "
            f"(objects={list(feedback.objects)}, details={ {k: v for k, v in (feedback.details or {}).items()} }); "
            "nothing is dropped"
        )
        return
    gone = set(unknown)
    init = {atom for atom in problem.init if not gone & set(atom.args)}
    goal = tuple(literal for literal in problem.goal if not gone & set(literal.atom.args))
    objects = {name: kind for name, kind in problem.objects.items() if name not in gone}
    revised = Problem(problem.name, problem.domain_name, objects, init, goal, problem.requirements)
    _replace_problem(draft, revised)
    for name in unknown:
        draft.notes.append(f"dropped object {name}: the scene has no such object")
    for atom in sorted(problem.init - init):
        draft.removed.append(atom)
        draft.notes.append(f"removed {atom} from the initial state: it mentions a dropped object")
    for literal in problem.goal:
        if literal not in goal:
            draft.removed.append(literal.atom)
            draft.notes.append(f"removed {literal} from the goal: it mentions a dropped object")
    if not goal:
        draft.error = "no goal is left after dropping the unknown objects"
        draft.notes.append(draft.error)


# --------------------------------------------------------------------------------- invalid problems
@dataclass(frozen=True)
class _Edit:
    start: int
    end: int
    replacement: str
    note: str


def _issues_of(feedback: Feedback) -> list[Issue] | None:
    raw = (feedback.details or {}).get("issues")
    if not isinstance(raw, (list, tuple)):
        return None
    issues: list[Issue] = []
    for entry in raw:
        if isinstance(entry, Issue):
            issues.append(entry)
        elif isinstance(entry, dict) and isinstance(entry.get("kind"), str):
            issues.append(
                Issue(
                    entry["kind"],
                    str(entry.get("message", "")),
                    entry.get("line"),
                    entry.get("column"),
                    entry.get("text"),
                    entry.get("suggestion"),
                )
            )
    return issues


def _fix_invalid(draft: _Draft, feedback: Feedback, domain: Domain) -> None:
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
    section = next((node for node in chain if node.head in (":init", ":goal")), None)
    if section is None:
        return None
    target = fact
    parent = ancestors[-1] if ancestors else None
    if parent is not None and parent.head == "not":
        target = parent
    return target, section.head  # type: ignore[return-value]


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
        if issue.kind == "wrong_arity" and isinstance(node, SList):
            head = node.items[0] if node.items else None
            if isinstance(head, Symbol) and domain.predicate_name(head.text) == reach:
                dropped = _fact_to_drop(ancestors, node)
                if dropped is not None:
                    target, section = dropped
                    snippet = " ".join(text[target.start : target.end].split())
                    edits.append(_drop(text, target, f"removed {snippet} from {section} ({where}): {reach} takes "
                                                         "three arguments (robot item location)"))
                    continue
            unfixed.append(f"not fixed ({where}): {issue.message}")
            continue
        if issue.kind == "unknown_object" and isinstance(node, Symbol) and not issue.suggestion:
            fact = ancestors[-1] if ancestors else None
            dropped = _fact_to_drop(ancestors[:-1], fact) if fact is not None else None
            if dropped is not None:
                target, section = dropped
                snippet = " ".join(text[target.start : target.end].split())
                edits.append(_drop(text, target, f"removed {snippet} from {section} ({where}): '{node.text}' is not "
                                                     "an object of the problem"))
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

