"""The HTTP transport under the openai client: one deadline for the whole request, no thread involved.

The client's own time-outs (httpx) apply to each socket operation, so a server that sends one byte
every few seconds, or the status line slowly, keeps a request alive forever. This transport speaks
HTTP/1.1 with `http.client` over a socket whose every send and receive is given only the time left
until the request's deadline (connect, TLS handshake, proxy tunnel, request, status line, headers
and the whole body), and raises the client's own time-out errors when it passes, so the openai
client reports them as usual. Bodies are read completely, up to `MAX_RESPONSE_BYTES`.

The deadline is set by the caller around a call (`with transport.deadline(seconds):`), so a
redirect cannot restart the clock; without one, the request's own time-out is used as its
deadline. One connection per request (`Connection: close`); plain `http://` proxies from
HTTP(S)_PROXY / NO_PROXY are honoured (a tunnel for https), loopback hosts never use a proxy.
"""

from __future__ import annotations

import base64
import contextlib
import http.client
import importlib
import io
import socket
import ssl
import sys
import threading
import time
import urllib.request
from typing import Any, Iterator
from urllib.parse import unquote, urlsplit

from vilain_tamp.models.redact import register_secret

MAX_RESPONSE_BYTES = 16 * 1024 * 1024  # an answer of this project is a few kilobytes
_CHUNK = 64 * 1024
_LOOPBACK = ("localhost", "127.0.0.1", "::1")


class ResponseTooLarge(Exception):
    """The response body exceeds MAX_RESPONSE_BYTES (not retried: it would come back as large)."""


def httpx_module() -> Any:
    """The httpx package the installed openai client is built on (httpx2 or httpx)."""
    import openai

    for cls in getattr(openai, "DefaultHttpxClient", object).__mro__:
        root = cls.__module__.split(".")[0]
        if cls.__name__ == "Client" and root in ("httpx2", "httpx"):
            return sys.modules[root]
    try:
        return importlib.import_module("httpx2")
    except ImportError:  # pragma: no cover - older openai releases
        return importlib.import_module("httpx")


class _Expired(TimeoutError):
    """The request's deadline has passed."""


class _DeadlineSocket:
    """A socket whose every operation gets only the time left until the deadline."""

    def __init__(self, sock: socket.socket, deadline: float) -> None:
        self.sock = sock
        self.deadline = deadline

    def left(self) -> float:
        remaining = self.deadline - time.monotonic()
        if remaining <= 0:
            raise _Expired("the request's deadline has passed")
        return remaining

    def sendall(self, data: Any) -> None:
        view = memoryview(data if isinstance(data, (bytes, bytearray)) else bytes(data)).cast("B")
        while view:
            self.sock.settimeout(self.left())
            sent = self.sock.send(view[:_CHUNK])
            view = view[sent:]

    def recv_into(self, buffer: Any) -> int:
        self.sock.settimeout(self.left())
        return self.sock.recv_into(buffer)

    def makefile(self, mode: str = "rb", *args: Any, **kwargs: Any) -> io.BufferedReader:
        if "r" not in mode or "w" in mode:
            raise ValueError("only reading is supported")
        return io.BufferedReader(_Reader(self), buffer_size=_CHUNK)

    def close(self) -> None:
        """http.client closes the connection as soon as the response is begun (Connection: close)
        and reads on through the file; the transport closes the socket itself when done."""

    def really_close(self) -> None:
        self.sock.close()


class _Reader(io.RawIOBase):
    def __init__(self, sock: _DeadlineSocket) -> None:
        self._sock = sock

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        return self._sock.recv_into(buffer)


def _proxy_for(scheme: str, host: str) -> str | None:
    if host.lower().strip("[]") in _LOOPBACK or host.lower().endswith(".localhost"):
        return None
    proxies = urllib.request.getproxies_environment()
    if urllib.request.proxy_bypass_environment(host, proxies):  # type: ignore[attr-defined]  # undocumented, so not in typeshed
        return None
    return proxies.get(scheme) or proxies.get("all")


def _proxy_parts(url: str) -> tuple[str, int, str | None]:
    """Host, port and the Proxy-Authorization value of an http:// proxy URL."""
    parts = urlsplit(url if "://" in url else f"http://{url}")
    if parts.scheme != "http" or not parts.hostname:
        raise OSError(f"only http:// proxies are supported, got a {parts.scheme or 'schemeless'} proxy")
    auth = None
    if parts.username is not None:
        password = unquote(parts.password or "")
        register_secret(password)
        token = base64.b64encode(f"{unquote(parts.username)}:{password}".encode()).decode("ascii")
        register_secret(token)
        auth = f"Basic {token}"
    return parts.hostname, parts.port or 80, auth


def make_transport() -> Any:
    """A `DeadlineTransport` for the httpx flavour the openai client uses."""
    return _transport_class()()


_CLASS: Any = None


