"""Validation of untrusted problem text: a corpus of malformed problems, each answered with the
right issue kind, a position and no exception; plus fuzzing and the internal-error path."""

from __future__ import annotations

import random
from typing import Callable

import pytest

from vilain_tamp.symbolic import (
    Domain,
    builtin_domain_path,
    example_problem_path,
    issues as kinds,
    list_example_problems,
    parse_problem,
    validate as validate_module,
    validate_problem,
)

BASE = example_problem_path("slice_and_serve").read_text(encoding="utf-8")
GOAL = "(:goal (and\n    (isSliced cucumber)\n    (Served cucumber bowl)\n  ))"
assert GOAL in BASE


def edit(old: str, new: str) -> Callable[[], str]:
    def make() -> str:
        assert old in BASE, old
        return BASE.replace(old, new, 1)

    return make


def goal(formula: str) -> Callable[[], str]:
    return edit(GOAL, f"(:goal {formula})")


def text(value: object) -> Callable[[], object]:
    return lambda: value


# name -> (input factory, expected kind of the first issue, expected line of the first issue or None)
CORPUS: dict[str, tuple[Callable[[], object], str, int | None]] = {
    "unclosed atom": (edit("(HandEmpty a_bot)", "(HandEmpty a_bot"), kinds.SYNTAX, 12),
    "extra closing paren": (edit("(HandEmpty a_bot)", "(HandEmpty a_bot))"), kinds.SYNTAX, 13),
    "missing final paren": (lambda: BASE.rstrip()[:-1], kinds.SYNTAX, 3),
    "stray closing paren at the end": (lambda: BASE + ")", kinds.SYNTAX, None),
    "misspelled predicate": (edit("(HandEmpty a_bot)", "(HandEmtpy a_bot)"), kinds.UNKNOWN_PREDICATE, 12),
    "invented predicate": (edit("(HandEmpty a_bot)", "(Frobnicated a_bot)"), kinds.UNKNOWN_PREDICATE, 12),
    "unknown predicate in goal": (goal("(and (IsCut cucumber))"), kinds.UNKNOWN_PREDICATE, 22),
    "too many arguments": (edit("(HandEmpty a_bot)", "(HandEmpty a_bot b_bot)"), kinds.WRONG_ARITY, 12),
    "CanNotReach with two arguments": (
        edit("(CanNotReach a_bot knife knife_holder)", "(CanNotReach a_bot knife)"), kinds.WRONG_ARITY, 20,
    ),
    "unknown object in init": (edit("(At cucumber tray)", "(At cucumbr tray)"), kinds.UNKNOWN_OBJECT, 14),
    "undeclared object in goal": (goal("(and (Served cucumber bowl2))"), kinds.UNKNOWN_OBJECT, 22),
    "type mismatch": (edit("(HandEmpty a_bot)", "(HandEmpty knife)"), kinds.TYPE_MISMATCH, 12),
    "missing goal": (lambda: BASE[: BASE.index("(:goal")] + ")\n", kinds.MISSING_SECTION, None),
    "missing init": (
        lambda: BASE[: BASE.index("(:init")] + BASE[BASE.index("(:goal") :], kinds.MISSING_SECTION, None,
    ),
    "missing objects": (lambda: BASE.replace(BASE[BASE.index("(:objects") : BASE.index("(:init")], ""),
                        kinds.MISSING_SECTION, None),
    "missing domain": (edit("(:domain cooking)", ""), kinds.MISSING_SECTION, None),
    "empty file": (text(""), kinds.EMPTY, 1),
    "only comments and blanks": (text("; the model said nothing\n\n   \n"), kinds.EMPTY, 1),
    "binary junk": (text(b"PK\x03\x04\x14\x00\x00\x00\x08\x00" + bytes(range(256))), kinds.NOT_TEXT, None),
    "invalid utf-8": (text(b"(define (problem p) \xff\xfe)"), kinds.NOT_TEXT, 1),
    "escape character": (edit("(HandEmpty a_bot)", "(HandEmpty \x1b[31ma_bot)"), kinds.NOT_TEXT, 12),
    "not a string": (text(None), kinds.NOT_TEXT, None),
    "5 MB file": (text("(define (problem p) " + "(At apple tray) " * 330_000 + ")"), kinds.TOO_LARGE, None),
    "nesting too deep": (text("(" * 200 + ")" * 200), kinds.TOO_LARGE, 1),
    "undeclared type": (edit("cucumber - food", "cucumber - vegetable"), kinds.UNDECLARED_TYPE, 8),
    "object without a type": (edit("bowl plate - location", "bowl plate - location spoon"), kinds.MISSING_TYPE, 9),
    "either type": (edit("knife - tool", "knife - (either tool food)"), kinds.UNSUPPORTED_CONSTRUCT, 7),
    "root type object": (edit("knife - tool", "knife - tool thing - object"), kinds.UNSUPPORTED_CONSTRUCT, 7),
    "dangling dash": (edit("bowl plate - location", "bowl plate -"), kinds.SYNTAX, 9),
    "duplicate object": (edit("knife - tool", "knife knife - tool"), kinds.DUPLICATE_OBJECT, 7),
    "duplicate object differing in case": (edit("knife - tool", "knife - tool Knife - tool"), kinds.DUPLICATE_OBJECT, 7),
    "object named like a type": (edit("knife - tool", "knife food - tool"), kinds.NAME_CLASH, 7),
    "object named like a keyword": (edit("knife - tool", "knife and - tool"), kinds.NAME_CLASH, 7),
    "number as object name": (edit("knife - tool", "knife 7 - tool"), kinds.INVALID_NAME, 7),
    "wrong domain name": (edit("(:domain cooking)", "(:domain kitchen)"), kinds.WRONG_DOMAIN, 4),
    "domain text instead of a problem": (lambda: builtin_domain_path().read_text(), kinds.SYNTAX, None),
    "disjunctive goal": (goal("(or (isSliced cucumber) (Served cucumber bowl))"), kinds.UNSUPPORTED_CONSTRUCT, 22),
    "universal goal": (goal("(forall (?f - food) (isSliced ?f))"), kinds.UNSUPPORTED_CONSTRUCT, 22),
    "existential goal": (goal("(and (exists (?f - food) (isSliced ?f)))"), kinds.UNSUPPORTED_CONSTRUCT, 22),
    "implication in goal": (goal("(imply (isSliced cucumber) (Served cucumber bowl))"), kinds.UNSUPPORTED_CONSTRUCT, 22),
    "double negation in goal": (goal("(not (not (isSliced cucumber)))"), kinds.UNSUPPORTED_CONSTRUCT, 22),
    "contradictory goal": (goal("(and (isSliced cucumber) (not (isSliced cucumber)))"), kinds.CONTRADICTORY_GOAL, 22),
    "empty goal": (goal("(and)"), kinds.EMPTY_GOAL, 22),
    "goal without formula": (edit(GOAL, "(:goal)"), kinds.EMPTY_GOAL, 22),
    "two goal formulas without and": (goal("(isSliced cucumber) (Served cucumber bowl)"), kinds.SYNTAX, 22),
    "number as argument": (edit("(At cucumber tray)", "(At cucumber 3)"), kinds.UNSUPPORTED_CONSTRUCT, 14),
    "numeric fluent in init": (edit("(HandEmpty a_bot)", "(= (total-cost) 0)"), kinds.UNSUPPORTED_CONSTRUCT, 12),
    "metric section": (lambda: BASE.rstrip()[:-1] + "(:metric minimize (total-cost)))\n",
                       kinds.UNSUPPORTED_CONSTRUCT, 26),
    "requirement the domain lacks": (
        edit("(:domain cooking)", "(:domain cooking)\n  (:requirements :strips :fluents)"), kinds.UNSUPPORTED_CONSTRUCT, 5,
    ),
    "negative fact in init": (edit("(HandEmpty a_bot)", "(not (HandEmpty a_bot))"), kinds.UNSUPPORTED_CONSTRUCT, 12),
    "init wrapped in and": (edit("(HandEmpty a_bot)\n    (HandEmpty b_bot)", "(and (HandEmpty a_bot) (HandEmpty b_bot))"),
                            kinds.SYNTAX, 12),
    "variable in init": (edit("(At cucumber tray)", "(At ?x tray)"), kinds.UNBOUND_VARIABLE, 14),
    "misspelled section": (edit("(:goal", "(:goals"), kinds.UNKNOWN_SECTION, 22),
    "section without colon": (edit("(:init", "(init"), kinds.UNKNOWN_SECTION, 11),
    "goal before init": (
        lambda: BASE[: BASE.index("(:init")] + BASE[BASE.index("(:goal") :].rstrip()[:-1]
        + BASE[BASE.index("(:init") : BASE.index("(:goal")] + ")\n",
        kinds.SECTION_ORDER, 15,
    ),
    "init before objects": (
        lambda: BASE[: BASE.index("(:objects")] + BASE[BASE.index("(:init") : BASE.index("(:goal")]
        + BASE[BASE.index("(:objects") : BASE.index("(:init")] + BASE[BASE.index("(:goal") :],
        kinds.SECTION_ORDER, None,
    ),
    "duplicate init section": (edit("(:goal", "(:init (HandEmpty a_bot))\n  (:goal"), kinds.DUPLICATE_SECTION, 22),
    "stray text after the closing paren": (lambda: BASE + "\nI hope this helps!\n", kinds.SYNTAX, 28),
    "markdown fence": (lambda: "```pddl\n" + BASE + "```\n", kinds.SYNTAX, 1),
    "prose instead of PDDL": (text("Sure! First pick the cucumber, then slice it."), kinds.SYNTAX, 1),
    "two problems in one text": (lambda: BASE + BASE, kinds.SYNTAX, 29),
    "problem without a name": (edit("(problem slice_and_serve)", "(problem)"), kinds.SYNTAX, 3),
    "accented object name": (edit("(At cucumber tray)", "(At cucumbér tray)"), kinds.INVALID_NAME, 14),
    "zero-width space in a predicate": (edit("(HandEmpty a_bot)", "(Hand\u200bEmpty a_bot)"), kinds.INVALID_NAME, 12),
    "no-break space between tokens": (edit("(At cucumber tray)", "(At\u00a0cucumber tray)"), kinds.INVALID_NAME, 14),
    "emoji object": (edit("(At cucumber tray)", "(At \U0001f952 tray)"), kinds.INVALID_NAME, 14),
    "curly quotes": (edit("(At cucumber tray)", "(At \u201ccucumber\u201d tray)"), kinds.INVALID_NAME, 14),
}


