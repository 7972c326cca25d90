"""Fuzz: model answers against the answer readers, ViLaIn over HTTP, and `run --interpreter vilain`.

Seeds are the answers a good model gives for the benchmark (its boxes, each problem's :init and
:goal sections and whole problem, plans over its objects); inputs are what real models write
instead: cut-off JSON, fenced blocks (one, two, unclosed, with prose), PDDL with junk spliced in,
NaN and giant numbers, answers of 200,000 characters and more, answers nested 100,000 deep, and
answers that carry the API key. Most examples go straight to the readers (cheap); fewer go
through the real `openai` client to the loopback `FakeOpenAIServer`, whose script mixes such
answers with transport trouble (late, trickled, dropped, hanging, garbage, malformed, HTTP
errors, the key echoed back).

The contract: a reader returns a checked value or raises `AnswerError` (a `ReaderBug` is a
crash); ViLaIn returns a `Proposal` or raises `ModelError`/`InputError`, within the
episode's model time plus a margin; the key shows up in no file under the cache, the cassette or
--out, nor in what is returned or printed; the command exits 0/1/2 with one line of error.
"""

from __future__ import annotations

import functools
import json
import os
import re
import tempfile
from pathlib import Path
from typing import Any

from hypothesis import given, strategies as st

from tests.fuzz.contract import Case
from tests.fuzz.mutations import dumps_loose, json_text_mutation, mutated_json, mutated_text, nasty_text, pick
from tests.fuzz.seeds import Pool, pddl_tokens, problems
from tests.fuzz.tally import examples
from tests.support.images import tiny_png
from tests.support.openai_server import Drop, ErrorReply, FakeOpenAIServer, Garbage, Hang, Malformed, Reply, Trickle
from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import History, Proposal
from vilain_tamp.interpreter.vilain.answers import (
    AnswerError,
    check_goal,
    check_init,
    parse_boxes,
    parse_plan,
    parse_problem_answer,
    read_section,
    strip_fences,
)
from vilain_tamp.interpreter.vilain.estimators.objects import FIXED_LOCATIONS
from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
from vilain_tamp.models import CallLog, ModelConfig, ModelError, build_chat_model
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.knowledge import load_knowledge
from vilain_tamp.symbolic.validate import validate_problem

DOMAIN = load_domain()
KNOWLEDGE = load_knowledge()
KEY_VARIABLE = "VILAIN_FUZZ_API_KEY"
MODEL_TIME_S = 1.5  # the episode's model time in the HTTP cases: their deadline
MARGIN_S = 4.0  # what may come on top (reading answers, closing connections) before it is a hang

# --- what a good model answers --------------------------------------------------------------------


def _section(text: str, head: str) -> str:
    """The `(head ...)` form of a problem text, by balanced parentheses."""
    start = text.index(f"({head}")
    depth = 0
    for index in range(start, len(text)):
        depth += {"(": 1, ")": -1}.get(text[index], 0)
        if depth == 0:
            return text[start:index + 1]
    raise ValueError(f"unbalanced {head}")


def _label(name: str) -> str:
    """The detector's label of an object name: plate2 is a plate."""
    return re.sub(r"_?\d+$", "", name)


def _detectable(name: str) -> bool:
    """Objects the detector is asked for (not the arms, the table or the fixed locations)."""
    return _label(name) in KNOWLEDGE.objects and name not in FIXED_LOCATIONS and not name.endswith("_bot")


@functools.cache
def good() -> dict[str, Pool]:
    """Good answers of every kind, for every benchmark problem."""
    boxes, inits, goals, whole, plans = [], [], [], [], []
    for problem in problems():
        entries = [{"label": _label(name), "box": box} for name, box in problem.boxes if _detectable(name)]
        boxes.append(json.dumps({"objects": entries}))
        inits.append(_section(problem.problem_text, ":init"))
        goals.append(_section(problem.problem_text, ":goal"))
        whole.append(problem.problem_text)
        objects = validate_problem(problem.problem_text, DOMAIN, cross_check=False).problem.objects
        robots = [n for n, t in objects.items() if t == "robot"] or ["a_bot"]
        items = [n for n, t in objects.items() if t in ("food", "tool")] or ["apple"]
        places = [n for n, t in objects.items() if t == "location"] or ["tray"]
        plans.append(json.dumps({"plan": [f"(pick {robots[0]} {items[0]} {places[0]})",
                                          f"(place {robots[-1]} {items[-1]} {places[-1]})"]}))
    return {"boxes": Pool(boxes), "init": Pool(inits), "goal": Pool(goals), "problem": Pool(whole), "plan": Pool(plans)}


