"""Plans: reading plan text, simulating, validating (cross-checked with unified-planning)."""

from __future__ import annotations

import random

import pytest

from vilain_tamp.symbolic import (
    Atom,
    Domain,
    Literal,
    PlanStep,
    Problem,
    issues as kinds,
    parse_plan_text,
    simulate,
    validate_plan,
    write_problem,
)
from vilain_tamp.symbolic.plans import check_step

SLICE_PLAN = [
    PlanStep("pick", ("a_bot", "cucumber", "tray")),
    PlanStep("place", ("a_bot", "cucumber", "cutting_board")),
    PlanStep("fixture", ("a_bot", "cucumber", "cutting_board")),
    PlanStep("equip_tool", ("b_bot", "knife", "knife_holder", "cucumber")),
    PlanStep("slice", ("b_bot", "knife", "cucumber", "cutting_board")),
    PlanStep("clean_up", ("a_bot", "cucumber")),
    PlanStep("serve_food", ("a_bot", "cucumber", "cutting_board", "bowl")),
]

# The failing trace of the paper's Fig. 4: a_bot tries to equip the knife it cannot reach.
PAPER_TRACE = [
    PlanStep("pick", ("b_bot", "cucumber", "tray")),
    PlanStep("place", ("b_bot", "cucumber", "cutting_board")),
    PlanStep("fixture", ("b_bot", "cucumber", "cutting_board")),
    PlanStep("equip_tool", ("a_bot", "knife", "knife_holder", "cucumber")),
    PlanStep("slice", ("a_bot", "knife", "cucumber", "cutting_board")),
]


def test_plan_steps_render_as_pddl() -> None:
    assert str(PlanStep("pick", ["b_bot", "cucumber", "tray"])) == "(pick b_bot cucumber tray)"
    assert PlanStep("pick", ["b_bot"]) == PlanStep("pick", ("b_bot",))


def test_fast_downward_output_is_read_and_canonicalised(domain: Domain, slice_problem: Problem) -> None:
    text = "\n".join(str(step).upper() for step in SLICE_PLAN) + "\n; cost = 7 (unit cost)\n"
    parsed = parse_plan_text(text, domain, slice_problem)
    assert parsed.ok and parsed.steps == SLICE_PLAN


def test_numbered_and_bare_lines(domain: Domain, slice_problem: Problem) -> None:
    text = "1. pick a_bot cucumber tray\n2) (place a_bot cucumber cutting_board)\n\n 3: fixture a_bot cucumber cutting_board ; hold it\n"
    parsed = parse_plan_text(text, domain, slice_problem)
    assert parsed.issues == [] and parsed.steps == SLICE_PLAN[:3]


def test_bad_plan_lines_become_issues(domain: Domain, slice_problem: Problem) -> None:
    text = "(pik a_bot cucumber tray)\n(place a_bot cucumbr cutting_board)\n(pick a_bot\n(slice b_bot knife)\n(pick a_bot ç tray)\n"
    parsed = parse_plan_text(text, domain, slice_problem)
    found = [(issue.kind, issue.line, issue.suggestion) for issue in parsed.issues]
    assert found == [
        (kinds.UNKNOWN_ACTION, 1, "pick"),
        (kinds.UNKNOWN_OBJECT, 2, "cucumber"),
        (kinds.SYNTAX, 3, None),
        (kinds.WRONG_ARITY, 4, None),
        (kinds.INVALID_NAME, 5, None),
    ]
    assert parse_plan_text(b"\x00\x01", domain).issues[0].kind == kinds.NOT_TEXT


def test_a_good_plan_is_valid(domain: Domain, slice_problem: Problem) -> None:
    result = validate_plan(domain, slice_problem, SLICE_PLAN)
    assert result.valid and result.goal_reached and result.failed_step is None
    assert result.unmet == [] and result.unmet_goals == []


def test_the_paper_trace_fails_at_equip_tool_on_reachability(domain: Domain, slice_problem: Problem) -> None:
    result = validate_plan(domain, slice_problem, PAPER_TRACE)
    assert not result.valid and not result.goal_reached
    assert result.failed_step == 3 and result.failure == "unmet_preconditions"
    assert result.failed_action == PAPER_TRACE[3]
    assert [str(literal) for literal in result.unmet] == ["(not (CanNotReach a_bot knife knife_holder))"]
    assert result.unmet == [Literal(Atom("CanNotReach", ("a_bot", "knife", "knife_holder")), False)]
    assert result.message == (
        "step 4 (equip_tool a_bot knife knife_holder cucumber) cannot be applied: "
        "unmet preconditions: (not (CanNotReach a_bot knife knife_holder))"
    )
    assert result.to_dict()["unmet"] == ["(not (CanNotReach a_bot knife knife_holder))"]


def test_a_plan_that_stops_short_misses_goal_literals(domain: Domain, slice_problem: Problem) -> None:
    result = validate_plan(domain, slice_problem, SLICE_PLAN[:5])
    assert not result.valid and result.failed_step is None and not result.goal_reached
    assert [str(literal) for literal in result.unmet_goals] == ["(Served cucumber bowl)"]
    assert result.failure == "goal_not_reached"


