"""The fake server also runs as a script for manual trials."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from vilain_tamp.models import ChatMessage, ChatRequest, ModelConfig, ModelError, build_chat_model

SCRIPT = Path(__file__).resolve().parents[1] / "support" / "openai_server.py"


def test_the_script_serves_the_answers_file(tmp_path):
    answers = tmp_path / "answers.json"
    answers.write_text(json.dumps(["(define (problem p1))", {"status": 404, "code": "model_not_found",
                                                             "message": "The model does not exist"}]))
    process = subprocess.Popen(
        [sys.executable, str(SCRIPT), "--script", str(answers), "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = process.stdout.readline()
        assert line.startswith("fake OpenAI server listening on http://127.0.0.1:"), process.stderr.read()
        base_url = line.split()[-1]
        model = build_chat_model(ModelConfig(base_url=base_url, model="fake-vlm", max_retries=0), environ={})
        request = ChatRequest(model="fake-vlm", messages=[ChatMessage.user("go")])
        assert model.complete(request).text == "(define (problem p1))"
        try:
            model.complete(request)
        except ModelError as error:
            assert error.kind == "model_not_found"
        else:
            raise AssertionError("the second scripted step should fail")
        model.close()
    finally:
        process.terminate()
        process.wait(timeout=10)
        process.stdout.close()
        process.stderr.close()
