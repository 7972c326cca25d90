"""The cooking domain and its knowledge: loading, lookup, and agreement with unified-planning."""

from __future__ import annotations

import pytest

from vilain_tamp.errors import InputError
from vilain_tamp.symbolic import Atom, Domain, Literal, builtin_domain_path, load_domain, load_knowledge
from vilain_tamp.symbolic.domain_reader import parse_domain


def test_builtin_domain_has_the_designed_predicates_and_actions(domain: Domain) -> None:
    assert domain.name == "cooking"
    assert set(domain.requirements) == {":strips", ":typing", ":negative-preconditions"}
    assert list(domain.predicates) == [
        "At", "HandEmpty", "Grasping", "Equipped", "CanNotReach", "isFixturing", "isFixtured",
        "isSliced", "Served", "isNotFree", "ToolHolder", "isWorkspace",
    ]
    assert list(domain.actions) == [
        "pick", "place", "equip_tool", "unequip_tool", "fixture", "slice", "clean_up", "serve_food",
    ]
    assert [p.type for p in domain.predicates["CanNotReach"]] == ["robot", "item", "location"]


def test_lookup_is_case_insensitive_and_answers_canonical_names(domain: Domain) -> None:
    assert domain.predicate_name("cannotreach") == "CanNotReach"
    assert domain.predicate_name("HANDEMPTY") == "HandEmpty"
    assert domain.action_name("Equip_Tool") == "equip_tool"
    assert domain.type_name("FOOD") == "food"
    assert domain.predicate_name("HandEmtpy") is None


def test_type_hierarchy(domain: Domain) -> None:
    assert domain.is_subtype("food", "item") and domain.is_subtype("tool", "item")
    assert domain.is_subtype("food", "object") and domain.is_subtype("food", "food")
    assert not domain.is_subtype("item", "food")
    assert not domain.is_subtype("robot", "location")
    assert domain.ancestors("tool") == ["tool", "item", "object"]
    assert domain.subtypes("item") == ["item", "food", "tool"]


def test_every_action_touching_an_object_at_a_location_checks_reachability(domain: Domain) -> None:
    for name in ("pick", "place", "equip_tool", "unequip_tool", "fixture", "slice", "serve_food"):
        schema = domain.actions[name]
        negative = [lit.atom.predicate for lit in schema.preconditions if not lit.positive]
        assert "CanNotReach" in negative, name


def test_schemas_are_literal_lists(domain: Domain) -> None:
    equip = domain.actions["equip_tool"]
    assert equip.signature() == "(equip_tool ?robot - robot ?tool - tool ?holder - location ?obj - food)"
    assert Literal(Atom("CanNotReach", ("?robot", "?tool", "?holder")), False) in equip.preconditions
    assert Atom("Equipped", ("?robot", "?tool")) in equip.add_effects
    assert str(equip.preconditions[-1]) == "(not (CanNotReach ?robot ?tool ?holder))"


def test_unified_planning_reads_the_domain(domain: Domain) -> None:
    from unified_planning.io import PDDLReader

    up_domain = PDDLReader().parse_problem_string(domain.source)
    assert {action.name for action in up_domain.actions} == set(domain.actions)


def test_the_original_food_typed_predicates_are_a_type_error() -> None:
    """The shipped domain applied isSliced(?obj - food) to pick's ?obj - item; we report that."""
    text = builtin_domain_path().read_text().replace("(isSliced ?obj - item)", "(isSliced ?obj - food)")
    domain, issues = parse_domain(text)
    assert domain is None
    assert issues[0].kind == "type_mismatch"
    assert "isSliced" in issues[0].message and issues[0].line is not None


@pytest.mark.parametrize(
    "edit, kind",
    [
        (("(:requirements :strips", "(:requirements :fluents :strips"), "unsupported_construct"),
        (("(At ?obj ?loc)\n", "(At ?obj ?loc ?loc)\n"), "wrong_arity"),
        (("(HandEmpty ?robot)\n                       (At ?obj ?loc)", "(HandEmpy ?robot)\n (At ?obj ?loc)"), "unknown_predicate"),
        (("food tool - item", "food tool - thing"), "undeclared_type"),
        (("(:action pick", "(:action pick :foo"), "unsupported_construct"),
    ],
)
def test_broken_domains_are_reported(edit: tuple[str, str], kind: str) -> None:
    text = builtin_domain_path().read_text()
    assert edit[0] in text
    domain, issues = parse_domain(text.replace(edit[0], edit[1], 1))
    assert domain is None and issues[0].kind == kind


def test_load_domain_raises_input_error_for_bad_files(tmp_path) -> None:
    with pytest.raises(InputError, match="cannot read domain file"):
        load_domain(tmp_path / "missing.pddl")
    broken = tmp_path / "broken.pddl"
    broken.write_text("(define (domain d) (:predicates (p ?x)")
    with pytest.raises(InputError, match="broken.pddl"):
        load_domain(broken)


def test_knowledge_describes_exactly_the_domain(domain: Domain) -> None:
    knowledge = load_knowledge()
    assert knowledge.problems_with(domain) == []
    assert knowledge.objects["bowl"].description == "bowl is a deep white bowl."
    assert knowledge.objects["cucumber"].category == "vegetable"
    assert knowledge.objects["knife"].type == "tool"
    assert set(knowledge.predicates) == set(domain.predicates)


def test_knowledge_rejects_bad_files(tmp_path) -> None:
    bad = tmp_path / "k.json"
    bad.write_text('{"domain": "cooking", "objects": {"x": {"type": "food"}}}')
    with pytest.raises(InputError, match="description"):
        load_knowledge(bad)
    bad.write_text("{not json")
    with pytest.raises(InputError, match="not valid JSON"):
        load_knowledge(bad)
