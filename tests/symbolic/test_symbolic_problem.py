"""Problems as values: writing, reading back, helpers, and the built-in examples."""

from __future__ import annotations

import pytest

from vilain_tamp.errors import InputError
from vilain_tamp.symbolic import (
    Atom,
    Domain,
    Literal,
    Problem,
    example_problem_path,
    list_example_problems,
    load_example_problem,
    parse_problem,
    write_problem,
)


def test_examples_are_listed_and_found() -> None:
    names = list_example_problems()
    assert {"pick_and_place", "slice_and_serve", "unsolvable"} <= set(names)
    assert names == sorted(names)
    assert example_problem_path("slice_and_serve.pddl") == example_problem_path("SLICE_AND_SERVE")
    with pytest.raises(InputError, match="available: "):
        example_problem_path("no_such_problem")


def test_slice_and_serve_example_is_as_specified(slice_problem: Problem) -> None:
    assert set(slice_problem.objects) == {
        "a_bot", "b_bot", "knife", "cucumber", "tray", "cutting_board", "knife_holder", "bowl", "plate",
    }
    assert list(slice_problem.objects)[:2] == ["a_bot", "b_bot"]  # declaration order kept
    for fact in [
        Atom("CanNotReach", ("a_bot", "knife", "knife_holder")),
        Atom("ToolHolder", ("knife_holder",)),
        Atom("isWorkspace", ("cutting_board",)),
        Atom("At", ("cucumber", "tray")),
        Atom("isNotFree", ("tray",)),
        Atom("HandEmpty", ("a_bot",)),
        Atom("HandEmpty", ("b_bot",)),
    ]:
        assert fact in slice_problem.init
    assert slice_problem.goal == (
        Literal(Atom("isSliced", ("cucumber",))),
        Literal(Atom("Served", ("cucumber", "bowl"))),
    )


@pytest.mark.parametrize("name", list_example_problems())
def test_write_then_parse_is_the_identity(domain: Domain, name: str) -> None:
    problem = load_example_problem(name, domain)
    text = write_problem(problem)
    again = parse_problem(text, domain)
    assert again.issues == [] and again.problem == problem
    assert write_problem(again.problem) == text  # deterministic


def test_written_text_is_pretty_and_sorted(pick_problem: Problem) -> None:
    assert write_problem(pick_problem) == (
        "(define (problem pick_and_place)\n"
        "  (:domain cooking)\n"
        "  (:objects\n"
        "    a_bot b_bot - robot\n"
        "    apple - food\n"
        "    tray plate - location\n"
        "  )\n"
        "  (:init\n"
        "    (At apple tray)\n"
        "    (HandEmpty a_bot)\n"
        "    (HandEmpty b_bot)\n"
        "    (isNotFree tray)\n"
        "  )\n"
        "  (:goal (and\n"
        "    (At apple plate)\n"
        "  ))\n"
        ")\n"
    )


def test_names_are_canonicalised_when_read(domain: Domain, pick_problem: Problem) -> None:
    shouting = write_problem(pick_problem).upper().replace("PICK_AND_PLACE", "pick_and_place")
    parsed = parse_problem(shouting, domain)
    assert parsed.issues == []
    problem = parsed.problem
    assert problem is not None
    assert Atom("HandEmpty", ("A_BOT",)) in problem.init  # predicate in the domain's spelling
    assert problem.domain_name == "cooking"


def test_atoms_and_literals_render_and_order() -> None:
    atom = Atom("At", ["apple", "tray"])
    assert atom.args == ("apple", "tray") and str(atom) == "(At apple tray)"
    assert hash(atom) == hash(Atom("At", ("apple", "tray")))
    assert str(Literal(atom, False)) == "(not (At apple tray))"
    assert Literal(atom).negated() == Literal(atom, False)
    assert sorted([Atom("b"), Atom("a", ("z",)), Atom("a", ("y",))]) == [Atom("a", ("y",)), Atom("a", ("z",)), Atom("b")]


def test_helpers_return_new_problems(slice_problem: Problem) -> None:
    fact = Atom("CanNotReach", ("b_bot", "cucumber", "tray"))
    more = slice_problem.with_init_added([fact])
    assert fact in more.init and fact not in slice_problem.init
    assert more.with_init_removed([fact]).init == slice_problem.init
    bigger = slice_problem.with_objects({"carrot": "food"})
    assert list(bigger.objects)[-1] == "carrot" and "carrot" not in slice_problem.objects
    assert bigger.with_goal([]).goal == () and slice_problem.goal
    assert slice_problem.object_name("KNIFE") == "knife"
    assert hash(slice_problem) == hash(load_example_problem("slice_and_serve"))


def test_problem_dict_form(pick_problem: Problem) -> None:
    assert pick_problem.to_dict() == {
        "name": "pick_and_place",
        "domain": "cooking",
        "objects": {"a_bot": "robot", "b_bot": "robot", "apple": "food", "tray": "location", "plate": "location"},
        "init": ["(At apple tray)", "(HandEmpty a_bot)", "(HandEmpty b_bot)", "(isNotFree tray)"],
        "goal": ["(At apple plate)"],
    }