@functools.cache
def objects_of() -> tuple[dict[str, str], ...]:
    return tuple(dict(validate_problem(p.problem_text, DOMAIN, cross_check=False).problem.objects) for p in problems())


@st.composite
def answer_text(draw, kind: str | None = None, key: str | None = None, index: int | None = None,
                damage: int = 17) -> str:
    """An answer as a model may write it: good, damaged, wrapped, junk, or carrying `key`.

    `index` prefers the good answer of that benchmark problem (so sections fit its objects);
    `damage` (0 to 20) is how likely the answer is not left as it was.
    """
    kind = kind or draw(st.sampled_from(sorted(good())))
    seeds = good()[kind]
    own = seeds[index % len(seeds)] if index is not None and draw(st.integers(0, 3)) else draw(pick(seeds))
    roll = draw(st.integers(0, 19))
    if roll >= damage:
        text = own
    elif roll < 7 and kind in ("boxes", "plan"):
        data = json.loads(own)
        if draw(st.booleans()):  # the structure damaged too, or only the text (which keeps readers going longer)
            data = draw(mutated_json(data, ("objects", "plan", "label", "box", "apple")))
        text = draw(json_text_mutation(dumps_loose(data)))
    elif roll < 15:
        text = draw(mutated_text(Pool([own]), pddl_tokens(), most=draw(st.sampled_from([1, 2, 4, 8]))))
    elif roll < 16:
        text = draw(st.one_of(st.text(max_size=200), nasty_text(50)))
    else:
        text = draw(st.sampled_from(["", " ", "```", "```\n```", "{}", "[]", "null", "I cannot help with that.",
                                     "(:init", "(:goal (and))", "[" * 100_000 + "]" * 100_000, "x" * 250_000]))
    if key is not None and draw(st.integers(0, 5)) == 0:
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.sampled_from([key, f"Bearer {key}", f"api_key={key}", key[:20]])) + text[at:]
    return text


# --- the readers, directly ------------------------------------------------------------------------


def _read_all(case: Case, text: str, objects: dict[str, str]) -> None:
    """Every reader on one answer: a checked value or an AnswerError, never anything else."""
    case.call(strip_fences, text, allowed=(AnswerError,))
    boxes = case.call(parse_boxes, text, allowed=(AnswerError,))
    if isinstance(boxes, list):
        case.check(all(0 <= v <= 1 for b in boxes for v in b.box), "boxes outside 0..1 accepted", repr(boxes[:3]))
    for head in (":init", ":goal", ":objects"):
        case.call(read_section, text, head, allowed=(AnswerError,))
    init = case.call(check_init, text, objects, DOMAIN, allowed=(AnswerError,))
    case.call(check_goal, text, objects, init if isinstance(init, frozenset) else frozenset(), DOMAIN,
              allowed=(AnswerError,))
    problem = case.call(parse_problem_answer, text, DOMAIN, allowed=(AnswerError,))
    if problem is not None and not isinstance(problem, AnswerError):
        report = case.call(validate_problem, problem_text_of(problem), DOMAIN, cross_check=False)
        if report is not None:
            case.check(report.valid, "an accepted problem answer does not validate", report.render()[:500])
    case.call(parse_plan, text, DOMAIN, objects, allowed=(AnswerError,))


def problem_text_of(problem: Any) -> str:
    from vilain_tamp.symbolic.problem import write_problem

    return write_problem(problem)


@st.composite
def answer_and_objects(draw) -> tuple[str, dict[str, str]]:
    """An answer and the objects of the problem it (mostly) belongs to."""
    index = draw(st.integers(0, len(problems()) - 1))
    return draw(answer_text(index=index, damage=draw(st.sampled_from([14, 17, 20])))), objects_of()[index]


