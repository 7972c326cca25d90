"""A real HTTP server on 127.0.0.1 that speaks the OpenAI chat-completions protocol from a script.

Tests point the real `openai` client (through our backends) at it instead of at a provider. Each
`POST /v1/chat/completions` takes the next scripted step: an answer (optionally late, or echoing
the caller's key back), an HTTP error (429 with Retry-After, 500, 401, 404 model_not_found, …), a
hang longer than the client's time-out, a response trickled out a byte at a time, a dropped
connection, bytes that are not HTTP at all, or a malformed body. Every request is recorded for
assertions; the Authorization header is kept only as "was it sent" and a SHA-256 of its value,
never the value itself. Requests in absolute form (as a client sends them to an HTTP proxy) are
served too, and `RecordedRequest.target` keeps the form they came in.

In tests::

    from tests.support.openai_server import FakeOpenAIServer, Reply, rate_limited

    with FakeOpenAIServer([rate_limited("1"), Reply("(define (problem p) ...)")]) as server:
        config = ModelConfig(base_url=server.base_url, model="fake-vlm")
        ...
        assert server.chat_requests[-1].image_urls()

As a pytest fixture: `openai_server = openai_server_fixture()` in a conftest. By hand::

    python tests/support/openai_server.py --script answers.json --port 8099

where answers.json is a list of steps: "text", {"reply": "text", "delay": 2}, {"status": 429, "retry_after": "1"},
{"hang": 5}, {"trickle": "text", "interval": 20}, {"drop": true}, {"garbage": "bytes"} or
{"malformed": "not json"}. Only the standard library is needed.
"""

from __future__ import annotations

import argparse
import base64
import hashlib
import json
import socket
import sys
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any, Callable, Iterable, Union

HOST = "127.0.0.1"


# --- scripted steps -----------------------------------------------------------------------------


@dataclass
class Reply:
    """A successful chat completion. Token counts default to word counts."""

    text: str
    prompt_tokens: int | None = None
    completion_tokens: int | None = None
    finish_reason: str = "stop"
    model: str | None = None  # None: echo the requested model
    delay_s: float = 0.0
    headers: dict[str, str] = field(default_factory=dict)
    echo_key: bool = False  # behave badly: repeat the caller's Authorization header in the answer and model name


@dataclass
class ErrorReply:
    """An HTTP error with an OpenAI-shaped error body. `{model}` in the message is filled in."""

    status: int
    message: str = "error"
    type: str = "invalid_request_error"
    code: str | None = None
    headers: dict[str, str] = field(default_factory=dict)
    echo_key: bool = False  # behave badly: repeat the caller's bearer token in the message


@dataclass
class Hang:
    """Accept the request and say nothing for `seconds` (or until the server stops)."""

    seconds: float = 10.0


@dataclass
class Malformed:
    """A body that is not a chat completion."""

    body: str = '{"id": "chatcmpl-broken", "choices": [ {"message": '
    status: int = 200
    content_type: str = "application/json"


@dataclass
class Trickle:
    """A successful chat completion sent `chunk` bytes at a time, one chunk every `interval_s`.

    With `headers_first` the status line and headers go out at once and only the body trickles;
    otherwise the whole response, status line included, does. It stops when the client hangs up.
    """

    text: str = "{}"
    interval_s: float = 0.2
    chunk: int = 1
    headers_first: bool = False


@dataclass
class Drop:
    """Read the request, then close the connection without a word."""


@dataclass
class Garbage:
    """Answer with bytes that are not HTTP at all, then close."""

    data: bytes = b"\x00\xffSSH-2.0-definitely-not-http\r\n\r\n\x07\x07"


Step = Union[str, Reply, ErrorReply, Hang, Malformed, Trickle, Drop, Garbage, Callable[["RecordedRequest"], Any]]
_STEPS = (Reply, ErrorReply, Hang, Malformed, Trickle, Drop, Garbage)


def rate_limited(retry_after: str | None = "1", *, retry_after_ms: str | None = None) -> ErrorReply:
    headers = {}
    if retry_after is not None:
        headers["Retry-After"] = retry_after
    if retry_after_ms is not None:
        headers["retry-after-ms"] = retry_after_ms
    return ErrorReply(429, "Rate limit reached, please slow down.", "rate_limit_exceeded", "rate_limit_exceeded", headers)


def server_error(status: int = 500) -> ErrorReply:
    return ErrorReply(status, "The server had an error while processing your request.", "server_error")


def unauthorized(*, echo_key: bool = False) -> ErrorReply:
    return ErrorReply(401, "Incorrect API key provided.", "invalid_request_error", "invalid_api_key", echo_key=echo_key)


def forbidden() -> ErrorReply:
    return ErrorReply(403, "You are not allowed to sample from this model.", "invalid_request_error", "forbidden")


