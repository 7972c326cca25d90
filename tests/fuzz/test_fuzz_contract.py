"""The fuzz machinery itself: a zero in the summary must mean "looked and found nothing".

Each check feeds `Case` a known breach (a stray exception, a call that never returns, a
two-line error, output left behind, a key in a file) and asserts it is counted. These cases
count into a private `Tally`, never into the one `make fuzz` prints.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from tests.fuzz.contract import Case, CliResult, crash_site, key_fragments
from tests.fuzz.tally import Tally
from vilain_tamp.errors import InputError


def _run(body) -> Tally:
    tally = Tally()
    with pytest.raises(AssertionError):
        with Case("pddl", "sample", tally=tally) as case:
            body(case)
    return tally


def _refuse() -> None:
    raise InputError("bad input")


def test_an_undocumented_exception_is_a_traceback_and_a_documented_one_is_not() -> None:
    tally = Tally()
    with Case("scene", "ok", tally=tally) as case:
        refused = case.call(_refuse, allowed=(InputError,))
    assert isinstance(refused, InputError) and tally.counts["scene"] == {
        "inputs": 1, "tracebacks": 0, "hangs": 0, "secrets": 0, "violations": 0}

    tally = _run(lambda case: case.call(lambda: {}["missing"], allowed=(InputError,)))
    assert tally.counts["pddl"]["tracebacks"] == 1
    assert any("KeyError" in site for site in tally.sites)


def test_a_call_past_its_deadline_is_interrupted_and_counted_as_a_hang() -> None:
    def spin() -> None:
        while True:
            pass

    began = time.perf_counter()
    tally = _run(lambda case: (case.call(time.sleep, 30, deadline_s=0.2, margin_s=0.1),
                               case.call(spin, deadline_s=0.2, margin_s=0.1)))
    assert time.perf_counter() - began < 5
    assert tally.counts["pddl"]["hangs"] == 1  # one input, however many of its calls hung
    assert sum(entry["count"] for site, entry in tally.sites.items() if "/hangs:" in site) == 2


def test_the_cli_contract_catches_two_line_errors_bad_codes_tracebacks_and_leftovers(tmp_path: Path) -> None:
    left = tmp_path / "out.png"
    left.write_bytes(b"png")

    def body(case: Case) -> None:
        case._check_cli("render", CliResult(2, "", "error: one\nerror: two\n", 0.0), [left], (0,), None)
        case._check_cli("render", CliResult(4, "", "", 0.0), [], (0,), None)
        case._check_cli("plan", CliResult(1, "Traceback (most recent call last):\n", "", 0.0), [], (0,), None)

    tally = _run(body)
    assert tally.counts["pddl"]["violations"] == 1 and tally.counts["pddl"]["tracebacks"] == 1
    sites = " ".join(tally.sites)
    assert "exactly one line" in sites and "output written on failure" in sites and "exit code 4" in sites


def test_a_key_or_a_long_piece_of_it_in_a_written_file_is_a_secret(tmp_path: Path) -> None:
    key = "sk-fuzz-0123456789abcdefghijklmnopqrstuv"
    (tmp_path / "cache").mkdir()
    (tmp_path / "cache" / "entry.json").write_text(f'{{"text": "...{key[8:24]}..."}}')
    (tmp_path / "clean.json").write_text('{"text": "[redacted]"}')
    tally = _run(lambda case: case.scan_for_key(key, tmp_path))
    assert tally.counts["pddl"]["secrets"] == 1
    assert key[8:24] in key_fragments(key)


def test_a_crash_site_names_the_innermost_frame_of_vilain_tamp() -> None:
    from vilain_tamp.symbolic.guard import read_limited

    with pytest.raises(TypeError) as caught:
        read_limited(None)  # type: ignore[arg-type]  # the wrong type on purpose: the crash under test
    assert crash_site(caught.value).startswith("TypeError at symbolic/guard.py:")
