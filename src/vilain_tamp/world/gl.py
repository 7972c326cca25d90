"""Pick an offscreen OpenGL backend for MuJoCo rendering on a machine without a display.

We create the GL context ourselves instead of going through `mujoco.Renderer`, because MuJoCo
chooses its backend once, at import time, from MUJOCO_GL; doing it here lets us try EGL first
(Mesa's EGL renders on the CPU through llvmpipe) and fall back to OSMesa, and turn "no GL at
all" into one clear message naming the Debian packages to install.
"""

from __future__ import annotations

import os
import sys
from typing import Any

__all__ = ["RenderingUnavailable", "GLContextHolder", "create_context", "backend_order", "INSTALL_HINT"]

INSTALL_HINT = (
    "no usable OpenGL library for offscreen rendering; install EGL with Mesa "
    "(Debian/Ubuntu: apt-get install libegl1 libgl1-mesa-dri) or OSMesa (apt-get install libosmesa6), "
    "or set MUJOCO_GL=egl|osmesa to pick one"
)


class RenderingUnavailable(RuntimeError):
    """No offscreen GL backend could be loaded; the message says which packages to install."""


def backend_order() -> list[str]:
    """Backends to try: MUJOCO_GL first if it names one we support, then EGL, then OSMesa."""
    wanted = os.environ.get("MUJOCO_GL", "").strip().lower()
    order = ["egl", "osmesa"]
    if wanted in order:
        order.remove(wanted)
        order.insert(0, wanted)
    return order


def _forget_pyopengl() -> None:
    """PyOpenGL binds its platform on first import; drop it so another backend can load it again."""
    for name in list(sys.modules):
        if name == "OpenGL" or name.startswith("OpenGL.") or name.startswith("mujoco.egl") or name.startswith("mujoco.osmesa"):
            del sys.modules[name]


def _load(backend: str, width: int, height: int) -> Any:
    if backend == "egl":
        platform = os.environ.get("PYOPENGL_PLATFORM")
        if platform and platform != "egl":
            _forget_pyopengl()
            os.environ["PYOPENGL_PLATFORM"] = "egl"
        from mujoco.egl import GLContext  # noqa: PLC0415 - chosen at run time on purpose
    else:
        platform = os.environ.get("PYOPENGL_PLATFORM")
        if platform != "osmesa":
            _forget_pyopengl()
            os.environ["PYOPENGL_PLATFORM"] = "osmesa"
        from mujoco.osmesa import GLContext  # noqa: PLC0415
    context = GLContext(width, height)
    context.make_current()
    return context


class GLContextHolder:
    """One offscreen GL context for this process (MuJoCo's render calls need a current context)."""

    def __init__(self, context: Any, backend: str) -> None:
        self.context = context
        self.backend = backend

    def make_current(self) -> None:
        self.context.make_current()


_HOLDER: GLContextHolder | None = None


def create_context(width: int = 1920, height: int = 1080) -> GLContextHolder:
    """The process-wide GL context, created on first use; RenderingUnavailable if none loads."""
    global _HOLDER
    if _HOLDER is not None:
        _HOLDER.make_current()
        return _HOLDER
    errors = []
    for backend in backend_order():
        try:
            context = _load(backend, width, height)
        except Exception as error:  # noqa: BLE001 - any failure means "try the next backend"
            errors.append(f"{backend}: {type(error).__name__}: {error}".splitlines()[0])
            continue
        _HOLDER = GLContextHolder(context, backend)
        return _HOLDER
    raise RenderingUnavailable(f"{INSTALL_HINT} (tried {'; '.join(errors)})")