@pytest.fixture(scope="module")
def reports(domain: Domain) -> dict[str, validate_module.ValidationReport]:
    return {name: validate_problem(make(), domain) for name, (make, _, _) in CORPUS.items()}  # type: ignore[arg-type]  # non-text too, on purpose


def test_the_corpus_is_large_and_distinct() -> None:
    inputs = [make() for make, _, _ in CORPUS.values()]
    assert len(CORPUS) >= 30
    assert len({repr(value) for value in inputs}) == len(inputs)
    assert len({kind for _, kind, _ in CORPUS.values()}) >= 20


@pytest.mark.parametrize("name", list(CORPUS))
def test_malformed_problem_gets_the_right_issue(reports, name: str) -> None:
    _, kind, line = CORPUS[name]
    report = reports[name]
    assert not report.valid and report.problem is None
    assert report.issues, name
    first = report.issues[0]
    assert first.kind == kind, [issue.render() for issue in report.issues]
    assert first.kind in kinds.ALL_KINDS
    if line is not None:
        assert first.line == line, first.render()
        assert first.column is not None and first.column >= 1
    assert first.message and first.message[0].islower() or first.message[0] in "'(:"
    for issue in report.issues:
        assert set(issue.to_dict()) == {"kind", "message", "line", "column", "text", "suggestion"}
        assert issue.kind != kinds.INTERNAL_ERROR


