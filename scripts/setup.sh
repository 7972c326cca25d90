#!/usr/bin/env bash
# Sets up .venv with everything vilain-tamp needs, system libraries included.
# Idempotent: safe to run again; the Makefile calls it when pyproject.toml changes.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
if ! "$PYTHON" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else 1)'; then
  echo "error: vilain-tamp needs Python 3.11 or newer; $PYTHON is $("$PYTHON" --version 2>&1)" >&2
  exit 1
fi

# Offscreen rendering needs an EGL (or OSMesa) library from the system (MuJoCo links it at run time).
if ! ldconfig -p 2>/dev/null | grep -qE 'libEGL\.so\.1|libOSMesa\.so'; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "installing the EGL/Mesa libraries for offscreen rendering (apt-get)"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0 >/dev/null
  else
    echo "warning: no EGL or OSMesa library found; rendering will fail until you install libegl1 and libgl1-mesa-dri (Debian/Ubuntu) or libosmesa6" >&2
  fi
fi

[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[test]'
# Byte-compile our sources now: where PYTHONDONTWRITEBYTECODE is set (as on the CI machines) no
# run would write them, and every process would compile the package again (measured: a whole
# `vilain-tamp run` process 0.89 s without, 0.67 s with them).
.venv/bin/python -m compileall -q src
