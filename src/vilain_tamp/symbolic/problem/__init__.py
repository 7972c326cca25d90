"""PDDL problems: the value (`value`), reading text strictly (`reader`, `reader_state`, `syntax`,
`objects`, `init_goal`, `facts`), writing it (`writer`), and `parse_problem` (`parse`), which reads
and validates in one call and never raises. The names below are the package's public face,
imported on first use: `parse` reads through `symbolic.validate`, which reads with `reader`, so
an eager face would tie the package into a cycle.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".parse" for name in ("ParsedProblem", "parse_problem")},
    **{name: ".value" for name in ("Problem",)},
    **{name: ".writer" for name in ("write_problem",)},
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
