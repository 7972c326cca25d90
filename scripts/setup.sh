#!/usr/bin/env bash
# Sets up .venv with exactly what requirements.lock pins (hashes checked), system libraries included.
# Idempotent: safe to run again; the Makefile calls it when pyproject.toml or the lock changes.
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
# Every distribution at the locked version, nothing resolved on the day (--no-deps: the lock is whole),
# then the package itself, built with the locked setuptools instead of the newest one.
.venv/bin/python -m pip install -q --require-hashes --no-deps -r requirements.lock
.venv/bin/python -m pip install -q --no-deps --no-build-isolation -e .
# What an earlier lock installed and this one no longer lists goes, so .venv is the lock and no more.
extraneous=$(.venv/bin/python scripts/lock_check.py --extraneous)
if [ -n "$extraneous" ]; then
  echo "removing what requirements.lock no longer lists: $(echo $extraneous)"
  .venv/bin/python -m pip uninstall -q -y $extraneous
fi
.venv/bin/python -m pip check >/dev/null
# Byte-compile our sources now: where PYTHONDONTWRITEBYTECODE is set (as on the CI machines) no
# run would write them, and every process would compile the package again (measured: a whole
# `vilain-tamp run` process 0.89 s without, 0.67 s with them).
.venv/bin/python -m compileall -q src
