"""The one interface every model backend speaks: chat requests with text and images in, text out.

Estimators, the reviser and the baseline build a `ChatRequest` and call `ChatModel.complete`;
whether the answer comes from an HTTP endpoint, the on-disk cache, a cassette or a test script is
decided by how the model object was assembled, never by the caller. Requests and responses are
plain records so they can be hashed, cached, replayed and summarised for the evaluation.
"""

from __future__ import annotations

import hashlib
import re
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence, Union

from vilain_tamp.errors import InputError
from vilain_tamp.models.redact import redact

ROLES = ("system", "user", "assistant")

# Image formats the OpenAI-style APIs accept, recognised by their first bytes.
_IMAGE_SIGNATURES = (
    (b"\x89PNG\r\n\x1a\n", "image/png"),
    (b"\xff\xd8\xff", "image/jpeg"),
    (b"GIF87a", "image/gif"),
    (b"GIF89a", "image/gif"),
)

# The kinds of `ModelError`, so callers can react to data instead of parsing messages.
MODEL_ERROR_KINDS = (
    "endpoint",  # the endpoint cannot be reached (connection refused, DNS) or has no such route
    "auth",  # the key was rejected (401/403) or is missing
    "model_not_found",  # the server does not know the model name
    "rate_limited",  # 429 after every retry
    "server_error",  # 5xx after every retry
    "timeout",  # no complete answer within the request's deadline (timeout_s), after every retry
    "deadline",  # the episode's model time (episode_model_time_s, --model-timeout) is used up
    "bad_request",  # the server rejected the request (400/422 and other 4xx)
    "malformed_response",  # the answer was not a chat completion we can use
    "refused",  # the model declined to answer
    "replay_miss",  # a replayed run asked something the cassette does not hold
    "script_exhausted",  # a scripted test model ran out of answers
)


def one_line(text: str, limit: int = 300) -> str:
    """Collapse whitespace so an error stays on one line, and cap its length."""
    flat = re.sub(r"\s+", " ", str(text)).strip()
    return flat if len(flat) <= limit else flat[: limit - 1] + "…"


class ModelError(InputError):
    """A model call failed in a way a user can fix or must know about; the message is one line,
    redacted (no API key or Authorization value, whatever a server said)."""

    def __init__(
        self,
        kind: str,
        message: str,
        *,
        status: int | None = None,
        attempts: int | None = None,
        purpose: str | None = None,
    ) -> None:
        if kind not in MODEL_ERROR_KINDS:
            raise ValueError(f"unknown model error kind {kind!r}")
        self.kind = kind
        self.status = status
        self.attempts = attempts
        self.purpose = purpose
        super().__init__(one_line(redact(str(message)), limit=600))

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "message": str(self),
            "status": self.status,
            "attempts": self.attempts,
            "purpose": self.purpose,
        }


def sniff_image_type(data: bytes) -> str | None:
    """The MIME type of encoded image bytes, or None when they are not an image we can send."""
    for signature, mime in _IMAGE_SIGNATURES:
        if data.startswith(signature):
            return mime
    if len(data) >= 12 and data[:4] == b"RIFF" and data[8:12] == b"WEBP":
        return "image/webp"
    return None


@dataclass(frozen=True)
class TextPart:
    """A piece of text inside a message."""

    text: str

    def __post_init__(self) -> None:
        if not isinstance(self.text, str):
            raise InputError(f"a text part must be a str, got {type(self.text).__name__}")


@dataclass(frozen=True, repr=False)
class ImagePart:
    """An encoded image (PNG, JPEG, …) inside a message; sent as a base64 data URL.

    The bytes are loaded when the part is made, so a request hashes and replays the same way
    even if the file changes later. `path` is kept only for readable summaries.
    """

    data: bytes
    mime_type: str = ""
    detail: str | None = None  # "low" | "high" | "auto" for OpenAI; None leaves it to the server
    path: str | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.data, (bytes, bytearray)) or not self.data:
            raise InputError("an image part needs the encoded image bytes")
        if isinstance(self.data, bytearray):
            object.__setattr__(self, "data", bytes(self.data))
        sniffed = sniff_image_type(self.data)
        if not self.mime_type:
            if sniffed is None:
                where = self.path or "image bytes"
                raise InputError(f"{where}: not a PNG, JPEG, GIF or WebP image")
            object.__setattr__(self, "mime_type", sniffed)
        if self.detail not in (None, "low", "high", "auto"):
            raise InputError(f"image detail must be low, high or auto, got {self.detail!r}")

    @staticmethod
    def from_path(path: str | Path, *, detail: str | None = None) -> "ImagePart":
        """Load an image file; a missing or unreadable file is bad user input."""
        p = Path(path)
        try:
            data = p.read_bytes()
        except OSError as error:
            raise InputError(f"cannot read image: {error.strerror or error}", where=str(p)) from None
        return ImagePart(data=data, detail=detail, path=str(p))

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.data).hexdigest()

    def __repr__(self) -> str:
        origin = f", path={self.path!r}" if self.path else ""
        return f"ImagePart({self.mime_type}, {len(self.data)} bytes, sha256={self.sha256[:12]}{origin})"


