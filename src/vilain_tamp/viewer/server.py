"""The live viewer's server: viser on one address (loopback unless told otherwise), playback, stop.

viser serves its web client and a websocket on one port; the viewer binds it to 127.0.0.1 by
default, so only this machine can connect. Another address is the caller's explicit choice
(`is_loopback` lets the CLI warn about it). viser's own banner and stop message are
swallowed, so the command's output is only what it says itself. `serve_until_interrupted` blocks
until Ctrl-C (or SIGTERM) and then stops the playback thread and the server, in that order.
"""

from __future__ import annotations

import contextlib
import io
import ipaddress
import logging
import signal
import threading
from typing import Any, Callable

import numpy as np

from vilain_tamp.viewer.controls import FPS, ViewerControls
from vilain_tamp.viewer.episode import ViewerEpisode
from vilain_tamp.viewer.scene import KitchenScene
from vilain_tamp.world.model.scenery import CAMERA_EYE, CAMERA_TARGET

__all__ = ["DEFAULT_PORT", "LOOPBACK", "EpisodeServer", "is_loopback"]

LOOPBACK = "127.0.0.1"
DEFAULT_PORT = 8080
#: the observation camera's view, panned sideways (m) so the kitchen is not under the panel on the right
CAMERA_PAN = 0.3


def is_loopback(host: str) -> bool:
    """True for addresses only this machine can reach (127.0.0.0/8, ::1, localhost)."""
    if host.strip().lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


class EpisodeServer:
    """One episode served in 3D: `start()`, then `stop()` (or `serve_until_interrupted()`)."""

    def __init__(self, episode: ViewerEpisode, host: str = LOOPBACK, port: int = DEFAULT_PORT,
                 playback_thread: bool = True) -> None:
        """`playback_thread=False` leaves ticking to the caller (`controls.tick()`, as the tests do)."""
        self.episode, self.host, self.requested_port = episode, host, port
        self.playback_thread = playback_thread
        self.server: Any = None
        self.controls: ViewerControls | None = None
        self._stop = threading.Event()
        self._player: threading.Thread | None = None

    @property
    def port(self) -> int:
        """The port bound (viser moves on to the next free one when the one asked for is taken)."""
        return int(self.server.get_port()) if self.server is not None else self.requested_port

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}"

    def start(self) -> "EpisodeServer":
        """Bind, send the scene and the panel, start playback's thread."""
        import viser

        # a probe or a browser leaving mid-handshake is not the user's concern: no tracebacks on the terminal
        logging.getLogger("websockets").setLevel(logging.CRITICAL)
        with contextlib.redirect_stdout(io.StringIO()):  # viser prints a banner of its own
            self.server = viser.ViserServer(host=self.host, port=self.requested_port, verbose=False,
                                            label=f"vilain-tamp: {self.episode.name}")
        camera = self.server.initial_camera
        pan = np.array((0.0, CAMERA_PAN, 0.0))
        camera.position, camera.look_at = np.array(CAMERA_EYE) + pan, np.array(CAMERA_TARGET) + pan
        camera.up = (0.0, 0.0, 1.0)
        scene = KitchenScene(self.server, self.episode.shapes, self.episode.timeline.poses(0))
        self.controls = ViewerControls(self.server, self.episode, scene)
        if self.playback_thread:
            self._player = threading.Thread(target=self._play, name="vilain-tamp-viewer-playback", daemon=True)
            self._player.start()
        return self

    def _play(self) -> None:
        while not self._stop.wait(1.0 / FPS):
            if self.controls is not None:
                self.controls.tick()

    def stop(self) -> None:
        """Stop playback, then the server (its threads and socket); safe to call twice."""
        self._stop.set()
        if self._player is not None:
            self._player.join(timeout=5.0)
            self._player = None
        if self.server is not None:
            with contextlib.redirect_stdout(io.StringIO()):  # viser prints "(viser) Server stopped"
                self.server.stop()
            self.server = None

    def serve_until_interrupted(self, on_ready: Callable[["EpisodeServer"], None] | None = None) -> None:
        """Start, call `on_ready`, and block until Ctrl-C or SIGTERM; then stop cleanly."""
        def interrupt(signum: int, frame: Any) -> None:
            raise KeyboardInterrupt

        # SIGINT too: a shell starts background jobs with it ignored, and Ctrl-C must always stop the viewer
        previous = {sig: signal.signal(sig, interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
        try:
            self.start()
            if on_ready is not None:
                on_ready(self)
            while not self._stop.wait(3600.0):
                pass
        except KeyboardInterrupt:
            pass
        finally:
            self.stop()
            for sig, handler in previous.items():
                signal.signal(sig, handler)
