"""An in-process model that answers from a script, for unit tests of the layers above.

It goes through the same records as a real backend (keys, usage, `ModelError`), so code tested
against it behaves the same against an endpoint. Tests of the backends themselves use the HTTP
fake in `tests/support/openai_server.py` instead.
"""

from __future__ import annotations

import threading
from typing import Any, Callable, Iterable, Union

from vilain_tamp.models.base import ChatModel, ChatRequest, ChatResponse, ModelError, Usage
from vilain_tamp.models.keys import request_key

Answer = Union[str, BaseException, Callable[[ChatRequest], str]]


class ScriptedModel(ChatModel):
    """Answers in turn from `answers` (text, an exception to raise, or a function of the request),
    or, when given a single callable, from that callable for every request.

    Token counts are whitespace word counts: rough, but deterministic and non-zero.
    """

    def __init__(self, answers: Iterable[Answer] | Callable[[ChatRequest], str], *, name: str = "scripted") -> None:
        self.name = name
        self._function = answers if callable(answers) else None
        self._queue: list[Answer] = [] if callable(answers) else list(answers)
        self.requests: list[ChatRequest] = []
        self._lock = threading.Lock()

    def __repr__(self) -> str:
        return f"ScriptedModel(name={self.name!r}, remaining={len(self._queue)})"

    def identity(self) -> dict[str, Any]:
        return {"backend": "scripted", "name": self.name}

    @property
    def remaining(self) -> int:
        return len(self._queue)

    def complete(self, request: ChatRequest) -> ChatResponse:
        with self._lock:
            self.requests.append(request)
            if self._function is not None:
                answer: Answer = self._function
            elif self._queue:
                answer = self._queue.pop(0)
            else:
                raise ModelError(
                    "script_exhausted",
                    f"scripted model {self.name!r} has no answer left for the {request.purpose!r} request"
                    f" (call {len(self.requests)})",
                    purpose=request.purpose,
                )
        if isinstance(answer, BaseException):
            raise answer
        text = answer(request) if callable(answer) else answer
        if not isinstance(text, str):
            raise TypeError(f"a scripted answer must be str, got {type(text).__name__}")
        prompt_words = sum(len(m.text.split()) for m in request.messages)
        return ChatResponse(
            text=text,
            model=request.model,
            usage=Usage(prompt_tokens=prompt_words, completion_tokens=len(text.split())),
            latency_s=0.0,
            cached=False,
            request_key=request_key(request, self.identity()),
        )
