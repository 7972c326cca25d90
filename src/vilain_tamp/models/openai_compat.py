"""A backend for any OpenAI-compatible chat-completions endpoint (OpenAI, vLLM, Ollama, llama.cpp).

Uses the official `openai` client with its own retries switched off: the retry loop lives here so
that what is retried, how long we wait and how many attempts were made are deterministic and
visible in the response and the error. The body is read raw and parsed strictly, because model
servers differ and their output is untrusted.

Time is bounded three ways. Each HTTP attempt has one deadline for all of it (`timeout_s`, see
`models.transport`). Every attempt and wait is charged to the episode's `ModelTimeBudget`
(`episode_model_time_s`), which also shortens the last attempts' deadlines; once it is spent the
call fails with kind "deadline". A server's Retry-After is honoured while the waits of one request
add up to no more than `retry_after_cap_s` and fit the time left; a server that asks for more is
not waited out, the call fails at once and says what the server asked for.

The key is registered with `models.redact` when it is read, and everything that comes back (answer
text, model name, errors) is redacted before it leaves this class. A key about to go over plain
HTTP to a host other than loopback is warned about when the backend is built.
"""

from __future__ import annotations

import time
import warnings
from typing import Any, Callable
from urllib.parse import urlsplit

import openai

from vilain_tamp.models.backoff import RetryPolicy
from vilain_tamp.models.base import ChatModel, ChatRequest, ChatResponse, ModelError
from vilain_tamp.models.config import LOCAL_PLACEHOLDER_KEY, ModelConfig
from vilain_tamp.models.deadline import ModelTimeBudget
from vilain_tamp.models.keys import request_key
from vilain_tamp.models.openai_errors import CallFailure, classify, mentions_response_format, redact
from vilain_tamp.models.openai_wire import (
    MalformedResponse,
    RefusedResponse,
    parse_completion,
    response_format,
    wire_messages,
)
from vilain_tamp.models.redact import register_secret
from vilain_tamp.models.throttle import Limiter, Slot, ThrottleTimeout, estimated_tokens
from vilain_tamp.models.transport import ResponseTooLarge, make_transport

# With response_format="auto", the formats tried in turn when a server rejects one.
_FALLBACK = {"json_schema": "json_object", "json_object": "none"}


