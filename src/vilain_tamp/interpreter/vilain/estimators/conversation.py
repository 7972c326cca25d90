"""Ask a model, read its answer strictly, and ask again (a bounded number of times) when it is unusable.

Every stage of ViLaIn, the reviser and the baseline talk to models the same way: a request, a
strict reader for the answer, and on an `AnswerError` the rejected answer plus the reason sent
back in the same conversation. Every call lands in a `CallLedger`, which becomes
`Proposal.model_calls` and `model_time_s`. A `ModelError` (endpoint down, time-out, retries
used up) is not the model's mistake and is not retried here: it propagates, carrying the ledger.

An answer too long to be one (over `MAX_ANSWER_CHARS`, rejected as such by every reader) is not
sent back in the retry turn: the turn says how long it was instead (`shown_answer`), so a model
that writes a megabyte does not make every later request a megabyte larger.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from typing import Any, Callable, Generic, Sequence, TypeVar

from vilain_tamp.interpreter.vilain.answers.text import MAX_ANSWER_CHARS, AnswerError
from vilain_tamp.interpreter.vilain.estimators.prompting import render, template_versions
from vilain_tamp.models.base import ChatMessage, ChatModel, ChatRequest, ModelError, one_line
from vilain_tamp.models.config import ModelConfig

T = TypeVar("T")


def shown_answer(answer: str, what: str = "answer") -> str:
    """The answer as it may be sent back or kept: itself, or a short placeholder when oversized."""
    if len(answer) > MAX_ANSWER_CHARS:
        return f"(an {what} of {len(answer):,} characters, too long to be one, not repeated here)"
    return answer if answer.strip() else f"(an empty {what})"


@dataclass(frozen=True)
class ModelCall:
    """One answered (or failed) request, for the episode record."""

    purpose: str
    model: str
    round: int  # 1 for the first answer of a stage, 2 for its first retry, ...
    prompt_tokens: int = 0
    completion_tokens: int = 0
    latency_s: float = 0.0  # of the original call, also for cached or replayed answers
    cached: bool = False
    attempts: int = 1  # HTTP attempts inside the backend (rate limits, 5xx)
    request_key: str | None = None
    accepted: bool = False
    rejection: str | None = None  # why the answer was not usable (first line)
    error_kind: str | None = None  # a ModelError kind when the call itself failed
    #: name -> hash (version) of every prompt template this call's messages were made from
    prompt_templates: dict[str, str] = field(default_factory=dict)
    #: the form the accepted answer was read in, where a stage reads more than one (the object
    #: estimator: "normalised" or "qwen" boxes); None otherwise
    answer_format: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class CallLedger:
    """The calls of one interpretation, in order."""

    calls: list[ModelCall] = field(default_factory=list)

    @property
    def time_s(self) -> float:
        """Sum of recorded latencies: replays report the same time as the run they replay."""
        return sum(call.latency_s for call in self.calls)

    def dicts(self) -> list[dict[str, Any]]:
        return [call.to_dict() for call in self.calls]

    def attach_to(self, error: ModelError) -> ModelError:
        """Let whoever catches the error account for the calls made before it."""
        error.model_calls = self.dicts()  # type: ignore[attr-defined]  # not declared by ModelError
        error.model_time_s = self.time_s  # type: ignore[attr-defined]  # (read with getattr)
        return error


@dataclass(frozen=True)
class Speaker:
    """A model and the request settings used with it."""

    model: ChatModel
    name: str  # the model name put in requests (part of every cache and cassette key)
    temperature: float = 0.0
    seed: int | None = None
    max_tokens: int | None = None
    top_p: float | None = None
    sample: int = 0  # which independent answer of a repeated experiment (keys the cache per sample)


def model_name_of(model: ChatModel) -> str | None:
    """The configured model name of a backend, looking through wrappers (log, record, cache)."""
    current: Any = model
    for _ in range(16):
        if current is None:
            return None
        config = getattr(current, "config", None)
        if isinstance(config, ModelConfig):
            return config.model
        current = getattr(current, "inner", None)
    return None


def speaker_for(model: ChatModel, name: str | None, what: str, **settings: Any) -> Speaker:
    resolved = name or model_name_of(model)
    if not resolved:
        raise ValueError(
            f"cannot tell which model name to send for the {what}: pass {what}_name= "
            "(needed for replayed and scripted models, which carry no config)"
        )
    return Speaker(model, resolved, **settings)


@dataclass
class Exchange(Generic[T]):
    """The outcome of one stage: the accepted value, or the last answer and why it was rejected."""

    value: T | None
    answer: str  # the last answer's text
    error: AnswerError | None
    rounds: int
    messages: tuple[ChatMessage, ...] = ()  # the conversation as sent last, for tests and records

    @property
    def ok(self) -> bool:
        return self.error is None

    def rejection(self) -> AnswerError:
        """Why the last answer was rejected, for an exchange that accepted none."""
        if self.error is None:
            raise ValueError(f"the exchange accepted an answer in round {self.rounds}: nothing was rejected")
        return self.error


def converse(
    speaker: Speaker,
    purpose: str,
    messages: Sequence[ChatMessage],
    read: Callable[[str], T],
    ledger: CallLedger,
    *,
    expected: str,
    retries: int = 2,
    json_schema: dict[str, Any] | None = None,
    schema_name: str = "answer",
    templates: Sequence[str] = (),
    answer_format: Callable[[T], str] | None = None,
) -> Exchange[T]:
    """Ask until `read` accepts an answer or `retries` re-asks are used up.

    `expected` says, in one sentence, what a correct answer looks like; it ends every retry
    message. `templates` names the prompt templates the messages were rendered from; each call
    records them with their hashes (and `retry` from the second round on); `answer_format` says, of
    an accepted value, which form it was read in, for the call record. Raises `ModelError`
    (with the ledger attached) when a call fails.
    """
    conversation = list(messages)
    answer = ""
    error: AnswerError | None = None
    for round_number in range(1, retries + 2):
        request = ChatRequest(
            model=speaker.name,
            messages=conversation,
            temperature=speaker.temperature,
            max_tokens=speaker.max_tokens,
            seed=speaker.seed,
            top_p=speaker.top_p,
            sample=speaker.sample,
            json_schema=json_schema,
            schema_name=schema_name,
            purpose=purpose,
        )
        versions = template_versions(list(templates) + (["retry"] if round_number > 1 else []))
        started = time.perf_counter()
        try:
            response = speaker.model.complete(request)
        except ModelError as failure:
            ledger.calls.append(
                ModelCall(
                    purpose=purpose,
                    model=speaker.name,
                    round=round_number,
                    latency_s=time.perf_counter() - started,
                    attempts=failure.attempts or 1,
                    request_key=getattr(failure, "key", None),
                    error_kind=failure.kind,
                    prompt_templates=versions,
                )
            )
            ledger.attach_to(failure)
            raise  # the model's error itself, with the calls made before it
        answer = response.text
        try:
            value = read(answer)
        except AnswerError as rejected:
            error = rejected
        else:
            error = None
        ledger.calls.append(
            ModelCall(
                purpose=purpose,
                model=response.model,
                round=round_number,
                prompt_tokens=response.usage.prompt_tokens,
                completion_tokens=response.usage.completion_tokens,
                latency_s=response.latency_s,
                cached=response.cached,
                attempts=response.attempts,
                request_key=response.request_key,
                accepted=error is None,
                rejection=None if error is None else one_line(str(error), 300),
                prompt_templates=versions,
                answer_format=answer_format(value) if error is None and answer_format is not None else None,
            )
        )
        if error is None:
            return Exchange(value, answer, None, round_number, tuple(conversation))
        if round_number <= retries:
            conversation = conversation + [
                ChatMessage.assistant(shown_answer(answer)),
                ChatMessage.user(render("retry", problems=str(error), expected=expected)),
            ]
    return Exchange(None, answer, error, retries + 1, tuple(conversation))


def model_speakers(model: Any, detector: Any, model_name: str | None, detector_model_name: str | None,
                   max_answer_retries: int, **settings: Any) -> tuple[Speaker, Speaker]:
    """The speakers of the main model and of the object detector (the main model when none is given).

    Shared by ViLaIn and the baseline, so both reach their models the same way.
    """
    if isinstance(max_answer_retries, bool) or not isinstance(max_answer_retries, int) or max_answer_retries < 0:
        raise ValueError(f"max_answer_retries must be a non-negative integer, got {max_answer_retries!r}")
    speaker = speaker_for(model, model_name, "model", **settings)
    if detector is None:
        if detector_model_name is None:
            return speaker, speaker
        return speaker, speaker_for(model, detector_model_name, "detector_model", **settings)
    return speaker, speaker_for(detector, detector_model_name, "detector_model", **settings)