@pytest.mark.parametrize(
    "name, suggestion",
    [
        ("misspelled predicate", "HandEmpty"),
        ("unknown object in init", "cucumber"),
        ("undeclared object in goal", "bowl"),
        ("wrong domain name", "cooking"),
        ("misspelled section", ":goal"),
        ("section without colon", ":init"),
        ("accented object name", "cucumber"),
        ("unclosed atom", "(HandEmpty a_bot)"),
        ("zero-width space in a predicate", "HandEmpty"),
    ],
)
def test_suggestions(reports, name: str, suggestion: str) -> None:
    assert reports[name].issues[0].suggestion == suggestion


def test_the_typo_is_reported_like_a_compiler(reports) -> None:
    issue = reports["misspelled predicate"].issues[0]
    assert (issue.line, issue.column, issue.text) == (12, 6, "HandEmtpy")
    assert issue.render("problem.pddl") == (
        "problem.pddl:12:6: unknown_predicate: 'HandEmtpy' is not a predicate of domain cooking "
        "(did you mean 'HandEmpty'?)"
    )


def test_messages_say_what_was_expected(reports) -> None:
    arity = reports["CanNotReach with two arguments"].issues[0]
    assert "takes 3 arguments" in arity.message and "?robot - robot ?obj - item ?loc - location" in arity.message
    assert "got 2" in arity.message and arity.text == "(CanNotReach a_bot knife)"
    mismatch = reports["type mismatch"].issues[0]
    assert "'knife' is a tool" in mismatch.message and "must be a robot" in mismatch.message
    assert "a_bot, b_bot" in mismatch.message
    assert "U+200B ZERO WIDTH SPACE" in reports["zero-width space in a predicate"].issues[0].message
    assert "food" in reports["undeclared type"].issues[0].message  # lists the declared types
    assert ":goal" in reports["missing goal"].issues[0].message