Part = Union[TextPart, ImagePart]
PartLike = Union[Part, str, bytes, Path]


def as_part(value: PartLike) -> Part:
    """str → text, bytes or Path → image; parts pass through."""
    if isinstance(value, (TextPart, ImagePart)):
        return value
    if isinstance(value, str):
        return TextPart(value)
    if isinstance(value, (bytes, bytearray)):
        return ImagePart(data=bytes(value))
    if isinstance(value, Path):
        return ImagePart.from_path(value)
    raise InputError(f"a message part must be text or an image, got {type(value).__name__}")


@dataclass(frozen=True)
class ChatMessage:
    """One chat turn: a role and its parts (text and, for the user, images)."""

    role: str
    parts: tuple[Part, ...]

    def __init__(self, role: str, parts: Iterable[PartLike] | PartLike) -> None:
        if role not in ROLES:
            raise InputError(f"message role must be one of {', '.join(ROLES)}, got {role!r}")
        if isinstance(parts, (str, bytes, bytearray, Path, TextPart, ImagePart)):
            parts = [parts]
        converted = tuple(as_part(p) for p in parts)
        if not converted:
            raise InputError(f"a {role} message needs at least one part")
        if role != "user" and any(isinstance(p, ImagePart) for p in converted):
            raise InputError(f"only user messages may carry images, not {role} messages")
        object.__setattr__(self, "role", role)
        object.__setattr__(self, "parts", converted)

    @staticmethod
    def system(*parts: PartLike) -> "ChatMessage":
        return ChatMessage("system", parts)

    @staticmethod
    def user(*parts: PartLike) -> "ChatMessage":
        return ChatMessage("user", parts)

    @staticmethod
    def assistant(*parts: PartLike) -> "ChatMessage":
        return ChatMessage("assistant", parts)

    @property
    def text(self) -> str:
        """The text parts joined, for summaries and simple backends."""
        return "\n\n".join(p.text for p in self.parts if isinstance(p, TextPart))

    @property
    def images(self) -> tuple[ImagePart, ...]:
        return tuple(p for p in self.parts if isinstance(p, ImagePart))


@dataclass(frozen=True)
class ChatRequest:
    """Everything that decides an answer, plus `purpose` (which stage asked, for logs only)."""

    model: str
    messages: Sequence[ChatMessage]  # stored as a tuple
    temperature: float = 0.0
    max_tokens: int | None = None
    seed: int | None = None
    json_schema: dict[str, Any] | None = None
    schema_name: str = "answer"
    purpose: str = "unspecified"
    top_p: float | None = None  # nucleus sampling; None leaves it to the server
    sample: int = 0  # which independent answer of a repeated experiment this is (part of the key when > 0)

    def __post_init__(self) -> None:
        if not isinstance(self.model, str) or not self.model.strip():
            raise InputError("a chat request needs a model name")
        messages = tuple(self.messages)
        if not messages or not all(isinstance(m, ChatMessage) for m in messages):
            raise InputError("a chat request needs one or more ChatMessage objects")
        object.__setattr__(self, "messages", messages)
        if isinstance(self.temperature, bool) or not isinstance(self.temperature, (int, float)):
            raise InputError(f"temperature must be a number, got {self.temperature!r}")
        if not 0.0 <= float(self.temperature) <= 2.0:
            raise InputError(f"temperature must be between 0 and 2, got {self.temperature}")
        object.__setattr__(self, "temperature", float(self.temperature))
        if self.max_tokens is not None and (
            isinstance(self.max_tokens, bool) or not isinstance(self.max_tokens, int) or self.max_tokens < 1
        ):
            raise InputError(f"max_tokens must be a positive integer, got {self.max_tokens!r}")
        if self.seed is not None and (isinstance(self.seed, bool) or not isinstance(self.seed, int)):
            raise InputError(f"seed must be an integer, got {self.seed!r}")
        if self.top_p is not None:
            if isinstance(self.top_p, bool) or not isinstance(self.top_p, (int, float)) or not 0.0 < self.top_p <= 1.0:
                raise InputError(f"top_p must be a number in (0, 1], got {self.top_p!r}")
            object.__setattr__(self, "top_p", float(self.top_p))
        if isinstance(self.sample, bool) or not isinstance(self.sample, int) or self.sample < 0:
            raise InputError(f"sample must be a non-negative integer, got {self.sample!r}")
        if self.json_schema is not None and not isinstance(self.json_schema, dict):
            raise InputError("json_schema must be a dict (a JSON Schema object)")
        if not re.fullmatch(r"[A-Za-z0-9_-]{1,64}", self.schema_name or ""):
            raise InputError(f"schema_name must be 1-64 letters, digits, _ or -, got {self.schema_name!r}")


