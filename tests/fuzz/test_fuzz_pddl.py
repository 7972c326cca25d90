"""Fuzz: PDDL problems (and domains) against the validator, `vilain-tamp validate` and `plan`.

Seeds are the shipped benchmark problems; inputs are their mutations, soups of PDDL tokens,
random problems built from the domain's own predicates (right and wrong arities and types),
arbitrary text and bytes. The contract: `validate_problem` never raises and never reports an
`internal_error` (a swallowed crash), its report is consistent, and a valid problem written back
out reads as valid again; the commands exit 0/1/2, print one line of error on 2 and no traceback.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from hypothesis import given, strategies as st

from tests.fuzz.contract import Case
from tests.fuzz.mutations import mutated_text, nasty_text, pick, token_soup
from tests.fuzz.seeds import Pool, domain_text, pddl_tokens, problem_texts, problems
from tests.fuzz.tally import examples
from vilain_tamp.errors import InputError
from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.problem import write_problem
from vilain_tamp.symbolic.validate import ValidationReport, validate_problem

DOMAIN = load_domain()


@st.composite
def random_problem(draw) -> str:
    """A problem over the domain's types and predicates, with some arities, types and names wrong."""
    types = [t for t in DOMAIN.types if t != "object"] + ["object", "fruit", "Robot"]
    objects = draw(st.dictionaries(pick(list(pddl_tokens())[:200] + ["apple", "x1", "a_bot", "tray"]),
                                   st.sampled_from(types), min_size=0, max_size=8))
    names = list(objects) or ["a_bot"]
    predicates = list(DOMAIN.predicates) + ["isCooked", "at", "AT"]

    def atom() -> str:
        name = draw(st.sampled_from(predicates))
        params = DOMAIN.predicates.get(name, ())
        arity = len(params) if draw(st.integers(0, 4)) else draw(st.integers(0, 4))
        return f"({name} {' '.join(draw(st.sampled_from(names)) for _ in range(arity))})"

    def literal() -> str:
        return atom() if draw(st.booleans()) else f"(not {atom()})"

    init = " ".join(atom() for _ in range(draw(st.integers(0, 8))))
    goal = " ".join(literal() for _ in range(draw(st.integers(0, 5))))
    goal_form = draw(st.sampled_from(["(and {})", "{}", "(or {})", "(and (and {}))"])).format(goal)
    declared = " ".join(f"{name} - {kind}" for name, kind in objects.items())
    header = draw(st.sampled_from(["(:domain cooking)", "(:domain cooking) (:requirements :strips :typing)",
                                   "(:domain kitchen)", ""]))
    return f"(define (problem {draw(st.sampled_from(['p', 'p-1', '1p', 'problem']))}) {header} " \
           f"(:objects {declared}) (:init {init}) (:goal {goal_form}))"


def problem_inputs() -> st.SearchStrategy[str | bytes]:
    seeds = problem_texts()
    tokens = pddl_tokens()
    return st.one_of(
        mutated_text(seeds, tokens),
        mutated_text(seeds, tokens, most=12),
        token_soup(tokens),
        random_problem(),
        st.text(max_size=300),
        st.binary(max_size=600),
        mutated_text(seeds, tokens, most=2).map(lambda t: t.encode("utf-16", "surrogatepass")),
        mutated_text(seeds, tokens, most=2).map(lambda t: t.encode("latin-1", "replace")),
        st.builds(lambda t, junk: t.encode("utf-8") + junk, mutated_text(seeds, tokens, most=1), st.binary(max_size=8)),
    )


def check_report(case: Case, report: ValidationReport, domain: Domain, *, round_trip: bool = True) -> None:
    """What every report must satisfy, whatever the input."""
    if not case.check(isinstance(report, ValidationReport), "validate_problem returned no report", repr(report)):
        return
    for issue in report.issues:
        if issue.kind == kinds.INTERNAL_ERROR:
            site = issue.message.rsplit(" at ", 1)[-1].split(")")[0] if " at " in issue.message else "?"
            case.traceback(f"internal_error at {site}", issue.message)
        case.check(issue.kind in kinds.ALL_KINDS, "issue of an unknown kind", issue.kind)
        for name in ("line", "column"):
            value = getattr(issue, name)
            case.check(value is None or (isinstance(value, int) and value >= 1), f"issue {name} not a positive int",
                       repr(issue))
        case.check(isinstance(issue.message, str) and bool(issue.message), "issue without a message", repr(issue))
    case.check(report.valid == (not report.issues and report.problem is not None), "report.valid inconsistent",
               f"valid={report.valid} issues={len(report.issues)} problem={report.problem is not None}")
    case.call(json.dumps, report.to_dict())  # the CLI's --json must always be able to print it
    if report.valid and round_trip and report.problem is not None:
        written = case.call(write_problem, report.problem)
        if isinstance(written, str):
            again = case.call(validate_problem, written, domain, cross_check=False)
            if isinstance(again, ValidationReport):
                case.check(again.valid, "a valid problem written back out is invalid",
                           again.render()[:1000] + "\n" + written[:1000])
                case.check(not again.valid or again.problem == report.problem, "round trip changed the problem",
                           written[:1000])