@examples(ci=80, fuzz=2200)
@given(answer_and_objects())
def test_every_answer_reader_returns_a_value_or_an_answer_error(pair: tuple[str, dict[str, str]]) -> None:
    text, objects = pair
    with Case("model_answer", text) as case:
        _read_all(case, text, objects)


# --- ViLaIn over HTTP, with a misbehaving server ----------------------------------------------------

keys = st.builds(lambda body, tail: f"sk-fuzz-{body}{tail}",
                 st.text(alphabet="abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789", min_size=24,
                         max_size=48), st.sampled_from(["", "-_x", "T3BlbkFJ"]))


@st.composite
def server_step(draw, kind: str, key: str, index: int, chaos: int) -> Any:
    """One scripted response: an answer (good or not) or, with odds set by `chaos` (0-3), trouble."""
    if draw(st.integers(0, 9)) >= chaos * 2:
        return Reply(draw(answer_text(kind, key, index, damage=(0, 4, 12, 18)[chaos])),
                     echo_key=draw(st.integers(0, 5)) == 0,
                     finish_reason=draw(st.sampled_from(["stop"] * 5 + ["length", "content_filter", ""])),
                     delay_s=draw(st.sampled_from([0.0] * 8 + [0.1, 0.6])))
    roll = draw(st.integers(0, 8))
    if roll < 3:
        status = draw(st.sampled_from([400, 401, 403, 404, 408, 409, 413, 422, 429, 500, 502, 503, 504]))
        retry = draw(st.sampled_from([None, "0", "1", "-3", "abc", "1e9", "99999999999999999999", "0.01"]))
        message = draw(st.sampled_from(["error", "{model} is not here", f"bad key {key}", "é\n\x00"]))
        return ErrorReply(status, message, headers={"Retry-After": retry} if retry else {},
                          echo_key=draw(st.booleans()))
    if roll == 3:
        return Hang(30.0)
    if roll == 4:
        return Trickle(draw(answer_text(kind, index=index, damage=4)), interval_s=draw(st.sampled_from([0.01, 0.05, 0.3])),
                       chunk=draw(st.sampled_from([1, 64, 4096])), headers_first=draw(st.booleans()))
    if roll == 5:
        return Drop()
    if roll == 6:
        return Garbage(draw(st.binary(max_size=200)))
    body = draw(st.one_of(st.sampled_from(['{"id": "x", "choices": []}', '{"choices": [{"message": {}}]}',
                                           '{"choices": [{"message": {"content": 5}}]}', "null", "[]", f'"{key}"',
                                           '{"error": "x"}']), st.text(max_size=80)))
    return Malformed(body, status=draw(st.sampled_from([200, 200, 500])),
                     content_type=draw(st.sampled_from(["application/json", "text/html", "", "application/x-ndjson"])))


@st.composite
def http_case(draw) -> dict[str, Any]:
    """A key, a benchmark problem, and the server's script for one episode (answers in call order)."""
    key = draw(keys)
    index = draw(st.integers(0, len(problems()) - 1))
    chaos = draw(st.integers(0, 3))
    kinds = ["boxes", "init", "goal", "problem"]
    script = [draw(server_step(kind, key, index, chaos)) for kind in kinds]
    script += [draw(server_step(draw(st.sampled_from(kinds)), key, index, chaos)) for _ in range(draw(st.integers(0, 5)))]
    return {"key": key, "problem": index, "chaos": chaos, "script": script, "retries": draw(st.integers(0, 2)),
            "answer_retries": draw(st.integers(0, 2)), "revise": draw(st.booleans())}


def _feedback() -> Any:
    try:
        from vilain_tamp.contract.feedback import Feedback
    except ImportError:  # before the shared records moved to vilain_tamp.contract
        from vilain_tamp.motion.feedback import Feedback  # type: ignore[no-redef]  # the older home of the same class
    return Feedback(source="motion", kind="motion_failure", summary="pick_1 (Pick) failed: no IK",
                    trace=" 1) pick a_bot apple tray [FAILURE]", message="a_bot cannot reach the apple.",
                    failed_step=1, failed_action="pick", robot="a_bot", objects=("apple", "tray"), reason="no_ik")


