"""The skill declarations (motion/skill_spec.py, motion/skills.py, motion/cooking_skills.py): one
record per action, read by the planner, the feedback, the reviser and the executor."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from vilain_tamp.contract import ExecutionClass
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.cooking_skills import COOKING_SKILLS
from vilain_tamp.motion.feedback import failed_action_sentence
from vilain_tamp.motion.skill_spec import SkillRegistry, SkillSpec, UnknownSkill
from vilain_tamp.motion.skills import SKILLS, load_entry_points, skill_for
from vilain_tamp.symbolic.domain import load_domain


def _nothing(step, world):
    return []


def test_every_action_of_the_cooking_domain_has_exactly_one_skill():
    declared = [spec.action for spec in COOKING_SKILLS]
    assert len(declared) == len(set(declared))
    assert set(declared) == {name.lower() for name in load_domain().actions}
    # parameters agree with the domain's (robot first, same count)
    domain = load_domain()
    for spec in COOKING_SKILLS:
        schema = domain.action(spec.action)
        assert len(schema.params) == len(spec.parameters), spec.action


def test_slicing_is_the_one_learned_skill_and_the_roles_pair_up():
    classes = {spec.action: spec.execution for spec in COOKING_SKILLS}
    assert [a for a, c in classes.items() if c is ExecutionClass.SKILL] == ["slice"]
    roles = {spec.action: spec.role for spec in COOKING_SKILLS if spec.role}
    assert roles == {"fixture": "hold", "slice": "cut"}


def test_the_phrase_of_each_skill_names_its_arguments():
    steps = {
        "pick": ("a_bot", "apple", "tray"), "place": ("a_bot", "apple", "plate"),
        "equip_tool": ("b_bot", "knife", "knife_holder", "carrot"), "unequip_tool": ("b_bot", "knife", "knife_holder"),
        "fixture": ("a_bot", "carrot", "cutting_board"), "slice": ("b_bot", "knife", "carrot", "cutting_board"),
        "clean_up": ("a_bot", "carrot"), "serve_food": ("a_bot", "carrot", "cutting_board", "bowl"),
    }
    for action, args in steps.items():
        sentence = failed_action_sentence(StepRef(1, action, args))
        assert sentence.startswith(f"{args[0]} failed to ") and "{" not in sentence
        assert all(arg in sentence for arg in args[1:2]), sentence
    # too few arguments, or an action nobody declared: the step's own text
    assert failed_action_sentence(StepRef(2, "pick", ("a_bot",))) == "a_bot failed to perform 'pick a_bot'."
    assert "perform 'pour a_bot cup'" in failed_action_sentence(StepRef(3, "pour", ("a_bot", "cup")))


def test_a_spec_is_checked_when_it_is_declared():
    with pytest.raises(ValueError, match="acting robot"):
        SkillSpec("wipe", ("location",), _nothing, "wipe the {1}")
    with pytest.raises(ValueError, match="lower-case PDDL name"):
        SkillSpec("Wipe It", ("robot",), _nothing, "wipe")
    with pytest.raises(ValueError, match="implicated index 3"):
        SkillSpec("wipe", ("robot", "location"), _nothing, "wipe the {1}", implicated=((3, 0),))
    with pytest.raises(ValueError):
        SkillSpec("wipe", ("robot", "location"), _nothing, "wipe the {1}", execution="C")
    with pytest.raises(ValueError, match="grasps index 2"):
        SkillSpec("wipe", ("robot", "location"), _nothing, "wipe the {1}", grasps=2)
    with pytest.raises(ValueError, match="cuts index 0"):
        SkillSpec("carve", ("robot", "tool", "food"), _nothing, "carve", cuts=(0, 2))
    with pytest.raises(ValueError, match="implicated index 5"):
        SkillSpec("carry", ("robot", "object", "location"), _nothing, "carry", implicated_by_phase={"grasp": ((1, 5),)})
    spec = SkillSpec("wipe_down", ("robot", "location"), _nothing, "wipe the {1}")
    assert spec.type_name == "WipeDown" and spec.execution is ExecutionClass.TRACKABLE


def test_a_registry_refuses_a_second_declaration_unless_replacing():
    registry = SkillRegistry(COOKING_SKILLS)
    pick = registry["pick"]
    with pytest.raises(ValueError, match="already registered"):
        registry.register(SkillSpec("pick", ("robot", "object", "location"), _nothing, "take the {1}"))
    registry.register(SkillSpec("pick", ("robot", "object", "location"), _nothing, "take the {1}"), replace=True)
    assert registry["pick"] is not pick and registry["PICK"].phrase == "take the {1}"
    with pytest.raises(UnknownSkill, match="no skill is declared for action 'pour'"):
        registry["pour"]


def test_registered_skills_last_only_inside_the_block():
    wipe = SkillSpec("wipe", ("robot", "location"), _nothing, "wipe the {1}")
    before = SKILLS.names()
    with SKILLS.registered(wipe):
        assert skill_for("wipe") is wipe
    assert SKILLS.names() == before and "wipe" not in SKILLS


def _install_plugin(root, body: str, target: str) -> None:
    """A real installed distribution on sys.path: a module and a dist-info with an entry point."""
    (root / "kitchen_plugin.py").write_text(textwrap.dedent(body))
    info = root / "kitchen_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: kitchen-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[vilain_tamp.skills]\nwipe = {target}\n")


def test_an_installed_package_declares_a_skill_through_its_entry_point(tmp_path, monkeypatch):
    _install_plugin(tmp_path, """
        from vilain_tamp.motion.skill_spec import SkillSpec
        WIPE = SkillSpec("wipe", ("robot", "location"), lambda step, world: [], "wipe the {1}")
    """, "kitchen_plugin:WIPE")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "kitchen_plugin", raising=False)  # and removed again afterwards
    with SKILLS.registered():
        assert load_entry_points() == ["wipe"]
        assert skill_for("wipe").phrase == "wipe the {1}"
    assert "wipe" not in SKILLS


def test_a_broken_entry_point_is_named(tmp_path, monkeypatch):
    _install_plugin(tmp_path, "raise RuntimeError('half-written plugin')\n", "kitchen_plugin:WIPE")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "kitchen_plugin", raising=False)
    with SKILLS.registered(), pytest.raises(ImportError, match="skill entry point 'wipe'.*half-written plugin"):
        load_entry_points()


def test_reading_the_declarations_loads_no_physics():
    """The reviser reads skills' pairs; importing it (and the registry) must not import MuJoCo."""
    code = ("import sys, vilain_tamp.motion.skills, vilain_tamp.interpreter.rules.interpreter, vilain_tamp.interpreter.rules.revision.reach; "
            "print('mujoco' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