@pytest.mark.parametrize(
    "step, failure",
    [
        (PlanStep("chop", ("b_bot", "cucumber")), kinds.UNKNOWN_ACTION),
        (PlanStep("pick", ("b_bot", "cucumber")), kinds.WRONG_ARITY),
        (PlanStep("pick", ("b_bot", "carrot", "tray")), kinds.UNKNOWN_OBJECT),
        (PlanStep("pick", ("knife", "cucumber", "tray")), kinds.TYPE_MISMATCH),
        (PlanStep("place", ("b_bot", "cucumber", "bowl")), "unmet_preconditions"),
    ],
)
def test_ill_formed_steps_fail_with_a_reason(domain: Domain, slice_problem: Problem, step: PlanStep, failure: str) -> None:
    result = validate_plan(domain, slice_problem, [step])
    assert result.failed_step == 0 and result.failure == failure and result.message


def test_names_in_steps_are_case_insensitive(domain: Domain, slice_problem: Problem) -> None:
    shouted = [PlanStep(step.action.upper(), tuple(arg.upper() for arg in step.args)) for step in SLICE_PLAN]
    assert validate_plan(domain, slice_problem, shouted).valid


def test_simulate_gives_the_facts_before_each_step(domain: Domain, slice_problem: Problem) -> None:
    states = simulate(domain, slice_problem, SLICE_PLAN)
    assert len(states) == len(SLICE_PLAN) + 1
    assert states[0] == slice_problem.init
    before_equip = states[3]
    assert Atom("isFixtured", ("cucumber",)) in before_equip
    assert Atom("HandEmpty", ("b_bot",)) in before_equip
    assert Atom("At", ("knife", "knife_holder")) in before_equip
    after_equip = states[4]
    assert Atom("Equipped", ("b_bot", "knife")) in after_equip
    assert Atom("isNotFree", ("knife_holder",)) not in after_equip
    final = states[-1]
    assert {Atom("isSliced", ("cucumber",)), Atom("Served", ("cucumber", "bowl"))} <= final
    assert Atom("isNotFree", ("cutting_board",)) not in final and Atom("isNotFree", ("bowl",)) in final


def test_simulate_stops_at_the_first_inapplicable_step(domain: Domain, slice_problem: Problem) -> None:
    states = simulate(domain, slice_problem, PAPER_TRACE)
    assert len(states) == 4  # the three steps before equip_tool applied


def test_check_step_reports_every_unmet_precondition(domain: Domain, slice_problem: Problem) -> None:
    check = check_step(domain, slice_problem, slice_problem.init, PlanStep("slice", ("a_bot", "knife", "cucumber", "tray")))
    assert [str(literal) for literal in check.unmet] == [
        "(Equipped a_bot knife)",
        "(isFixtured cucumber)",
        "(isWorkspace tray)",
    ]


# -- cross-check with unified-planning's plan validator -------------------------------------


@pytest.fixture(scope="module")
def up_validator(domain: Domain, slice_problem: Problem):
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import PlanValidator, get_environment

    get_environment().credits_stream = None
    reader = PDDLReader()
    up_problem = reader.parse_problem_string(domain.source, write_problem(slice_problem))
    validator = PlanValidator(problem_kind=up_problem.kind)

    def is_valid(steps: list[PlanStep]) -> bool:
        up_plan = reader.parse_plan_string(up_problem, "\n".join(str(step) for step in steps))
        return validator.validate(up_problem, up_plan).status == ValidationResultStatus.VALID

    yield is_valid
    validator.destroy()


def test_unified_planning_agrees_on_the_known_plans(domain: Domain, slice_problem: Problem, up_validator) -> None:
    assert up_validator(SLICE_PLAN) is True
    assert up_validator(PAPER_TRACE) is False
    assert up_validator(SLICE_PLAN[:5]) is False


def test_unified_planning_agrees_on_random_plans(domain: Domain, slice_problem: Problem, up_validator) -> None:
    """Random walks (mostly applicable, sometimes not) must get the same verdict from both."""
    rng = random.Random(3)
    objects_by_type = {t: slice_problem.objects_of_type(domain, t) for t in domain.types}
    verdicts = []
    for _ in range(40):
        steps: list[PlanStep] = []
        state = slice_problem.init
        for _ in range(rng.randint(1, 9)):
            schema = rng.choice(list(domain.actions.values()))
            args = tuple(rng.choice(objects_by_type[param.type]) for param in schema.params)
            step = PlanStep(schema.name, args)
            check = check_step(domain, slice_problem, state, step)
            if check.failure is None or rng.random() < 0.15:
                steps.append(step)
                if check.failure is not None:
                    break
                state = simulate(domain, slice_problem, steps)[-1]
        ours = validate_plan(domain, slice_problem, steps)
        assert up_validator(steps) == ours.valid, [str(step) for step in steps]
        verdicts.append(ours.valid)
    walks_to_goal = [SLICE_PLAN[: i + 1] for i in range(len(SLICE_PLAN))]
    for steps in walks_to_goal:
        assert up_validator(steps) == validate_plan(domain, slice_problem, steps).valid
    assert verdicts.count(False) > 5
