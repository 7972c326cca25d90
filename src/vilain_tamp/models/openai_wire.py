"""Our records to and from the OpenAI chat-completions wire format.

Outgoing: messages with images as base64 data URLs, and the answer schema as `response_format`
in the form the server understands (`json_schema`, `json_object`, or nothing). Incoming: the body
is untrusted, so it is parsed by hand and strictly: anything but one choice with string content
is a malformed response, reported as data rather than a crash deep inside a later stage.
"""

from __future__ import annotations

import base64
import json
import re
from dataclasses import dataclass
from typing import Any

from vilain_tamp.models.base import ChatMessage, ChatRequest, ImagePart, TextPart, Usage, one_line

_MAX_MODEL_NAME = 200
# A lone surrogate ("\ud800" in the body's JSON) is not text: it cannot be written as UTF-8 to the
# cache, the cassette or a record. It becomes U+FFFD here, at the border, like any undecodable byte.
_LONE_SURROGATE = re.compile("[\ud800-\udfff]")


def _text(value: str) -> str:
    return _LONE_SURROGATE.sub("\ufffd", value)


def schema_instruction(request: ChatRequest) -> str:
    """Said in the prompt when the server cannot be given the schema itself."""
    schema = json.dumps(request.json_schema, sort_keys=True, ensure_ascii=False)
    return f"Answer with a single JSON object, and nothing else, that satisfies this JSON Schema:\n{schema}"


def _content(message: ChatMessage) -> str | list[dict[str, Any]]:
    # One text part goes as a plain string: every server accepts that, not all accept lists.
    if len(message.parts) == 1 and isinstance(message.parts[0], TextPart):
        return message.parts[0].text
    content: list[dict[str, Any]] = []
    for part in message.parts:
        if isinstance(part, TextPart):
            content.append({"type": "text", "text": part.text})
        else:
            content.append({"type": "image_url", "image_url": _image_url(part)})
    return content


def _image_url(part: ImagePart) -> dict[str, Any]:
    encoded = base64.b64encode(part.data).decode("ascii")
    url: dict[str, Any] = {"url": f"data:{part.mime_type};base64,{encoded}"}
    if part.detail:
        url["detail"] = part.detail
    return url


def wire_messages(request: ChatRequest, mode: str, schema_in_prompt: bool) -> list[dict[str, Any]]:
    """Messages for the API; the schema goes into the system prompt when `mode` cannot carry it."""
    messages = [{"role": m.role, "content": _content(m)} for m in request.messages]
    if request.json_schema is not None and mode != "json_schema" and schema_in_prompt:
        instruction = schema_instruction(request)
        first = messages[0]
        if first["role"] == "system" and isinstance(first["content"], str):
            first["content"] = f"{first['content']}\n\n{instruction}"
        else:
            # Several chat templates only allow a system message in front, so it goes there.
            messages.insert(0, {"role": "system", "content": instruction})
    return messages


def response_format(request: ChatRequest, mode: str, strict: bool) -> dict[str, Any] | None:
    """The `response_format` parameter for `mode`, or None to send none."""
    if request.json_schema is None or mode == "none":
        return None
    if mode == "json_object":
        return {"type": "json_object"}
    return {
        "type": "json_schema",
        "json_schema": {"name": request.schema_name, "schema": request.json_schema, "strict": strict},
    }


class MalformedResponse(ValueError):
    """The body is not a usable chat completion; the message says what is wrong."""


class RefusedResponse(ValueError):
    """The model declined (an OpenAI `refusal`)."""


@dataclass(frozen=True)
class ParsedCompletion:
    text: str
    model: str
    usage: Usage
    finish_reason: str | None


def parse_completion(body: str, requested_model: str) -> ParsedCompletion:
    """Strictly read a chat-completions body; raises MalformedResponse or RefusedResponse."""
    try:
        data = json.loads(body)
    except ValueError:
        raise MalformedResponse(f"body is not JSON (starts with {one_line(body, 60)!r})") from None
    if not isinstance(data, dict):
        raise MalformedResponse("body is not a JSON object")
    if "error" in data and data["error"]:
        error = data["error"]
        detail = error.get("message") if isinstance(error, dict) else error
        raise MalformedResponse(f"server returned an error with status 200: {one_line(str(detail), 160)}")
    choices = data.get("choices")
    if not isinstance(choices, list) or not choices:
        raise MalformedResponse("no choices in the response")
    choice = choices[0]
    if not isinstance(choice, dict) or not isinstance(choice.get("message"), dict):
        raise MalformedResponse("the first choice has no message")
    message = choice["message"]
    content = message.get("content")
    if content is None and isinstance(message.get("refusal"), str):
        raise RefusedResponse(one_line(message["refusal"], 200))
    if isinstance(content, list):
        # Some servers return content as a list of text parts.
        texts = [p.get("text") for p in content if isinstance(p, dict) and p.get("type") == "text"]
        strings = [t for t in texts if isinstance(t, str)]
        if texts and len(strings) == len(texts):
            content = "".join(strings)
    if not isinstance(content, str):
        raise MalformedResponse("the message has no text content")
    finish = choice.get("finish_reason")
    model = data.get("model")
    return ParsedCompletion(
        text=_text(content),
        model=_text(model[:_MAX_MODEL_NAME]) if isinstance(model, str) and model else requested_model,
        usage=_usage(data.get("usage")),
        finish_reason=_text(finish[:40]) if isinstance(finish, str) else None,
    )


def _usage(raw: Any) -> Usage:
    if not isinstance(raw, dict):
        return Usage()

    def count(name: str) -> int:
        value = raw.get(name)
        return value if isinstance(value, int) and not isinstance(value, bool) and value >= 0 else 0

    return Usage(prompt_tokens=count("prompt_tokens"), completion_tokens=count("completion_tokens"))