class OpenAICompatModel(ChatModel):
    """Calls `POST {base_url}/chat/completions`; raises `ModelError` with one line on failure."""

    def __init__(
        self,
        config: ModelConfig,
        *,
        environ: dict[str, str] | None = None,
        sleep: Callable[[float], None] = time.sleep,
        budget: ModelTimeBudget | None = None,
        limiter: Limiter | None = None,
    ) -> None:
        self.config = config
        self.limiter = limiter  # the endpoint's concurrency and rate limits, shared across processes
        self.budget = budget if budget is not None else ModelTimeBudget(config.episode_model_time_s)
        self.policy = RetryPolicy(
            max_retries=config.max_retries,
            initial_s=config.backoff_initial_s,
            max_s=config.backoff_max_s,
            retry_after_cap_s=config.retry_after_cap_s,
            jitter=config.jitter,
        )
        self._sleep = sleep
        self._mode = "json_schema" if config.response_format == "auto" else config.response_format
        key = config.read_api_key(environ)
        if key != LOCAL_PLACEHOLDER_KEY:
            register_secret(key)
            parts = urlsplit(config.base_url)
            if parts.scheme == "http" and not config.is_local:
                warnings.warn(
                    f"the API key from {config.api_key_env} will be sent over plain HTTP to {parts.hostname}, where"
                    " anyone on the way can read it; use an https:// base_url (only loopback endpoints are exempt)",
                    UserWarning,
                    stacklevel=2,
                )
        # The key lives only inside the client; it is used for scrubbing server text, never stored here.
        self._transport = make_transport()
        self._client = openai.OpenAI(
            base_url=config.base_url,
            api_key=key,
            timeout=config.timeout_s,
            max_retries=0,
            http_client=openai.DefaultHttpxClient(transport=self._transport, timeout=config.timeout_s),
        )

    def __repr__(self) -> str:
        return f"OpenAICompatModel(base_url={self.config.base_url!r}, model={self.config.model!r})"

    def identity(self) -> dict[str, Any]:
        c = self.config
        return {
            "backend": "openai_compat",
            "base_url": c.base_url.rstrip("/"),
            "response_format": c.response_format,
            "strict_schema": c.strict_schema,
            "schema_in_prompt": c.schema_in_prompt,
            "max_tokens_param": c.max_tokens_param,
            "extra_body": c.extra_body,
        }

    @property
    def response_mode(self) -> str:
        """The answer format in use now (it can step down when response_format is "auto")."""
        return self._mode

    def close(self) -> None:
        self._client.close()

    def _secret(self) -> str | None:
        key = self._client.api_key
        return None if not key or key == LOCAL_PLACEHOLDER_KEY else key

    def _params(self, request: ChatRequest) -> dict[str, Any]:
        params: dict[str, Any] = {
            "model": request.model,
            "messages": wire_messages(request, self._mode, self.config.schema_in_prompt),
            "temperature": request.temperature,
        }
        if request.max_tokens is not None:
            params[self.config.max_tokens_param] = request.max_tokens
        if request.seed is not None:
            params["seed"] = request.seed
        if request.top_p is not None:
            params["top_p"] = request.top_p
        fmt = response_format(request, self._mode, self.config.strict_schema)
        if fmt is not None:
            params["response_format"] = fmt
        if self.config.extra_body:
            params["extra_body"] = dict(self.config.extra_body)
        return params

    def complete(self, request: ChatRequest) -> ChatResponse:
        key = request_key(request, self.identity())
        started = time.perf_counter()
        secret = self._secret()
        attempts = 0
        retries = 0
        waited_for_server = 0.0  # Retry-After waits of this request
        failure: CallFailure | None = None
        while True:
            left = self.budget.remaining_s()
            if left <= 0:
                raise self._deadline_error(request, failure, attempts)
            slot = self._acquire(request, failure, attempts, left)
            left = self.budget.remaining_s()
            limit = min(self.config.timeout_s, left)
            attempts += 1
            began = time.monotonic()
            try:
                if limit <= 0:
                    raise self._deadline_error(request, failure, attempts - 1)
                with self._transport.deadline(limit):
                    raw = self._client.chat.completions.with_raw_response.create(**self._params(request), timeout=limit)
                    body = raw.text
            except openai.OpenAIError as error:
                failure = classify(error, secret)
                if failure.kind == "rate_limited" and failure.retry_after and self.limiter is not None:
                    self.limiter.cool_down(min(failure.retry_after, self.policy.retry_after_cap_s))  # all the sweep's workers wait it out
            except ResponseTooLarge as error:
                failure = CallFailure("malformed_response", False, str(error))
            else:
                try:
                    parsed = parse_completion(body, request.model)
                except RefusedResponse as refusal:
                    failure = CallFailure("refused", False, redact(str(refusal), secret))
                    raise self._error(request, failure, attempts) from None
                except MalformedResponse as bad:
                    failure = CallFailure("malformed_response", False, redact(str(bad), secret))
                    raise self._error(request, failure, attempts) from None
                finally:
                    self.budget.charge(time.monotonic() - began)
                slot.settle(parsed.usage.total_tokens or estimated_tokens(request))
                return ChatResponse(
                    text=redact(parsed.text, secret),
                    model=redact(parsed.model, secret),
                    usage=parsed.usage,
                    latency_s=time.perf_counter() - started,
                    cached=False,
                    request_key=key,
                    finish_reason=redact(parsed.finish_reason, secret) if parsed.finish_reason else None,
                    attempts=attempts,
                )
            finally:
                slot.release()
            self.budget.charge(time.monotonic() - began)

            if failure.kind == "timeout" and limit < self.config.timeout_s:
                raise self._deadline_error(request, failure, attempts)  # the budget, not timeout_s, ran out
            if (
                self.config.response_format == "auto"
                and request.json_schema is not None
                and self._mode in _FALLBACK
                and mentions_response_format(failure)
            ):
                self._mode = _FALLBACK[self._mode]  # sticky: later calls start from the working format
                continue
            if not failure.retryable or retries >= self.policy.max_retries:
                raise self._error(request, failure, attempts) from None
            delay = self.policy.delay(retries + 1, failure.retry_after, salt=key)
            left = self.budget.remaining_s()
            if failure.retry_after is not None:
                allowed = self.policy.retry_after_cap_s - waited_for_server
                if failure.retry_after > allowed:
                    if allowed <= 0:
                        raise self._error(request, failure, attempts, waited=waited_for_server) from None
                    delay = allowed  # the rest of the cap, once; a server that insists is not waited out
                if delay >= left:
                    raise self._error(request, failure, attempts, left=left) from None
                waited_for_server += delay
            elif delay >= left:
                raise self._deadline_error(request, failure, attempts)
            retries += 1
            self._sleep(delay)
            self.budget.charge(delay)

    def _acquire(self, request: ChatRequest, failure: CallFailure | None, attempts: int, left: float) -> Slot:
        """A slot under the endpoint's limits; the wait is model time, and one longer than what is left ends the call."""
        if self.limiter is None:
            return Slot(None, 0.0)
        try:
            slot = self.limiter.acquire(left, tokens=estimated_tokens(request))
        except ThrottleTimeout:
            self.budget.charge(left)
            raise self._deadline_error(request, failure, attempts) from None
        self.budget.charge(slot.waited_s)
        return slot

    def _deadline_error(self, request: ChatRequest, failure: CallFailure | None, attempts: int) -> ModelError:
        b = self.budget
        tried = f" after {attempts} attempts" if attempts > 1 else ""
        last = ""
        if failure is not None:
            last = f"; the last attempt: {failure.kind}" + (f" ({failure.detail})" if failure.detail else "")
        text = (
            f"the model time of this episode is used up ({b.spent_s:.1f} s of episode_model_time_s = {b.total_s:g} s)"
            f" at the {request.purpose} request to {self.config.base_url}{tried}{last};"
            " raise --model-timeout (episode_model_time_s) or check the server"
        )
        status = failure.status if failure is not None else None
        return ModelError("deadline", text, status=status, attempts=attempts or None, purpose=request.purpose)

    def _error(self, request: ChatRequest, failure: CallFailure, attempts: int, *, waited: float | None = None,
               left: float | None = None) -> ModelError:
        """One line that names the setting to fix (`waited`, `left`: why a Retry-After was not waited out)."""
        c = self.config
        url = c.base_url
        tried = f" after {attempts} attempts" if attempts > 1 else ""
        said = f": {failure.detail}" if failure.detail else ""
        status = f"HTTP {failure.status}" if failure.status else ""
        if failure.kind == "endpoint" and failure.status is None:
            text = f"cannot reach the model endpoint {url} ({failure.detail}){tried}; check base_url or OPENAI_BASE_URL"
        elif failure.kind == "endpoint":
            text = (
                f"the model endpoint {url} has no chat-completions route ({status}{said}); check base_url"
                " (OpenAI-compatible servers usually end in /v1)"
            )
        elif failure.kind == "timeout":
            text = (
                f"the model endpoint {url} did not answer within {c.timeout_s:g} s{tried} (model {request.model!r};"
                " the whole request: connect and the complete answer); raise timeout_s or check the server"
            )
        elif failure.kind == "auth":
            text = f"the model endpoint {url} rejected the API key from {c.api_key_env} ({status}{said}); check {c.api_key_env}"
        elif failure.kind == "model_not_found":
            text = f"model {request.model!r} not found at {url} ({status}{said}); check the model name"
        elif failure.kind in ("rate_limited", "server_error") and failure.retry_after is not None and (
            waited is not None or left is not None
        ):
            asked = f"{status}{tried}: the server asks to wait {failure.retry_after:g} s"
            if left is not None:
                why = f"but only {left:.1f} s of this episode's model time are left"
                hint = "wait and rerun, or raise --model-timeout (episode_model_time_s)"
            else:
                why = f"after {waited:g} s of waiting, which retry_after_cap_s ({c.retry_after_cap_s:g} s) does not allow"
                hint = "wait and rerun, or raise retry_after_cap_s"
            what = "rate-limited by" if failure.kind == "rate_limited" else "unavailable:"
            text = f"{what} {url} ({asked}, {why}); {hint}"
        elif failure.kind == "rate_limited":
            text = f"rate-limited by {url} ({status}){tried}; wait, lower concurrency or raise max_retries"
        elif failure.kind == "server_error":
            text = f"the model endpoint {url} failed with {status}{tried}{said}"
        elif failure.kind == "bad_request":
            hint = ""
            if mentions_response_format(failure):
                hint = '; this server may not support json_schema: set response_format = "json_object", "none" or "auto"'
            text = f"the model endpoint {url} rejected the request ({status}{said}){hint}"
        elif failure.kind == "refused":
            text = f"model {request.model!r} refused the {request.purpose} request: {failure.detail}"
        else:
            text = f"malformed response from {url} (model {request.model!r}): {failure.detail}"
        return ModelError(failure.kind, text, status=failure.status, attempts=attempts, purpose=request.purpose)
