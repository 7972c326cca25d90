"""The phrasing corpus: instructions composed from template families, each with its expected goal.

`Setting` (a scene as phrasing sees it), `Task` (what is wanted, as frames, and its goal),
`phrasings` (every composition, for the reader's tests) and `draw` (a few, for `dataset
generate`). It sits in the interpretation layer so that both the tests and the benchmark
generator above it can use it.
"""

from vilain_tamp.interpreter.rules.phrasing.compose import Phrasing, draw, phrasings
from vilain_tamp.interpreter.rules.phrasing.setting import Setting
from vilain_tamp.interpreter.rules.phrasing.tasks import Task

__all__ = ["Phrasing", "Setting", "Task", "draw", "phrasings"]
