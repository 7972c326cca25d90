"""A second opinion on problem text from unified-planning's PDDL reader.

Our reader gives positions and suggestions; unified-planning is an independent, widely used
implementation of PDDL's rules. Asking it after our reader accepted a problem catches anything
our reader lets through that other tools would reject, and reports it as an issue (with the
position unified-planning gives) instead of letting it surface later as a planner crash.

unified-planning 1.x looks objects up by scanning the problem's list of objects (every declared
object checks all earlier ones for its name, every fact argument scans again), which makes its
reader quadratic in the number of objects: 60,000 objects, well under the 1 MB size guard, took
minutes. The cross-check therefore parses into a `Problem` whose object lookups go through a
name index (same answers as the scan, the first declaration winning), so it runs in linear time.
"""

from __future__ import annotations

import re
import threading
from typing import Any

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.issues import shorten

_POSITION = re.compile(r"line:?\s*(\d+),?\s*col:?\s*(\d+)", re.IGNORECASE)
_SWAP = threading.Lock()  # the reader module's `up` is overlaid for one parse at a time
_INDEXED: dict[type, type] = {}


def _indexed_problem_class(base: type) -> type:
    """`base` (unified-planning's Problem) with object lookups through a dict instead of a scan."""
    cached = _INDEXED.get(base)
    if cached is not None:
        return cached
    from unified_planning.exceptions import UPValueError

    class IndexedProblem(base):  # type: ignore[misc]  # a base known at run time only (unified-planning's Problem)
        _index_names: dict[str, Any]
        _index_size: int

        def _object_index(self) -> dict[str, Any]:
            objects = self._objects
            index = self.__dict__.get("_index_names")
            if index is None or self._index_size > len(objects):
                index, self._index_size = {}, 0
                self._index_names = index
            for obj in objects[self._index_size:]:  # objects are only ever appended while parsing
                index.setdefault(obj.name, obj)
            self._index_size = len(objects)
            return index

        def has_object(self, name: str) -> bool:
            return name in self._object_index()

        def object(self, name: str) -> Any:
            found = self._object_index().get(name)
            if found is None:
                raise UPValueError(f"Object of name: {name} is not defined!")
            return found

    IndexedProblem.__name__ = IndexedProblem.__qualname__ = base.__name__
    _INDEXED[base] = IndexedProblem
    return IndexedProblem


class _Overlay:
    """A module seen through a few replaced attributes (everything else is the module's own)."""

    def __init__(self, module: Any, **replaced: Any) -> None:
        self._module = module
        self.__dict__.update(replaced)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._module, name)


def _parse(reader: Any, domain_text: str, problem_text: str) -> None:
    """Parse with unified-planning, its reader building an `IndexedProblem`.

    The reader module names the problem class as `up.model.Problem` (its global `up`); for the
    parse that global is an overlay whose `model.Problem` is the indexed class. Nothing outside
    the reader module sees a change, so other users of unified-planning are not affected.
    """
    try:
        import unified_planning
        import unified_planning.io.pddl_reader as reader_module
    except Exception:  # noqa: BLE001 - a broken install: parse as it is and let that report itself
        reader.parse_problem_string(domain_text, problem_text)
        return
    same_layout = getattr(reader_module, "up", None) is unified_planning  # (a name, not a test: keeps the module's type)
    if not same_layout:  # another version's layout
        reader.parse_problem_string(domain_text, problem_text)
        return
    model = unified_planning.model
    overlay = _Overlay(unified_planning, model=_Overlay(model, Problem=_indexed_problem_class(model.Problem)))
    with _SWAP:
        reader_module.up = overlay
        try:
            reader.parse_problem_string(domain_text, problem_text)
        finally:
            reader_module.up = unified_planning


def cross_check(text: str, domain: Domain, source: str | None = None) -> list[Issue]:
    """Parse domain + problem with unified-planning; an empty list means it agreed.

    `source` is the text the positions refer to when `text` is it with parts blanked (same lines
    and columns): the offending line is quoted from it.
    """
    try:
        from unified_planning.io import PDDLReader
    except Exception as error:  # unified-planning missing or broken: say so, do not pretend
        return [
            Issue(
                kinds.INTERNAL_ERROR,
                f"cannot cross-check with unified-planning: {type(error).__name__}: {error}",
            )
        ]
    try:
        _parse(PDDLReader(), domain.source, text)
    except Exception as error:  # any rejection by unified-planning is a finding about the text
        message = f"{type(error).__name__}: " + " ".join(str(error).split())
        line = column = None
        match = _POSITION.search(message) or _POSITION.search(repr(error))
        if match:
            line, column = int(match.group(1)), int(match.group(2))
        offending = None
        if line is not None:
            lines = (text if source is None else source).splitlines()
            if 0 < line <= len(lines):
                offending = shorten(lines[line - 1].strip(), 80) or None
        return [
            Issue(
                kinds.REJECTED_BY_UNIFIED_PLANNING,
                f"unified-planning's PDDL reader rejects the problem: {shorten(message, 300)}",
                line,
                column,
                offending,
            )
        ]
    return []
