"""The sweep's progress bar: episodes done, success so far, time left (rich, on stderr).

On a terminal it redraws in place; elsewhere (logs, CI, tests) rich prints nothing live, so the
bar never clutters captured output.
"""

from __future__ import annotations

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn


class SweepProgress:
    """Counts finished episodes and successes, starting from those a resume found."""

    def __init__(self, total: int, done: int = 0, successes: int = 0, enabled: bool = True) -> None:
        self.total, self.done, self.successes = total, done, successes
        self.recorded = done
        console = Console(stderr=True)
        self._progress = Progress(
            TextColumn("[bold]eval"), BarColumn(), MofNCompleteColumn(), TextColumn("episodes"),
            TextColumn("success {task.fields[success]}"), TimeElapsedColumn(), TextColumn("elapsed,"),
            TimeRemainingColumn(), TextColumn("left"), console=console, disable=not enabled or not console.is_terminal,
        )
        self._task = self._progress.add_task("eval", total=total, completed=done, success=self._success())

    def _success(self) -> str:
        return f"{100 * self.successes / self.recorded:.0f}%" if self.recorded else "–"

    def advance(self, success: bool, recorded: bool = True) -> None:
        """One more episode finished; one that could not run is done but not in the success rate."""
        self.done += 1
        if recorded:
            self.recorded += 1
            self.successes += int(success)
        self._progress.update(self._task, advance=1, success=self._success())

    def __enter__(self) -> "SweepProgress":
        self._progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._progress.stop()