@examples(ci=60, fuzz=2400)
@given(problem_inputs())
def test_the_validator_answers_every_input_with_a_report(text: str | bytes) -> None:
    with Case("pddl", text) as case:
        report = case.call(validate_problem, text, DOMAIN, cross_check=False)
        if report is not None:
            check_report(case, report, DOMAIN)


@examples(ci=8, fuzz=150)
@given(st.one_of(random_problem(), mutated_text(problem_texts(), pddl_tokens(), most=1)))
def test_the_unified_planning_cross_check_never_crashes(text: str) -> None:
    """Only inputs our reader accepts reach unified-planning, so these stay close to valid."""
    with Case("pddl", text) as case:
        report = case.call(validate_problem, text, DOMAIN, cross_check=True, deadline_s=20.0)
        if report is not None:
            check_report(case, report, DOMAIN, round_trip=False)


def _problem_argument(draw, folder: Path) -> tuple[str, bytes | None]:
    """A file holding a fuzzed problem (most draws) or a fuzzed name of a built-in example."""
    if draw(st.integers(0, 5)):
        text = draw(problem_inputs())
        data = text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass")
        path = folder / "problem.pddl"
        path.write_bytes(data)
        return str(path), data
    name = draw(st.one_of(nasty_text(30), st.sampled_from(["slice_food_03", "-x", "--", "nope", "a/b", ".", ".."])))
    return name, None


@examples(ci=20, fuzz=500)
@given(st.data())
def test_validate_command_holds_the_cli_contract(data: st.DataObject) -> None:
    with tempfile.TemporaryDirectory() as folder:
        argument, content = _problem_argument(data.draw, Path(folder))
        as_json = data.draw(st.booleans())
        with Case("pddl", content if content is not None else f"validate {argument!r}") as case:
            result = case.cli(["validate", argument, *(["--json"] if as_json else [])])
            if content is not None:
                case.check(result.code in (0, 1), "validate of a readable file did not exit 0 or 1",
                           f"exit {result.code}: {result.stderr[:300]}")
            if as_json and result.code in (0, 1):
                try:
                    printed = json.loads(result.stdout)
                except ValueError:
                    case.violation("validate --json printed no JSON", result.stdout[:300])
                else:
                    case.check(printed.get("valid") == (result.code == 0), "--json valid disagrees with exit code",
                               result.stdout[:300])


@examples(ci=3, fuzz=40, shrink=False)
@given(mutated_text(problem_texts(), pddl_tokens(), most=2))
def test_plan_command_holds_the_cli_contract(text: str) -> None:
    """Fast Downward runs for whatever passes validation: each example costs a planner call."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "problem.pddl"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        with Case("pddl", text) as case:
            result = case.cli(["plan", str(path), "--time-limit", "5", "--json"], deadline_s=30.0)
            if result.code in (0, 1):
                try:
                    json.loads(result.stdout)
                except ValueError:
                    case.violation("plan --json printed no JSON", result.stdout[:300])


@examples(ci=10, fuzz=200)
@given(mutated_text(Pool([domain_text()]), pddl_tokens(), most=3))
def test_a_fuzzed_domain_file_is_read_or_refused_in_one_line(text: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "domain.pddl"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        with Case("pddl", text) as case:
            domain = case.call(load_domain, path, allowed=(InputError,))
            if isinstance(domain, Domain):
                report = case.call(validate_problem, problem_texts()[0], domain, cross_check=False)
                if report is not None:
                    check_report(case, report, domain)
            case.cli(["validate", str(problems()[0].folder / "problem.pddl"), "--domain", str(path)])


@examples(ci=1, fuzz=10, shrink=False)
@given(mutated_text(problem_texts(), pddl_tokens(), most=3))
def test_validate_as_a_real_process(text: str) -> None:
    """The console script, start to exit: the same contract as main(argv), without our capture."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "problem.pddl"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        with Case("pddl", text) as case:
            case.process(["validate", str(path)])
