"""A backend for any OpenAI-compatible chat-completions endpoint (OpenAI, vLLM, Ollama, llama.cpp).

Uses the official `openai` client with its own retries switched off: the retry loop lives here so
that what is retried, how long we wait (Retry-After honoured, capped) and how many attempts were
made are deterministic and visible in the response and the error. The body is read raw and parsed
strictly, because model servers differ and their output is untrusted.
"""

from __future__ import annotations

import time
from typing import Any, Callable

import openai

from vilain_tamp.models.backoff import RetryPolicy
from vilain_tamp.models.base import ChatModel, ChatRequest, ChatResponse, ModelError
from vilain_tamp.models.config import LOCAL_PLACEHOLDER_KEY, ModelConfig
from vilain_tamp.models.keys import request_key
from vilain_tamp.models.openai_errors import CallFailure, classify, mentions_response_format, redact
from vilain_tamp.models.openai_wire import (
    MalformedResponse,
    RefusedResponse,
    parse_completion,
    response_format,
    wire_messages,
)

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
    ) -> None:
        self.config = config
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
        # The key lives only inside the client; it is used for scrubbing server text, never stored here.
        self._client = openai.OpenAI(
            base_url=config.base_url,
            api_key=key,
            timeout=config.timeout_s,
            max_retries=0,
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
        fmt = response_format(request, self._mode, self.config.strict_schema)
        if fmt is not None:
            params["response_format"] = fmt
        if self.config.extra_body:
            params["extra_body"] = dict(self.config.extra_body)
        return params

    def complete(self, request: ChatRequest) -> ChatResponse:
        key = request_key(request, self.identity())
        started = time.perf_counter()
        attempts = 0
        retries = 0
        while True:
            attempts += 1
            try:
                raw = self._client.chat.completions.with_raw_response.create(**self._params(request))
                body = raw.text
            except openai.OpenAIError as error:
                failure = classify(error, self._secret())
            else:
                try:
                    parsed = parse_completion(body, request.model)
                except RefusedResponse as refusal:
                    failure = CallFailure("refused", False, redact(str(refusal), self._secret()))
                    raise self._error(request, failure, attempts) from None
                except MalformedResponse as bad:
                    failure = CallFailure("malformed_response", False, redact(str(bad), self._secret()))
                    raise self._error(request, failure, attempts) from None
                return ChatResponse(
                    text=parsed.text,
                    model=parsed.model,
                    usage=parsed.usage,
                    latency_s=time.perf_counter() - started,
                    cached=False,
                    request_key=key,
                    finish_reason=parsed.finish_reason,
                    attempts=attempts,
                )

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
            retries += 1
            self._sleep(self.policy.delay(retries, failure.retry_after, salt=key))

    def _error(self, request: ChatRequest, failure: CallFailure, attempts: int) -> ModelError:
        """One line that names the setting to fix."""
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
            text = f"the model endpoint {url} did not answer within {c.timeout_s:g} s{tried} (model {request.model!r}); raise timeout_s or check the server"
        elif failure.kind == "auth":
            text = f"the model endpoint {url} rejected the API key from {c.api_key_env} ({status}{said}); check {c.api_key_env}"
        elif failure.kind == "model_not_found":
            text = f"model {request.model!r} not found at {url} ({status}{said}); check the model name"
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
