"""The report and summary name the protocol; the paper's Table 1 stands beside the numbers only
under `--protocol paper`; the key of an episode started from a recorded failure."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.evaluation.conftest import line
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.report import render_report
from vilain_tamp.evaluation.result_line import ResultLine
from vilain_tamp.evaluation.summary import summarize

FIGURES = {name: Path(f"{name}.png") for name in ("success", "failure_modes", "cp")}


def _summary(protocol: str | None):
    data = line()
    if protocol is not None:
        data["protocol"] = protocol
    return summarize([ResultLine.from_dict(data)])


def test_the_paper_table_is_shown_under_the_paper_protocol_only() -> None:
    paper, robust, older = _summary("paper"), _summary("robust"), _summary(None)
    assert (paper.protocol, robust.protocol, older.protocol) == ("paper", "robust", "robust")  # older lines: robust
    assert paper.to_dict()["protocol"] == "paper"
    shown, hidden = render_report(paper, FIGURES), render_report(robust, FIGURES)
    assert "Protocol: paper" in shown and "Paper, Table 1" in shown
    assert "Protocol: robust" in hidden and "Paper, Table 1" not in hidden and "--protocol paper" in hidden


def test_a_start_from_a_recorded_failure_is_part_of_the_key_and_older_lines_have_none() -> None:
    key = EpisodeKey("pick_obstacle_dual", 1, "vilain-tamp", "rules", 3, 0, 0, start=2)
    assert EpisodeKey.from_dict(key.to_dict()) == key and key.slug().endswith("-f2")
    plain = EpisodeKey("pick_obstacle_dual", 1, "vilain-tamp", "rules", 3, 0, 0)
    assert "start" not in plain.to_dict() and EpisodeKey.from_dict(plain.to_dict()).start == 0
    with pytest.raises(ValueError, match="key field 'start'"):
        EpisodeKey.from_dict({**plain.to_dict(), "start": -1})
    with pytest.raises(ValueError, match="'protocol' must be one of"):
        ResultLine.from_dict({**line(), "protocol": "loose"})
