"""Containers that hold several servings, and goals judged in the world a solution ends in.

Real Fast Downward and real motion planning: two foods are served into one serving bowl and both
servings lie in it at the end; the kitchen's 16 cm bowl has no room for a second serving and says
so (`does_not_fit`, naming what is already there); serving out of a bowl again is impossible.
"""

from dataclasses import replace

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.interpreter.base import History
from vilain_tamp.interpreter.rules.reviser import revise_problem
from vilain_tamp.motion.validation import replay_solution
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.plans import PlanStep, validate_plan
from vilain_tamp.symbolic.problem import write_problem
from vilain_tamp.tamp.end_state import goal_violations
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, solve
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.state import initial_state

DOMAIN = load_domain()
BUDGET = TampBudget(motion_time_s=40)


def test_two_foods_served_into_one_bowl_both_lie_in_it_at_the_end():
    problem = load_problem("slice_and_serve", 13)
    cache = KitchenCache()
    scene = problem.scene()
    result = solve(DOMAIN, problem.problem_path.read_text(), scene, BUDGET, cache=cache)
    assert result.success, result.feedback and result.feedback.render()
    serves = [s for s in result.plan if s.action == "serve_food"]
    assert sorted(s.args[1] for s in serves) == ["carrot", "cucumber"] and {s.args[3] for s in serves} == {"bowl"}
    world = cache.world(scene)
    end = replay_solution(world, initial_state(world.model, scene), result.trajectories).end
    for food in ("carrot", "cucumber"):
        assert end.support_of(slices_name(food)) == "bowl"
    assert goal_violations(problem.ground_truth(DOMAIN).goal, end) == []


def test_the_small_bowl_has_no_room_for_a_second_serving():
    problem = load_problem("slice_and_serve", 15)
    assert problem.infeasible
    result = solve(DOMAIN, problem.problem_path.read_text(), problem.scene(), BUDGET)
    assert not result.success
    fb = result.feedback
    assert fb.reason == "does_not_fit" and fb.failed_action == "serve_food"
    record = next(f for f in fb.failures if f.kind == "does_not_fit")
    assert record.details["no_room"] is True and len(record.details["occupied_by"]) == 1
    assert "no room left" in fb.message and "it already holds the" in fb.message
    # the instruction names the bowl: the reviser keeps the goal and says the task cannot be done
    revision = revise_problem(problem.problem_path.read_text(), fb, History(), DOMAIN, instruction=problem.instruction)
    assert revision.infeasible and "no room left" in revision.infeasible


def test_slices_once_served_cannot_be_served_elsewhere():
    ground = load_problem("slice_and_serve", 13).ground_truth(DOMAIN)
    twice = replace(ground, goal=(Literal(Atom("Served", ("carrot", "bowl"))), Literal(Atom("Served", ("carrot", "tray")))))
    result = solve(DOMAIN, write_problem(twice), load_problem("slice_and_serve", 13).scene(), BUDGET)
    assert not result.success and result.feedback.source == "task_planner"
    plan = [PlanStep("pick", ("a_bot", "carrot", "tray")), PlanStep("place", ("a_bot", "carrot", "cutting_board")),
            PlanStep("fixture", ("a_bot", "carrot", "cutting_board")),
            PlanStep("equip_tool", ("b_bot", "knife", "knife_holder", "carrot")),
            PlanStep("slice", ("b_bot", "knife", "carrot", "cutting_board")), PlanStep("clean_up", ("a_bot", "carrot")),
            PlanStep("serve_food", ("a_bot", "carrot", "cutting_board", "bowl")),
            PlanStep("serve_food", ("a_bot", "carrot", "bowl", "tray"))]
    check = validate_plan(DOMAIN, ground, plan)
    assert check.failed_step == 7 and "(isWorkspace bowl)" in " ".join(str(u) for u in check.unmet)


def test_goals_are_judged_against_the_world_state():
    scene = load_problem("slice_and_serve", 13).scene()
    state = initial_state(build_model(scene), scene)
    served, on_tray = Atom("Served", ("carrot", "bowl")), Atom("At", ("carrot", "tray"))
    assert goal_violations((Literal(on_tray),), state) == []
    (failure,) = goal_violations((Literal(served),), state, "serve_food_7")
    assert failure.kind == "validation" and failure.stage_path == ("plan", "serve_food_7")
    assert "the carrot's slices are nowhere" in failure.comment
    (negated,) = goal_violations((Literal(on_tray, positive=False),), state)
    assert "the carrot is on tray" in negated.comment
    assert goal_violations((Literal(Atom("HandEmpty", ("a_bot",))),), state) == []  # not judged here