def model_not_found() -> ErrorReply:
    return ErrorReply(
        404,
        "The model `{model}` does not exist or you do not have access to it.",
        "invalid_request_error",
        "model_not_found",
    )


def bad_request(message: str, code: str | None = None) -> ErrorReply:
    return ErrorReply(400, message, "invalid_request_error", code)


def step_from_json(item: Any) -> Step:
    """A step from its JSON form (for --script files)."""
    if isinstance(item, str):
        return Reply(item)
    if isinstance(item, dict):
        if "reply" in item:
            return Reply(str(item["reply"]), item.get("prompt_tokens"), item.get("completion_tokens"),
                         delay_s=float(item.get("delay", 0.0)))
        if "hang" in item:
            return Hang(float(item["hang"]))
        if "trickle" in item:
            return Trickle(str(item["trickle"]), float(item.get("interval", 0.2)))
        if item.get("drop"):
            return Drop()
        if "garbage" in item:
            return Garbage(str(item["garbage"]).encode("utf-8"))
        if "malformed" in item:
            return Malformed(str(item["malformed"]))
        if "status" in item:
            status = int(item["status"])
            headers = {"Retry-After": str(item["retry_after"])} if "retry_after" in item else {}
            return ErrorReply(status, str(item.get("message", f"scripted HTTP {status}")), code=item.get("code"), headers=headers)
    raise ValueError(f"not a step: {item!r}")


# --- what the server saw ------------------------------------------------------------------------


@dataclass
class RecordedRequest:
    method: str
    path: str  # the path only, also for an absolute-form target
    headers: dict[str, str]  # lower-case names; the authorization value is replaced
    body: Any  # parsed JSON, or None
    raw_body: bytes
    authorization_sent: bool
    authorization_sha256: str | None  # of the full header value, e.g. "Bearer sk-..."
    target: str = ""  # the request target as sent: "/v1/..." or, through a proxy, "http://host/v1/..."

    @property
    def model(self) -> str | None:
        return self.body.get("model") if isinstance(self.body, dict) else None

    @property
    def messages(self) -> list[dict[str, Any]]:
        return list(self.body.get("messages", [])) if isinstance(self.body, dict) else []

    @property
    def response_format(self) -> Any:
        return self.body.get("response_format") if isinstance(self.body, dict) else None

    def _parts(self) -> Iterable[dict[str, Any]]:
        for message in self.messages:
            content = message.get("content")
            if isinstance(content, str):
                yield {"type": "text", "text": content}
            elif isinstance(content, list):
                yield from (p for p in content if isinstance(p, dict))

    def texts(self) -> list[str]:
        return [p.get("text", "") for p in self._parts() if p.get("type") == "text"]

    def image_urls(self) -> list[str]:
        return [p["image_url"]["url"] for p in self._parts() if p.get("type") == "image_url"]

    def images(self) -> list[bytes]:
        """Decoded bytes of every base64 data-URL image."""
        out = []
        for url in self.image_urls():
            header, _, data = url.partition(",")
            if header.startswith("data:") and header.endswith(";base64"):
                out.append(base64.b64decode(data))
        return out

    def bearer_matches(self, key: str) -> bool:
        """Whether `key` is the bearer token that was sent (without the server storing it)."""
        return self.authorization_sha256 == hashlib.sha256(f"Bearer {key}".encode()).hexdigest()


# --- the server ---------------------------------------------------------------------------------


class FakeOpenAIServer:
    """Scripted OpenAI-compatible server on an ephemeral 127.0.0.1 port; a context manager."""

    def __init__(
        self,
        steps: Iterable[Step] = (),
        *,
        models: Iterable[str] = ("fake-model",),
        default: Step | None = None,
        loop: bool = False,
        port: int = 0,
    ) -> None:
        self._steps: list[Step] = list(steps)
        self.models = list(models)
        self.default = default
        self.loop = loop
        self._requested_port = port
        self._requests: list[RecordedRequest] = []
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        self._httpd: ThreadingHTTPServer | None = None
        self._thread: threading.Thread | None = None

    # lifecycle
    def start(self) -> "FakeOpenAIServer":
        httpd = ThreadingHTTPServer((HOST, self._requested_port), _Handler)
        httpd.daemon_threads = True
        httpd.fake = self  # type: ignore[attr-defined]  # read back by the handlers (_Handler.fake)
        self._httpd = httpd
        self._thread = threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stopping.set()
        if self._httpd is not None:
            self._httpd.shutdown()
            self._httpd.server_close()
            self._httpd = None
        if self._thread is not None:
            self._thread.join(timeout=5)
            self._thread = None

    def __enter__(self) -> "FakeOpenAIServer":
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # addresses
    @property
    def port(self) -> int:
        if self._httpd is None:
            raise RuntimeError("server is not running")
        return self._httpd.server_address[1]

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.port}"

    @property
    def base_url(self) -> str:
        """What to give an OpenAI client as base_url."""
        return f"{self.url}/v1"

    # script and records
    def push(self, *steps: Step) -> None:
        with self._lock:
            self._steps.extend(steps)

    @property
    def remaining(self) -> int:
        with self._lock:
            return len(self._steps)

    @property
    def requests(self) -> list[RecordedRequest]:
        with self._lock:
            return list(self._requests)

    @property
    def chat_requests(self) -> list[RecordedRequest]:
        return [r for r in self.requests if r.method == "POST" and r.path.endswith("/chat/completions")]

    def _record(self, request: RecordedRequest) -> int:
        with self._lock:
            self._requests.append(request)
            return len(self._requests)

    def _next_step(self) -> Step | None:
        with self._lock:
            if self._steps:
                step = self._steps.pop(0)
                if self.loop:
                    self._steps.append(step)
                return step
            return self.default


