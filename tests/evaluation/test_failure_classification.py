"""The paper's four failure modes, judged from hand-made episode records, and counted as rates."""

from __future__ import annotations

from typing import Any

import pytest

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.result_line import ResultLine, failure_mode_of
from vilain_tamp.evaluation.summary import summarize
from vilain_tamp.pipeline.episode import EpisodeRecord
from vilain_tamp.pipeline.failure_modes import FAILURE_MODES

UNKNOWN_OBJECT = Feedback("grounding", "unknown_object", "The problem names 'tomato', which is not in the scene.", "",
                          "Task planning has failed: object 'tomato' does not exist.", objects=("tomato",))
MOTION = Feedback("motion", "motion_failure", "", " 1) pick a_bot knife knife_holder [FAILURE]",
                  "Motion planning has failed.\na_bot cannot reach the knife.", failed_step=0, robot="a_bot",
                  reason="no_ik")
UNSOLVABLE = Feedback("task_planner", "unsolvable", "The goal cannot be reached from the initial state.", "",
                      "Task planning has failed: the problem has no solution.")


def attempt(index: int, success: bool, feedback: Feedback | None) -> dict[str, Any]:
    return {"index": index, "problem_text": "(define (problem p) (:domain cooking))", "plan": [],
            "success": success, "feedback": feedback.to_dict() if feedback else None, "notes": [],
            "interpreter_error": None, "model_calls": [], "time": {"model_s": 0.0, "task_planning_s": 0.1,
            "motion_planning_s": 0.1}, "stats": {"tp_attempts": 1, "mp_attempts": int(feedback is None)}}


def record(success: bool, plan_found: bool, goal_reached: bool | None, feedbacks: list[Feedback | None],
           method: str = "vilain-tamp") -> dict[str, Any]:
    """An episode record built by hand, as the pipeline would write it (and read back through the class)."""
    attempts = [attempt(i, fb is None and plan_found, fb) for i, fb in enumerate(feedbacks)]
    data = {
        "instruction": "Put the apple on the plate.", "interpreter": "rules", "method": method,
        "max_cp": len(feedbacks) - 1, "seed": 0, "success": success, "plan_found": plan_found,
        "goal_reached_on_ground_truth": goal_reached,
        "plan": ["(pick a_bot apple tray)", "(place a_bot apple plate)"] if plan_found else [],
        "attempts": attempts, "tp_attempts": len(attempts), "mp_attempts": 1,
        "time": {"total_s": 1.5, "model_s": 0.0, "task_planning_s": 0.5, "motion_planning_s": 1.0},
        "task": "pick_and_place", "problem_id": 1,
    }
    return EpisodeRecord.from_dict(data).to_dict()


CASES = {
    "success": (record(True, True, True, [MOTION, None]), None),
    "nonexistent_object": (record(False, False, None, [UNKNOWN_OBJECT]), "nonexistent_object"),
    "manipulation_planning": (record(False, False, None, [UNSOLVABLE, MOTION]), "manipulation_planning"),
    "task_planning": (record(False, False, None, [MOTION, UNSOLVABLE]), "task_planning"),
    "wrong_goal": (record(False, True, False, [None], method="baseline"), "wrong_goal"),
    "no attempt at all (a model error before the first problem)": (record(False, False, None, []), "task_planning"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_each_mode_is_judged_on_the_last_attempt(name: str) -> None:
    data, expected = CASES[name]
    assert failure_mode_of(data) == expected


def test_result_lines_carry_the_mode_and_the_summary_counts_them_over_all_trials() -> None:
    lines = [ResultLine.from_record(EpisodeKey("pick_and_place", i + 1, "vilain-tamp", "rules", 3, 0, 0), data,
                                    0, f"episodes/{i}.json")
             for i, (data, _) in enumerate(CASES.values())]
    assert [ln.failure_mode for ln in lines] == [expected for _, expected in CASES.values()]
    row = summarize(lines).rows[0]
    assert row.n == 6 and row.success_rate == pytest.approx(1 / 6, abs=1e-6)
    assert row.failure_modes == pytest.approx({"nonexistent_object": 1 / 6, "manipulation_planning": 1 / 6,
                                               "task_planning": 2 / 6, "wrong_goal": 1 / 6}, abs=1e-6)
    assert row.success_rate + sum(row.failure_modes.values()) == pytest.approx(1.0, abs=1e-5)
    assert set(row.failure_modes) == set(FAILURE_MODES)
