"""Bounded traffic: what was rejected as too long is not uploaded again, and the reviser's history is capped.

A model that answers with a megabyte of text gets the answer rejected (a problem of this domain is
a few kilobytes). Sending that megabyte back in every retry turn, and keeping it as the "revised
problem" that every later reviser prompt repeats, multiplies the upload per episode (real money with
a paid model). The retry turn carries a short placeholder with the answer's length instead.
"""

from __future__ import annotations

import json

from tests.support.openai_server import Reply
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History, Proposal
from vilain_tamp.interpreter.vilain.answers.boxes import parse_boxes
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, Speaker, converse
from vilain_tamp.models import ChatMessage

HUGE = "x" * 1_000_000
BOXES = '{"objects": [{"label": "plate", "box": [0.1, 0.1, 0.2, 0.2]}]}'
SMALL_REQUEST = 60_000  # bytes: the prompts of this project are a few kilobytes


def test_an_oversized_answer_is_not_echoed_back_in_the_retry_turns(openai_server, make_backend):
    openai_server.push(Reply(HUGE), Reply(HUGE + "y"), Reply(BOXES))
    speaker = Speaker(make_backend(openai_server.base_url), "fake-vlm")
    messages = [ChatMessage.system("You detect objects."), ChatMessage.user("List the objects.")]
    exchange = converse(speaker, "object_estimator", messages, parse_boxes, CallLedger(), expected="JSON only.", retries=2)
    assert exchange.ok and exchange.rounds == 3
    first, second, third = openai_server.chat_requests
    assert len(second.raw_body) < SMALL_REQUEST and len(third.raw_body) < SMALL_REQUEST
    said = [m["content"] for m in third.messages if m["role"] == "assistant"]
    assert len(said) == 2 and "1,000,000 characters" in said[0] and "1,000,001 characters" in said[1]
    assert "1,000,000 characters long" in json.dumps(second.messages)  # the reason still says why


def _problem() -> str:
    from vilain_tamp.benchmark.dataset import load_problem

    return load_problem("pick_and_place", 1).problem_path.read_text(encoding="utf-8")


def test_the_reviser_keeps_no_oversized_answer_and_sends_a_capped_history(openai_server, make_backend):
    from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter

    initial = _problem()
    interpreter = ViLaInInterpreter(make_backend(openai_server.base_url), model_name="fake-vlm")
    from vilain_tamp.perception.observation import Observation

    context = interpreter.resume("Put the apple on the plate.", Observation(), None, initial)
    feedback = Feedback("task_planner", "unsolvable", "", "", "Task planning has failed: the goal is unreachable.")

    openai_server.push(Reply(HUGE), Reply(HUGE), Reply(HUGE))
    revised = interpreter.revise(context, feedback, History())
    assert revised.error and len(revised.problem_text) < 2_000  # not the megabyte
    assert "1,000,000 characters" in revised.problem_text
    assert all(len(r.raw_body) < SMALL_REQUEST for r in openai_server.chat_requests[1:])

    # a history that holds huge texts anyway (an older record, a long feedback) is capped when sent
    big_feedback = Feedback("motion", "motion_failure", "s" * 300_000, "t" * 300_000, "m" * 300_000)
    history = History().appended(revised, feedback).appended(Proposal(problem_text=HUGE), big_feedback)
    openai_server.push(Reply(initial))
    again = interpreter.revise(context, big_feedback, history)
    assert again.error is None
    sent = openai_server.chat_requests[-1]
    assert len(sent.raw_body) < 3 * SMALL_REQUEST
    assert "characters" in "\n".join(sent.texts())  # the cut says what it left out