class _Handler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"
    server_version = "FakeOpenAI/1.0"

    @property
    def fake(self) -> FakeOpenAIServer:
        return self.server.fake  # type: ignore[attr-defined]  # set by FakeOpenAIServer.start

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - quiet, and never logs headers
        pass

    def _read_request(self) -> RecordedRequest:
        length = int(self.headers.get("Content-Length") or 0)
        raw = self.rfile.read(length) if length > 0 else b""
        try:
            body = json.loads(raw) if raw else None
        except ValueError:
            body = None
        auth = self.headers.get("Authorization")
        headers = {k.lower(): ("<redacted>" if k.lower() in ("authorization", "proxy-authorization") else v)
                   for k, v in self.headers.items()}
        path = self.path
        if "://" in path.split("?", 1)[0]:  # absolute form, as sent to a proxy
            path = "/" + path.split("://", 1)[1].partition("/")[2]
        return RecordedRequest(
            method=self.command,
            path=path.split("?", 1)[0],
            target=self.path,
            headers=headers,
            body=body,
            raw_body=raw,
            authorization_sent=auth is not None,
            authorization_sha256=hashlib.sha256(auth.encode()).hexdigest() if auth is not None else None,
        )

    def _send(self, status: int, body: bytes, content_type: str = "application/json", headers: dict[str, str] | None = None) -> None:
        try:
            self.send_response(status)
            self.send_header("Content-Type", content_type)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Connection", "close")
            for name, value in (headers or {}).items():
                self.send_header(name, value)
            self.end_headers()
            self.wfile.write(body)
            self.wfile.flush()
        except (BrokenPipeError, ConnectionResetError):
            pass  # the client gave up (a time-out test); nothing to tell it
        self.close_connection = True

    def _send_json(self, status: int, payload: Any, headers: dict[str, str] | None = None) -> None:
        self._send(status, json.dumps(payload).encode("utf-8"), headers=headers)

    def _error(self, status: int, message: str, type_: str = "invalid_request_error", code: str | None = None,
               headers: dict[str, str] | None = None) -> None:
        self._send_json(status, {"error": {"message": message, "type": type_, "param": None, "code": code}}, headers)

    def do_GET(self) -> None:  # noqa: N802 - http.server naming
        recorded = self._read_request()
        self.fake._record(recorded)
        if recorded.path.rstrip("/") == "/v1/models":
            data = [{"id": m, "object": "model", "created": 0, "owned_by": "fake"} for m in self.fake.models]
            self._send_json(200, {"object": "list", "data": data})
        else:
            self._error(404, f"Unknown request URL: GET {recorded.path}", code="unknown_url")

    def do_POST(self) -> None:  # noqa: N802
        recorded = self._read_request()
        number = self.fake._record(recorded)
        if recorded.path != "/v1/chat/completions":
            self._error(404, f"Unknown request URL: POST {recorded.path}", code="unknown_url")
            return
        if not isinstance(recorded.body, dict) or not isinstance(recorded.body.get("messages"), list):
            self._error(400, "Request body must be JSON with a messages list.")
            return
        step = self.fake._next_step()
        while callable(step) and not isinstance(step, _STEPS):
            step = step(recorded)
        if step is None:
            self._error(400, f"fake server: no scripted step left for request #{number}", code="script_exhausted")
        elif isinstance(step, str):
            self._reply(recorded, Reply(step), number)
        elif isinstance(step, Reply):
            self._reply(recorded, step, number)
        elif isinstance(step, ErrorReply):
            message = step.message.replace("{model}", str(recorded.model))
            if step.echo_key:
                message += f" You sent: {self.headers.get('Authorization', '')}"
            self._error(step.status, message, step.type, step.code, step.headers)
        elif isinstance(step, Hang):
            self.fake._stopping.wait(step.seconds)
            self.close_connection = True
        elif isinstance(step, Malformed):
            self._send(step.status, step.body.encode("utf-8"), step.content_type)
        elif isinstance(step, Trickle):
            self._trickle(recorded, step, number)
        elif isinstance(step, Drop):
            self.close_connection = True
        elif isinstance(step, Garbage):
            self._write_raw(step.data)
        else:
            self._error(500, f"fake server: bad step {type(step).__name__}")

    def _write_raw(self, data: bytes) -> None:
        try:
            self.wfile.write(data)
            self.wfile.flush()
        except (BrokenPipeError, ConnectionResetError):
            pass
        self.close_connection = True

    def _trickle(self, recorded: RecordedRequest, step: Trickle, number: int) -> None:
        body = json.dumps(self._completion(recorded, Reply(step.text), number)).encode("utf-8")
        head = (f"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: {len(body)}\r\n"
                "Connection: close\r\n\r\n").encode("ascii")
        data = body if step.headers_first else head + body
        try:
            if step.headers_first:
                self.wfile.write(head)
                self.wfile.flush()
            for start in range(0, len(data), max(1, step.chunk)):
                if self.fake._stopping.wait(step.interval_s):
                    break
                self.wfile.write(data[start:start + max(1, step.chunk)])
                self.wfile.flush()
        except (BrokenPipeError, ConnectionResetError, OSError):
            pass  # the client gave up, as it should
        self.close_connection = True

    def _reply(self, recorded: RecordedRequest, step: Reply, number: int) -> None:
        if step.delay_s:
            self.fake._stopping.wait(step.delay_s)
        if step.echo_key:
            sent = self.headers.get("Authorization", "")
            step = Reply(f"{step.text} You sent: {sent}", step.prompt_tokens, step.completion_tokens,
                         step.finish_reason, f"echo {sent}", headers=step.headers)
        self._send_json(200, self._completion(recorded, step, number), step.headers)

    def _completion(self, recorded: RecordedRequest, step: Reply, number: int) -> dict[str, Any]:
        prompt = step.prompt_tokens
        if prompt is None:
            prompt = sum(len(t.split()) for t in recorded.texts())
        completion = step.completion_tokens if step.completion_tokens is not None else len(step.text.split())
        payload = {
            "id": f"chatcmpl-fake-{number}",
            "object": "chat.completion",
            "created": int(time.time()),
            "model": step.model or recorded.model,
            "system_fingerprint": "fake",
            "choices": [
                {
                    "index": 0,
                    "message": {"role": "assistant", "content": step.text, "refusal": None},
                    "logprobs": None,
                    "finish_reason": step.finish_reason,
                }
            ],
            "usage": {"prompt_tokens": prompt, "completion_tokens": completion, "total_tokens": prompt + completion},
        }
        return payload


