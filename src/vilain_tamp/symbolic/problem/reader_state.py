"""What the strict problem reader knows while it reads, and how it records an issue.

The reader is one class assembled from a mixin per part of a problem (`reader`,
`objects`, `init_goal`, `facts`); this is their common base: the
declared objects and types so far, and the capped list of issues with their positions.
"""

from __future__ import annotations

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import names
from vilain_tamp.symbolic.domain_value import Domain
from vilain_tamp.symbolic.problem.syntax import MAX_ISSUES, MAX_SUGGESTION_CANDIDATES
from vilain_tamp.symbolic.sexpr import Node, Positions, SList, Symbol, source_of


def listing(values: list[str], limit: int = 20) -> str:
    """Names for a message, cut after `limit` with the total, so a long list stays one line."""
    shown = ", ".join(values[:limit])
    return shown + (f", ... ({len(values)} in all)" if len(values) > limit else "")


class ReaderState:
    """The state of one reading of one problem text against one domain, and its issues."""

    def __init__(self, text: str, domain: Domain) -> None:
        self.text = text
        self.domain = domain
        self.issues: list[Issue] = []
        self.truncated = False
        self.objects: dict[str, str] = {}
        self.declared: dict[str, tuple[str, Symbol | None]] = {  # key -> (canonical, where)
            names.key(constant): (constant, None) for constant in domain.constants
        }
        self.types: dict[str, str | None] = dict(domain.constants)  # canonical -> type or None
        self.predicate_keys = {names.key(name) for name in domain.predicates}
        self.typed = ":typing" in domain.requirements
        self.declared_names: list[str] = list(domain.constants)  # completed by _objects
        self._fitting: dict[str, list[str]] = {}  # parameter type -> objects of that type
        self.sections: dict[str, SList] = {}  # head -> section, as read (the cross-check thins them)

    def full(self) -> bool:
        """True once the issue list is capped: skip the (linear) search for suggestions then."""
        return len(self.issues) >= MAX_ISSUES

    def suggest(self, name: str, candidates: list[str]) -> str | None:
        """The closest candidate, unless the list is capped or absurdly long (keeps reading linear)."""
        if self.full() or len(candidates) > MAX_SUGGESTION_CANDIDATES:
            return None
        return names.closest(name, candidates)

    def issue(self, kind: str, message: str, node: Node | None, suggestion: str | None = None) -> None:
        """Record an issue at `node` (its line, column and text), or note that the list is capped."""
        if len(self.issues) >= MAX_ISSUES:
            self.truncated = True
            return
        if node is None:
            self.issues.append(Issue(kind, message, suggestion=suggestion))
            return
        text = node.text if isinstance(node, Symbol) else source_of(node, self.text)
        self.issues.append(Issue(kind, message, node.line, node.column, text, suggestion))

    def issue_at_end(self, kind: str, message: str, define: SList) -> None:
        """For what is missing: point at the ')' that closes the problem."""
        line, column = Positions(self.text).at(max(define.end - 1, 0))
        self.issues.append(Issue(kind, message, line, column, ")"))
