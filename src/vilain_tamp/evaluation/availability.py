"""Which of the requested methods can run, decided before the sweep starts.

A sweep of hundreds of episodes should not discover on episode one that the baseline needs a
model, or that no endpoint or key is configured: each method that cannot run is named with the
reason in one line, and the others still run.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.methods import MethodSettings


@dataclass(frozen=True)
class Refusal:
    """A method the sweep leaves out, and why."""

    method: str
    interpreter: str
    reason: str

    def line(self) -> str:
        return f"cannot run {self.method} with --interpreter {self.interpreter}: {self.reason}"


def refusal_reason(settings: MethodSettings) -> str | None:
    """None when the settings can run; otherwise the one-line reason."""
    try:
        settings.check()
        if settings.needs_model():
            _check_model(settings)
    except InputError as error:
        return str(error)
    return None


def _check_model(settings: MethodSettings) -> None:
    if settings.replay:
        if not Path(settings.replay).is_file():
            raise InputError(f"--replay: no cassette at {settings.replay}")
        return
    from vilain_tamp.models.config import resolve_model_settings

    resolved = resolve_model_settings(settings.model_flags, detector_flags=settings.detector_flags,
                                      config_file=settings.config_file)
    resolved.model.read_api_key()  # ModelError (an InputError) naming the missing variable
    resolved.detector.read_api_key()


def split_runnable(candidates: list[MethodSettings]) -> tuple[list[MethodSettings], list[Refusal]]:
    """The settings that can run, and a refusal for each one that cannot."""
    runnable: list[MethodSettings] = []
    refused: list[Refusal] = []
    for settings in candidates:
        reason = refusal_reason(settings)
        if reason is None:
            runnable.append(settings)
        else:
            refused.append(Refusal(settings.method, settings.interpreter, reason))
    return runnable, refused
