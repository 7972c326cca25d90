"""Fuzz: instructions against the rules interpreter and `vilain-tamp run --interpreter rules`.

Seeds are the benchmark's instructions and paraphrases; inputs are their mutations, soups of
the grammar's own words and the scenes' object names (so the parser goes deep), arbitrary text,
control characters and newlines, and instructions tens of thousands of characters long. Each is
paired with a benchmark scene and, sometimes, a robot restriction. The contract: the rules
interpreter returns a valid problem or raises an `InputError` (an `InstructionError` saying what
it did not understand); `run` exits 0/1/2, prints one line of error on 2, no traceback, and
writes nothing into --out when it refuses the input.
"""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

from hypothesis import given, strategies as st

from tests.fuzz.contract import Case
from tests.fuzz.mutations import NASTY_CHARS, mutated_text, nasty_text, pick, token_soup
from tests.fuzz.seeds import Pool, instructions, problems, scene_names
from tests.fuzz.tally import examples
from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import Proposal
from vilain_tamp.interpreter.rules import lexicon
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.knowledge import load_knowledge
from vilain_tamp.symbolic.validate import validate_problem
from vilain_tamp.world.scene.reader import parse

DOMAIN = load_domain()
KNOWLEDGE = load_knowledge()


@functools.cache
def words() -> Pool:
    """The grammar's vocabulary and the scenes' names: what makes a random instruction get far."""
    vocabulary = set(lexicon.ALL_VERBS) | set(lexicon.GERUNDS) | set(lexicon.SLICE_RESULTS) | set(lexicon.SLICE_SIZES)
    vocabulary |= set(lexicon.DEFINITE) | set(lexicon.INDEFINITE) | set(lexicon.PRONOUNS) | set(lexicon.NUMBER_WORDS)
    vocabulary |= set(lexicon.ORDINALS) | set(lexicon.OTHER_WORDS) | set(lexicon.FREE_WORDS) | set(lexicon.ARM_WORDS)
    vocabulary |= set(lexicon.ARM_QUANTIFIERS) | set(lexicon.PUNCTUATION) | set(lexicon.SLICED_WORDS)
    vocabulary |= {" ".join(alias) for alias in lexicon.ALIASES} | set(lexicon.CATEGORY_SYNONYMS)
    vocabulary |= {"on", "onto", "in", "into", "to", "from", "off", "out of", "on top of", "and", "then", "please",
                   "finally", "also", "as well as", "up", "slices of", "with", "without", "using", "only", "the left arm",
                   "b_bot only", "I'd like", "should end up", "Could", "be sliced", "?", "vegetable", "fruit"}
    return Pool(sorted(vocabulary | set(scene_names())))


@functools.cache
def parsed_scenes() -> tuple:
    return tuple(parse(problem.scene, str(problem.folder)) for problem in problems())


def instruction_text() -> st.SearchStrategy[str]:
    seeds = instructions()
    return st.one_of(
        mutated_text(seeds, words()),
        mutated_text(seeds, words(), most=10),
        token_soup(words(), max_size=30),
        st.text(max_size=200),
        st.lists(pick(seeds), min_size=2, max_size=6).map(" Then ".join),
        st.tuples(pick(seeds), st.sampled_from([100, 1_000, 5_000])).map(
            lambda pair: (pair[0] + " ") * pair[1]),
        st.tuples(pick(seeds), st.lists(pick(NASTY_CHARS), min_size=1, max_size=5)).map(
            lambda pair: "".join(pair[1]).join(pair[0].split(" "))),
    )


robots = st.one_of(st.none(), st.sampled_from([("a_bot",), ("b_bot",), ("a_bot", "b_bot"), ("c_bot",), ()]))


@examples(ci=60, fuzz=2000)
@given(instruction_text(), st.integers(0, 10_000), robots)
def test_the_rules_interpreter_writes_a_valid_problem_or_refuses(text: str, which: int, arms: tuple | None) -> None:
    scenes = parsed_scenes()
    scene = scenes[which % len(scenes)]
    with Case("instruction", text) as case:
        result = case.call(RulesInterpreter(DOMAIN, KNOWLEDGE).initial, text, Observation(scene=scene, robots=arms),
                           KNOWLEDGE, allowed=(InputError,))
        if isinstance(result, InputError):
            case.check(bool(str(result).strip()), "an InputError without a message", repr(result))
        elif isinstance(result, Proposal):
            report = case.call(validate_problem, result.problem_text, DOMAIN, cross_check=False)
            if report is not None:
                case.check(report.valid, "the rules interpreter wrote an invalid problem",
                           report.render()[:1000] + "\n" + result.problem_text[:1000])
            case.check(all(isinstance(note, str) for note in result.notes), "a note that is not text", repr(result.notes))


def _scene_argument(which: int) -> str:
    folders = problems()
    return str(folders[which % len(folders)].folder / "scene.json")


@examples(ci=3, fuzz=60, shrink=False)
@given(instruction_text(), st.integers(0, 10_000), st.booleans(),
       st.one_of(st.none(), st.sampled_from(["a_bot", "b_bot", "a_bot,b_bot", "c_bot", ",", " "]), nasty_text(10)))
def test_run_command_holds_the_cli_contract(text: str, which: int, as_json: bool, arms: str | None) -> None:
    """Refused instructions exit 2 quickly; accepted ones plan (one attempt, a short motion budget)."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "episode"
        argv = ["run", "--scene", _scene_argument(which), "--instruction", text, "--max-cp", "0", "--motion-queries", "50000",
                "--out", str(out), "--no-cache", *(["--json"] if as_json else []), *(["--robots", arms] if arms else [])]
        with Case("instruction", text) as case:
            case.cli(argv, outputs=[out], written_ok=(0, 1), deadline_s=90.0)


@examples(ci=1, fuzz=5, shrink=False)
@given(instruction_text().filter(lambda t: "\x00" not in t and len(t) < 100_000), st.integers(0, 10_000))
def test_run_as_a_real_process(text: str, which: int) -> None:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:  # a lone surrogate cannot be an argument of a real process
        text = text.encode("utf-8", "replace").decode("utf-8")
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "episode"
        with Case("instruction", text) as case:
            case.process(["run", "--scene", _scene_argument(which), "--instruction", text, "--max-cp", "0",
                          "--motion-queries", "50000", "--out", str(out), "--no-cache"], outputs=[out], written_ok=(0, 1),
                         deadline_s=90.0)