def _scan_records(case: Case, key: str, value: Any, where: str) -> None:
    if isinstance(value, Proposal):
        text = json.dumps({"text": value.problem_text, "notes": value.notes, "calls": value.model_calls,
                           "error": value.error}, default=str)
    elif isinstance(value, BaseException):
        text = f"{value}\n{value!r}" + (json.dumps(value.to_dict(), default=str) if hasattr(value, "to_dict") else "")
    else:
        text = repr(value)
    case.scan_text_for_key(key, where, text)


@examples(ci=8, fuzz=160, shrink=False)
@given(http_case())
def test_vilain_over_a_misbehaving_server_keeps_its_deadline_and_the_key(spec: dict[str, Any]) -> None:
    key = spec["key"]
    problem = problems()[spec["problem"]]
    with tempfile.TemporaryDirectory() as folder, FakeOpenAIServer(spec["script"], default=Drop()) as server:
        root = Path(folder)
        log = CallLog()
        with Case("model_answer", spec) as case:
            config = ModelConfig(base_url=server.base_url, model="fake-vlm", api_key_env=KEY_VARIABLE, timeout_s=0.4,
                                 episode_model_time_s=MODEL_TIME_S, max_retries=spec["retries"],
                                 backoff_initial_s=0.01, backoff_max_s=0.05, retry_after_cap_s=0.05)
            model = build_chat_model(config, cache_dir=root / "cache", record_to=root / "calls.jsonl", log=log,
                                     environ={KEY_VARIABLE: key})
            try:
                interpreter = ViLaInInterpreter(model, max_answer_retries=spec["answer_retries"], seed=0)
                observation = Observation(image_png=tiny_png((90, 120, 60), (8, 6)))
                result = case.call(interpreter.initial, problem.instruction, observation, KNOWLEDGE,
                                   allowed=(ModelError, InputError), deadline_s=MODEL_TIME_S, margin_s=MARGIN_S)
                _scan_records(case, key, result, "ViLaIn's initial interpretation")
                if isinstance(result, Proposal) and spec["revise"]:
                    revised = case.call(interpreter.revise, result.context, _feedback(), History(),
                                        allowed=(ModelError, InputError), deadline_s=MODEL_TIME_S, margin_s=MARGIN_S)
                    _scan_records(case, key, revised, "ViLaIn's revision")
            finally:
                model.close()
            case.scan_text_for_key(key, "the call log", json.dumps(log.to_dicts(), default=str))
            case.scan_for_key(key, root)
            sent = [r for r in server.chat_requests if r.authorization_sent]
            case.check(all(r.bearer_matches(key) for r in sent), "a request went out without the key", str(len(sent)))


# --- the command ------------------------------------------------------------------------------------


@examples(ci=1, fuzz=25, shrink=False)
@given(http_case(), st.sampled_from(["vilain-tamp", "baseline"]))
def test_run_with_a_model_holds_the_cli_contract_and_the_key(spec: dict[str, Any], method: str) -> None:
    key = spec["key"]
    problem = problems()[spec["problem"]]
    with tempfile.TemporaryDirectory() as folder, FakeOpenAIServer(spec["script"], default=Drop()) as server:
        root = Path(folder)
        out = root / "out"
        argv = ["run", "--scene", str(problem.folder / "scene.json"), "--instruction", problem.instruction,
                "--interpreter", "vilain", "--method", method, "--base-url", server.base_url, "--model", "fake-vlm",
                "--api-key-env", KEY_VARIABLE, "--cache-dir", str(root / "cache"), "--record",
                str(root / "calls.jsonl"), "--out", str(out), "--max-cp", "1", "--model-timeout", "3",
                "--motion-queries", "50000", "--json"]
        previous = os.environ.get(KEY_VARIABLE)
        os.environ[KEY_VARIABLE] = key
        try:
            with Case("model_answer", spec) as case:
                case.cli(argv, outputs=[out], written_ok=(0, 1), deadline_s=90.0, key=key)
                case.scan_for_key(key, root)
        finally:
            if previous is None:
                os.environ.pop(KEY_VARIABLE, None)
            else:
                os.environ[KEY_VARIABLE] = previous

