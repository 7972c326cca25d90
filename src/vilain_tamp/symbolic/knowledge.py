"""Domain knowledge D beyond the PDDL: sentences for predicates and actions, object characteristics.

ViLaIn-TAMP prompts its estimators with a short natural-language description of every predicate
and action instead of in-context examples, and with object characteristics ("bowl is a deep white
bowl") for detection. This module loads that knowledge and checks it against the domain, so a
prompt never describes a predicate the domain lacks.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import Domain


@dataclass(frozen=True)
class ObjectCharacteristic:
    """What an object of the domain is and looks like."""

    name: str
    type: str
    description: str
    category: str | None = None


@dataclass(frozen=True)
class DomainKnowledge:
    """Natural-language knowledge of one domain (keys in the domain's spelling)."""

    domain: str
    predicates: dict[str, str]
    actions: dict[str, str]
    objects: dict[str, ObjectCharacteristic]

    def problems_with(self, domain: Domain) -> list[str]:
        """Mismatches between this knowledge and a domain, as sentences (empty = consistent)."""
        found: list[str] = []
        if domain.name.lower() != self.domain.lower():
            found.append(f"knowledge is for domain '{self.domain}', not '{domain.name}'")
        for name in domain.predicates:
            if name not in self.predicates:
                found.append(f"predicate {name} has no description")
        for name in self.predicates:
            if name not in domain.predicates:
                found.append(f"description of unknown predicate {name}")
        for name in domain.actions:
            if name not in self.actions:
                found.append(f"action {name} has no description")
        for name in self.actions:
            if name not in domain.actions:
                found.append(f"description of unknown action {name}")
        for obj in self.objects.values():
            if domain.type_name(obj.type) != obj.type:
                found.append(f"object {obj.name} has type {obj.type}, which the domain does not declare")
        return found


def builtin_knowledge_path() -> Path:
    return Path(__file__).resolve().parent.parent / "data" / "cooking" / "knowledge.json"


def _text(value: Any, where: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise InputError("expected a non-empty string", where=where)
    return value


def _sentences(data: Any, where: str) -> dict[str, str]:
    if not isinstance(data, dict):
        raise InputError("expected an object mapping names to sentences", where=where)
    return {str(name): _text(sentence, f"{where}.{name}") for name, sentence in data.items()}


def load_knowledge(path: str | Path | None = None) -> DomainKnowledge:
    """Read a knowledge JSON file (None = the built-in cooking knowledge)."""
    file = Path(path) if path is not None else builtin_knowledge_path()
    try:
        data = json.loads(file.read_text(encoding="utf-8"))
    except OSError as error:
        raise InputError(f"cannot read knowledge file: {error.strerror or error}", where=str(file)) from None
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise InputError(f"not valid JSON: {error}", where=str(file)) from None
    if not isinstance(data, dict):
        raise InputError("expected a JSON object", where=str(file))
    objects: dict[str, ObjectCharacteristic] = {}
    raw_objects = data.get("objects", {})
    if not isinstance(raw_objects, dict):
        raise InputError("expected an object", where=f"{file}: objects")
    for name, entry in raw_objects.items():
        where = f"{file}: objects.{name}"
        if not isinstance(entry, dict):
            raise InputError("expected an object with type and description", where=where)
        category = entry.get("category")
        objects[str(name)] = ObjectCharacteristic(
            name=str(name),
            type=_text(entry.get("type"), f"{where}.type"),
            description=_text(entry.get("description"), f"{where}.description"),
            category=_text(category, f"{where}.category") if category is not None else None,
        )
    return DomainKnowledge(
        domain=_text(data.get("domain"), f"{file}: domain"),
        predicates=_sentences(data.get("predicates", {}), f"{file}: predicates"),
        actions=_sentences(data.get("actions", {}), f"{file}: actions"),
        objects=objects,
    )