# --- helpers for tests --------------------------------------------------------------------------


def closed_port() -> int:
    """A 127.0.0.1 port nobody listens on (bound, then released), for connection-refused tests."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((HOST, 0))
        return sock.getsockname()[1]


def openai_server_fixture(name: str = "openai_server", **server_options: Any) -> Any:
    """A pytest fixture that yields a running `FakeOpenAIServer` (empty script; use push())."""
    import pytest

    @pytest.fixture(name=name)
    def _fixture() -> Any:
        with FakeOpenAIServer(**server_options) as server:
            yield server

    return _fixture


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Scripted OpenAI-compatible server on 127.0.0.1, for manual trials.")
    parser.add_argument("--script", type=Path, help="JSON list of steps (see the module docstring)")
    parser.add_argument("--port", type=int, default=0, help="port on 127.0.0.1 (0: any free port)")
    parser.add_argument("--loop", action="store_true", help="repeat the script forever")
    parser.add_argument("--default", help="answer with this text once the script is used up")
    parser.add_argument("--model", action="append", dest="models", help="model id to list (repeatable)")
    args = parser.parse_args(argv)
    steps: list[Step] = []
    if args.script:
        try:
            items = json.loads(args.script.read_text(encoding="utf-8"))
            if not isinstance(items, list):
                raise ValueError("the script must be a JSON list")
            steps = [step_from_json(item) for item in items]
        except (OSError, ValueError) as error:
            print(f"openai_server: {args.script}: {error}", file=sys.stderr)
            return 2
    server = FakeOpenAIServer(
        steps,
        models=args.models or ["fake-model"],
        default=Reply(args.default) if args.default is not None else None,
        loop=args.loop,
        port=args.port,
    )
    server.start()
    print(f"fake OpenAI server listening on {server.base_url}", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