def test_independent_mistakes_are_all_reported(domain: Domain) -> None:
    text = BASE.replace("(HandEmpty a_bot)", "(HandEmtpy a_bot)").replace("(At cucumber tray)", "(At cucumbr tray)")
    text = text.replace("(CanNotReach a_bot knife knife_holder)", "(CanNotReach a_bot knife)")
    report = validate_problem(text, domain)
    assert [issue.kind for issue in report.issues] == [kinds.UNKNOWN_PREDICATE, kinds.UNKNOWN_OBJECT, kinds.WRONG_ARITY]
    assert [issue.line for issue in report.issues] == [12, 14, 20]


def test_issue_lists_are_capped(domain: Domain) -> None:
    text = BASE.replace("(HandEmpty a_bot)", " ".join(f"(Bogus{i} a_bot)" for i in range(200)))
    report = validate_problem(text, domain)
    assert len(report.issues) <= 51 and report.issues[-1].kind == kinds.TOO_MANY_ISSUES


def test_pddl_is_case_insensitive(domain: Domain) -> None:
    text = BASE.replace("(HandEmpty a_bot)", "(HANDEMPTY A_Bot)").replace("(:init", "(:INIT").replace("(define", "(DEFINE")
    report = validate_problem(text, domain)
    assert report.valid, report.render()


@pytest.mark.parametrize("name", list_example_problems())
def test_examples_are_valid_for_us_and_for_unified_planning(domain: Domain, name: str) -> None:
    report = validate_problem(example_problem_path(name).read_bytes(), domain, cross_check=True)
    assert report.valid and report.issues == [] and report.problem is not None
    assert report.to_dict() == {"valid": True, "issues": []}


def test_windows_line_endings_tabs_and_bom_are_fine(domain: Domain) -> None:
    text = "\ufeff" + BASE.replace("\n", "\r\n").replace("    ", "\t")
    assert validate_problem(text, domain).valid