def _transport_class() -> Any:
    global _CLASS
    if _CLASS is not None:
        return _CLASS
    httpx = httpx_module()
    base: Any = httpx.BaseTransport  # (a name: the flavour is known at run time only)

    class DeadlineTransport(base):
        """See the module docstring."""

        def __init__(self) -> None:
            self._local = threading.local()
            self._ssl: ssl.SSLContext | None = None

        @contextlib.contextmanager
        def deadline(self, seconds: float) -> Iterator[None]:
            """Every request made inside (redirects included) ends within `seconds` from now."""
            previous = getattr(self._local, "deadline", None)
            self._local.deadline = time.monotonic() + max(0.0, seconds)
            try:
                yield
            finally:
                self._local.deadline = previous

        def _context(self) -> ssl.SSLContext:
            if self._ssl is None:
                make = getattr(httpx, "create_ssl_context", None)
                self._ssl = make() if make is not None else ssl.create_default_context()
            return self._ssl

        def _deadline_of(self, request: Any) -> float:
            chosen = getattr(self._local, "deadline", None)
            if chosen is not None:
                return chosen
            timeouts = request.extensions.get("timeout") or {}
            values = [v for v in timeouts.values() if isinstance(v, (int, float))]
            return time.monotonic() + (max(values) if values else 600.0)

        def handle_request(self, request: Any) -> Any:
            deadline = self._deadline_of(request)
            url = request.url
            scheme, host = url.scheme, url.host
            port = url.port or (443 if scheme == "https" else 80)
            target = url.raw_path.decode("ascii")
            skip = {b"connection", b"accept-encoding", b"proxy-authorization"}
            headers = [(k.decode("latin-1"), v.decode("latin-1")) for k, v in request.headers.raw if k.lower() not in skip]
            headers += [("Accept-Encoding", "identity"), ("Connection", "close")]
            body = request.read()
            phase = "connect"
            sock: _DeadlineSocket | None = None
            try:
                sock, target = self._open(scheme, host, port, target, url, headers, deadline)
                phase = "write"
                conn = http.client.HTTPConnection(host, port)
                conn.sock = sock
                conn.putrequest(request.method, target, skip_host=True, skip_accept_encoding=True)
                for name, value in headers:
                    conn.putheader(name, value)
                conn.endheaders(body or None)
                phase = "read"
                response = conn.getresponse()
                data = self._read_body(response)
                status, reason, response_headers = response.status, response.reason, response.getheaders()
            except TimeoutError as error:
                kind = {"connect": httpx.ConnectTimeout, "write": httpx.WriteTimeout}.get(phase, httpx.ReadTimeout)
                raise kind(f"no complete answer before the deadline ({phase})", request=request) from error
            except http.client.RemoteDisconnected as error:
                raise httpx.RemoteProtocolError("the server closed the connection without answering",
                                                request=request) from error
            except http.client.IncompleteRead as error:
                raise httpx.RemoteProtocolError("the server closed the connection in the middle of its answer",
                                                request=request) from error
            except http.client.HTTPException as error:
                raise httpx.RemoteProtocolError(f"the server's answer is not HTTP ({type(error).__name__})",
                                                request=request) from error
            except (OSError, ssl.SSLError) as error:
                kind = {"connect": httpx.ConnectError, "write": httpx.WriteError}.get(phase, httpx.ReadError)
                raise kind(str(error) or type(error).__name__, request=request) from error
            finally:
                if sock is not None:
                    sock.really_close()
            return httpx.Response(
                status,
                headers=response_headers,
                content=data,
                request=request,
                extensions={"http_version": b"HTTP/1.1", "reason_phrase": (reason or "").encode("latin-1", "replace")},
            )

        def _open(self, scheme: str, host: str, port: int, target: str, url: Any, headers: list[tuple[str, str]],
                  deadline: float) -> tuple[_DeadlineSocket, str]:
            proxy = _proxy_for(scheme, host)
            where = (host, port)
            auth = None
            if proxy:
                proxy_host, proxy_port, auth = _proxy_parts(proxy)
                where = (proxy_host, proxy_port)
            left = deadline - time.monotonic()
            if left <= 0:
                raise _Expired("the request's deadline has passed")
            sock = _DeadlineSocket(socket.create_connection(where, timeout=left), deadline)
            try:
                if proxy and scheme == "http":
                    if auth:
                        headers.append(("Proxy-Authorization", auth))
                    return sock, str(url.copy_with(fragment=None))
                if proxy:
                    self._tunnel(sock, host, port, auth)
                if scheme == "https":
                    sock.sock.settimeout(sock.left())
                    sock.sock = self._context().wrap_socket(sock.sock, server_hostname=host)
            except BaseException:
                sock.really_close()
                raise
            return sock, target

        @staticmethod
        def _tunnel(sock: _DeadlineSocket, host: str, port: int, auth: str | None) -> None:
            lines = [f"CONNECT {host}:{port} HTTP/1.1", f"Host: {host}:{port}"]
            if auth:
                lines.append(f"Proxy-Authorization: {auth}")
            sock.sendall(("\r\n".join(lines) + "\r\n\r\n").encode("latin-1"))
            reply = http.client.HTTPResponse(sock, method="CONNECT")  # type: ignore[arg-type]  # it only calls makefile()
            reply.begin()
            if reply.status != 200:
                raise OSError(f"the proxy refused to open a tunnel to {host}:{port} (HTTP {reply.status})")

        @staticmethod
        def _read_body(response: http.client.HTTPResponse) -> bytes:
            chunks: list[bytes] = []
            total = 0
            while True:
                chunk = response.read(_CHUNK)
                if not chunk:
                    return b"".join(chunks)
                total += len(chunk)
                if total > MAX_RESPONSE_BYTES:
                    raise ResponseTooLarge(f"the response body is larger than {MAX_RESPONSE_BYTES // (1024 * 1024)} MB")
                chunks.append(chunk)

    _CLASS = DeadlineTransport
    return _CLASS