@dataclass(frozen=True)
class Usage:
    """Tokens the server reported; 0 when it did not say."""

    prompt_tokens: int = 0
    completion_tokens: int = 0

    @property
    def total_tokens(self) -> int:
        return self.prompt_tokens + self.completion_tokens


@dataclass(frozen=True)
class ChatResponse:
    """The answer and what it cost. `cached` means no model was called for this answer;
    `latency_s` is then the latency of the original call (wall time including retries)."""

    text: str
    model: str
    usage: Usage
    latency_s: float
    cached: bool
    request_key: str
    finish_reason: str | None = None
    attempts: int = 1

    def to_dict(self) -> dict[str, Any]:
        """The stored form (cache entries, cassettes); `cached` is decided when it is read back."""
        return {
            "text": self.text,
            "model": self.model,
            "usage": {
                "prompt_tokens": self.usage.prompt_tokens,
                "completion_tokens": self.usage.completion_tokens,
            },
            "latency_s": self.latency_s,
            "request_key": self.request_key,
            "finish_reason": self.finish_reason,
            "attempts": self.attempts,
        }

    @staticmethod
    def from_dict(data: Any, *, cached: bool) -> "ChatResponse":
        """Strictly rebuild a stored response; raises ValueError on anything unexpected."""
        if not isinstance(data, dict):
            raise ValueError("response is not an object")
        usage = data.get("usage")
        if not isinstance(usage, dict):
            raise ValueError("usage is not an object")
        finish = data.get("finish_reason")
        response = ChatResponse(
            text=_typed(data.get("text"), str, "text"),
            model=_typed(data.get("model"), str, "model"),
            usage=Usage(
                prompt_tokens=_count(usage.get("prompt_tokens"), "prompt_tokens"),
                completion_tokens=_count(usage.get("completion_tokens"), "completion_tokens"),
            ),
            latency_s=float(_typed(data.get("latency_s"), (int, float), "latency_s")),
            cached=cached,
            request_key=_typed(data.get("request_key"), str, "request_key"),
            finish_reason=None if finish is None else _typed(finish, str, "finish_reason"),
            attempts=_count(data.get("attempts", 1), "attempts"),
        )
        if response.latency_s < 0:
            raise ValueError("negative latency")
        return response


def _typed(value: Any, kind: type | tuple[type, ...], name: str) -> Any:
    if isinstance(value, bool) or not isinstance(value, kind):
        raise ValueError(f"{name} has the wrong type")
    return value


def _count(value: Any, name: str) -> int:
    value = _typed(value, int, name)
    if value < 0:
        raise ValueError(f"{name} is negative")
    return value


class ChatModel(ABC):
    """Anything that answers chat requests. Wrappers (cache, log, record) are ChatModels too."""

    @abstractmethod
    def complete(self, request: ChatRequest) -> ChatResponse:
        """Answer one request, or raise `ModelError` with a one-line message."""

    def identity(self) -> dict[str, Any]:
        """What besides the request decides the answer (endpoint, answer-format settings).

        It goes into request keys, so a cache never mixes answers from two endpoints. It must
        never contain a credential.
        """
        return {"backend": type(self).__name__}

    def close(self) -> None:  # noqa: B027 - not abstract: a default for backends with nothing to release
        """Release connections; the default has nothing to release."""

    def __enter__(self) -> "ChatModel":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
