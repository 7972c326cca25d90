"""Record a run's model calls to a cassette, and replay them later without any model.

A cassette is a JSON-lines file: one line per answered call, holding the request key, the backend
identity the key was computed with, a readable summary of the request and the response. Replay
answers from it alone and never calls out; a request it has not seen is a loud `ReplayMiss`
naming the request's purpose and key, because silently asking a live model would make a
"replayed" episode something else. Failed calls are not recorded. Lines are written through the
redaction step (`models.redact`), and answers read back go through it again.
"""

from __future__ import annotations

import dataclasses
import json
import os
import threading
from pathlib import Path
from typing import Any

from vilain_tamp.errors import InputError
from vilain_tamp.models.base import ChatModel, ChatRequest, ChatResponse, ModelError
from vilain_tamp.models.keys import canonical_json, request_key, request_summary
from vilain_tamp.models.redact import redact, redact_data

CASSETTE_VERSION = 1

try:  # POSIX: serialise appends from several processes
    import fcntl
except ImportError:  # pragma: no cover - not on Windows
    fcntl = None  # type: ignore[assignment]  # not POSIX: checked before use, appends are then not serialised


class ReplayMiss(ModelError):
    """The cassette holds no answer for this request."""

    def __init__(self, message: str, *, key: str, purpose: str) -> None:
        self.key = key
        super().__init__("replay_miss", message, purpose=purpose)


class RecordingModel(ChatModel):
    """Passes calls to `inner` and appends each answered call to the cassette."""

    def __init__(self, inner: ChatModel, cassette_path: str | Path) -> None:
        self.inner = inner
        self.path = Path(cassette_path)
        self._lock = threading.Lock()

    def __repr__(self) -> str:
        return f"RecordingModel({self.inner!r}, {str(self.path)!r})"

    def identity(self) -> dict[str, Any]:
        return self.inner.identity()

    def close(self) -> None:
        self.inner.close()

    def complete(self, request: ChatRequest) -> ChatResponse:
        identity = self.inner.identity()
        key = request_key(request, identity)
        response = self.inner.complete(request)
        line = redact_data({
            "v": CASSETTE_VERSION,
            "key": key,
            "endpoint": identity,
            "request": request_summary(request),
            "response": dataclasses.replace(response, request_key=key).to_dict(),
            "was_cached": response.cached,
        })
        data = (json.dumps(line, ensure_ascii=False, sort_keys=True) + "\n").encode("utf-8")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._lock:
            fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
            try:
                if fcntl is not None:
                    fcntl.flock(fd, fcntl.LOCK_EX)
                os.write(fd, data)
            finally:
                os.close(fd)  # closing releases the lock
        return response


class ReplayModel(ChatModel):
    """Answers only from a cassette. The same sequence of requests gets the same answers.

    A request recorded n times is answered with its recordings in order, then the last one
    again (as a cache would); `cached` is True for every replayed answer.
    """

    def __init__(self, cassette_path: str | Path) -> None:
        self.path = Path(cassette_path)
        self.skipped_lines = 0
        self._answers: dict[str, list[ChatResponse]] = {}
        self._identities: list[dict[str, Any]] = []
        self._served: dict[str, int] = {}
        self._lock = threading.Lock()
        self._load()

    def __repr__(self) -> str:
        return f"ReplayModel({str(self.path)!r})"

    def _load(self) -> None:
        try:
            text = self.path.read_text(encoding="utf-8")
        except OSError as error:
            raise InputError(f"cannot read cassette: {error.strerror or error}", where=str(self.path)) from None
        seen_identities: set[str] = set()
        for raw in text.splitlines():
            if not raw.strip():
                continue
            try:
                line = json.loads(raw)
                if not isinstance(line, dict) or line.get("v") != CASSETTE_VERSION:
                    raise ValueError("not a cassette line")
                key, identity = line.get("key"), line.get("endpoint")
                if not isinstance(key, str) or not isinstance(identity, dict):
                    raise ValueError("no key or endpoint")
                response = ChatResponse.from_dict(line.get("response"), cached=True)
                if response.request_key != key:
                    raise ValueError("key mismatch")
            except ValueError:
                self.skipped_lines += 1  # e.g. a line cut short by a crash; its request will miss
                continue
            response = dataclasses.replace(response, text=redact(response.text), model=redact(response.model))
            self._answers.setdefault(key, []).append(response)
            marker = canonical_json(identity)
            if marker not in seen_identities:
                seen_identities.add(marker)
                self._identities.append(identity)

    def identity(self) -> dict[str, Any]:
        return dict(self._identities[0]) if self._identities else {"backend": "replay"}

    def __len__(self) -> int:
        return sum(len(v) for v in self._answers.values())

    def complete(self, request: ChatRequest) -> ChatResponse:
        keys = [request_key(request, identity) for identity in self._identities]
        with self._lock:
            for key in keys:
                answers = self._answers.get(key)
                if answers:
                    index = self._served.get(key, 0)
                    self._served[key] = index + 1
                    return answers[min(index, len(answers) - 1)]
        key = keys[0] if keys else request_key(request, self.identity())
        raise ReplayMiss(
            f"replay miss: cassette {self.path} has no answer for the {request.purpose!r} request"
            f" (model {request.model!r}, key {key}); record the run again with a live model",
            key=key,
            purpose=request.purpose,
        )