def _mutations(seed: int, count: int) -> list[str]:
    rng = random.Random(seed)
    pieces = ["(", ")", " ", "\n", "-", "?x", ":init", "and", "not", "At", "é", "\u00a0", "3", ";", "knife", "(:goal"]
    out = []
    for _ in range(count):
        text = BASE
        for _ in range(rng.randint(1, 4)):
            position = rng.randrange(len(text))
            action = rng.random()
            if action < 0.4:
                text = text[:position] + text[position + rng.randint(1, 12) :]
            elif action < 0.8:
                text = text[:position] + rng.choice(pieces) + text[position:]
            else:
                other = rng.randrange(len(text))
                text = text[:position] + text[other : other + rng.randint(1, 20)] + text[position:]
        out.append(text)
    return out


def test_fuzzed_problems_never_crash_the_reader(domain: Domain) -> None:
    accepted = []
    for text in _mutations(seed=7, count=400):
        report = validate_problem(text, domain, cross_check=False)
        assert all(issue.kind != kinds.INTERNAL_ERROR for issue in report.issues), report.render()
        assert report.valid == (report.problem is not None) == (not report.issues)
        for issue in report.issues:
            assert issue.line is None or issue.line >= 1
        if report.valid:
            accepted.append(text)
    # What our reader accepts, unified-planning accepts too (a sample, to keep the test fast).
    for text in accepted[:8]:
        assert validate_problem(text, domain, cross_check=True).valid


def test_bugs_become_internal_errors_not_input_errors(domain: Domain, monkeypatch) -> None:
    def broken(text: str, domain: Domain):
        raise KeyError("oops")

    monkeypatch.setattr(validate_module, "read_problem_sections", broken)
    report = validate_problem(BASE, domain)
    assert not report.valid
    assert [issue.kind for issue in report.issues] == [kinds.INTERNAL_ERROR]
    assert "bug in vilain-tamp" in report.issues[0].message and "KeyError" in report.issues[0].message


def test_unified_planning_disagreement_is_reported(domain: Domain, monkeypatch) -> None:
    import vilain_tamp.symbolic.up_check as up_check

    class Refusing:
        def parse_problem_string(self, domain_text: str, problem_text: str) -> None:
            raise SyntaxError("Not able to handle: (x) found at line: 3, col 5 to line: 3, col 9")

    import unified_planning.io

    monkeypatch.setattr(unified_planning.io, "PDDLReader", Refusing)
    issues = up_check.cross_check(BASE, domain)
    assert [(issue.kind, issue.line, issue.column) for issue in issues] == [
        (kinds.REJECTED_BY_UNIFIED_PLANNING, 3, 5)
    ]
    assert issues[0].text == "(define (problem slice_and_serve)"


def test_parse_problem_builds_on_validation(domain: Domain) -> None:
    bad = parse_problem(BASE.replace("(HandEmpty a_bot)", "(HandEmtpy a_bot)"), domain)
    assert bad.problem is None and bad.issues[0].kind == kinds.UNKNOWN_PREDICATE and not bad.ok
    good = parse_problem(BASE, domain)
    assert good.ok and good.problem is not None and good.problem.name == "slice_and_serve"


def test_big_adversarial_problems_are_read_in_linear_time(domain: Domain) -> None:
    """Thousands of objects and unknown names: suggestions must not make reading quadratic
    (this would take minutes if they did; no timing is asserted)."""
    objects = " ".join(f"o{i}" for i in range(20_000))
    init = " ".join(f"(HandEmpty p{i})" for i in range(5_000))
    text = f"(define (problem p) (:domain cooking) (:objects {objects} - robot) (:init {init}) (:goal (HandEmpty o1)))"
    report = validate_problem(text, domain, cross_check=False)
    assert report.issues[0].kind == kinds.UNKNOWN_OBJECT and report.issues[-1].kind == kinds.TOO_MANY_ISSUES
    assert len(report.issues) == 51
