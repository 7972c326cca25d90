"""The API key reaches the model server's Authorization header and nothing else, even when the server
echoes it back in every answer: not stdout or stderr, not episode.json, the cassette or the cache.

`vilain-tamp run` is run in-process against a real server on 127.0.0.1; every file written under the
temporary directory and everything printed is then searched for the key and long pieces of it.
"""

from __future__ import annotations

from tests.support.openai_server import FakeOpenAIServer, Reply
from vilain_tamp.cli import main

SENTINEL_KEY = "sk-test-SENTINEL-echoed-0b9d4c7e21a6f3"
PIECES = [SENTINEL_KEY, SENTINEL_KEY[-12:], SENTINEL_KEY[:16], SENTINEL_KEY[8:24]]


def test_a_key_echoed_by_the_endpoint_reaches_no_file_and_no_output(tmp_path, monkeypatch, capsys):
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "HTTP_PROXY", "HTTPS_PROXY", "http_proxy", "https_proxy"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("VILAIN_TEST_KEY", SENTINEL_KEY)
    monkeypatch.chdir(tmp_path)
    # every answer is unusable and repeats the caller's headers: rejections, notes and best-effort
    # problems then all quote the key, unless it was removed where the answer came in
    with FakeOpenAIServer(default=Reply("not a usable answer", echo_key=True)) as server:
        code = main(["run", "--task", "pick_and_place", "--problem", "1", "--interpreter", "vilain",
                     "--base-url", server.base_url, "--model", "fake-vlm", "--api-key-env", "VILAIN_TEST_KEY",
                     "--cache-dir", str(tmp_path / "cache"), "--record", str(tmp_path / "run.cassette"),
                     "--out", str(tmp_path / "out"), "--max-cp", "1"])
        requests = server.chat_requests
    printed = capsys.readouterr()
    assert code == 1 and len(requests) == 6  # three rounds for the detector, three for the reviser
    assert all(r.bearer_matches(SENTINEL_KEY) for r in requests)
    assert "[redacted]" in printed.out  # the echo was there, without the key
    written = [p for p in tmp_path.rglob("*") if p.is_file()]
    assert {"episode.json", "run.cassette"} <= {p.name for p in written}
    assert any(p.suffix == ".json" and "cache" in p.parts for p in written)
    for text in [printed.out, printed.err] + [p.read_bytes().decode("utf-8", "replace") for p in written]:
        for piece in PIECES:
            assert piece not in text
    # and the requests sent back to the server did not carry it in their bodies either
    for request in requests:
        for piece in PIECES:
            assert piece.encode() not in request.raw_body
