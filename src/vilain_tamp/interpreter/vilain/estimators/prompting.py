"""Prompt templates from `interpreter/prompts/*.txt`, and the domain knowledge rendered as text.

Templates use `{name}` placeholders. Filling is one pass over the template that replaces only
the placeholders the template declares, so text inserted into it (an instruction, a model's
answer, feedback) is never read as a template or a format string. A template that names a key
the caller does not give, or a caller giving a key the template lacks, is a bug and fails loudly.
The descriptions of predicates and actions stand in for in-context examples (paper, IV-A); every
estimator is given both. A template's version is the hash of its text (`template_hash`): each model
call records the name and hash of every template its messages were made from, so two runs can be
told apart by their prompts without storing the prompts.
"""

from __future__ import annotations

import hashlib
import re
from functools import lru_cache
from importlib import resources
from typing import Iterable, Mapping, Sequence

from vilain_tamp.symbolic.domain import ROOT_TYPE, Domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge

_PLACEHOLDER = re.compile(r"\{([a-z][a-z0-9_]*)\}")


@lru_cache(maxsize=None)
def load_template(name: str) -> str:
    """The text of `prompts/<name>.txt` (shipped as package data)."""
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise ValueError(f"bad prompt name {name!r}")
    return (resources.files("vilain_tamp.interpreter") / "prompts" / f"{name}.txt").read_text(encoding="utf-8")


@lru_cache(maxsize=None)
def template_hash(name: str) -> str:
    """The version of a template: the first 12 hex digits of the SHA-256 of its text."""
    return hashlib.sha256(load_template(name).encode("utf-8")).hexdigest()[:12]


def template_versions(names: Iterable[str]) -> dict[str, str]:
    """name -> hash for each template named (in order, once each), for a call record."""
    return {name: template_hash(name) for name in dict.fromkeys(names)}


def placeholders(template: str) -> set[str]:
    return set(_PLACEHOLDER.findall(template))


def fill(template: str, values: Mapping[str, str]) -> str:
    """Replace each `{key}` by its value in a single pass; keys must match the template's exactly."""
    wanted = placeholders(template)
    if wanted != set(values):
        missing, extra = sorted(wanted - set(values)), sorted(set(values) - wanted)
        raise KeyError(f"prompt placeholders do not match: missing {missing}, unexpected {extra}")
    filled = _PLACEHOLDER.sub(lambda match: str(values[match.group(1)]), template)
    return re.sub(r"\n{3,}", "\n\n", filled).strip() + "\n"  # an empty block leaves no gap


def render(name: str, **values: str) -> str:
    return fill(load_template(name), values)


def _body(sentence: str) -> str:
    """`(At ?obj ?loc): the item ...` -> `the item ...` (the typed signature is shown instead)."""
    text = sentence.strip()
    if text.startswith("(") and "):" in text:
        return text.split("):", 1)[1].strip()
    return text


def describe_predicates(domain: Domain, knowledge: DomainKnowledge | None) -> str:
    lines = []
    for name in domain.predicates:
        sentence = (knowledge.predicates.get(name) if knowledge else None) or ""
        lines.append(f"- {domain.predicate_signature(name)}" + (f": {_body(sentence)}" if sentence else ""))
    return "\n".join(lines)


def describe_actions(domain: Domain, knowledge: DomainKnowledge | None) -> str:
    lines = []
    for name, schema in domain.actions.items():
        sentence = (knowledge.actions.get(name) if knowledge else None) or ""
        lines.append(f"- {schema.signature()}" + (f": {_body(sentence)}" if sentence else ""))
    return "\n".join(lines)


def actions_as_pddl(domain: Domain) -> str:
    """The domain's actions as its file defines them (`(:action ...)` forms, comments left out):
    how the authors' prompting shows them. Falls back to the signatures for a domain without text."""
    from vilain_tamp.symbolic.sexpr import SList, Symbol, read

    forms = read(domain.source).forms if domain.source else []
    define = next((f for f in forms if isinstance(f, SList) and f.head == "define"), None)
    actions = [item for item in (define.items if define else [])
               if isinstance(item, SList) and item.items and isinstance(item.items[0], Symbol)
               and item.items[0].lower == ":action"]
    if not actions:
        return describe_actions(domain, None)
    return "\n".join(_uncommented(domain.source[a.start:a.end]) for a in actions)


def _uncommented(text: str) -> str:
    lines = [re.sub(r";.*$", "", line).rstrip() for line in text.splitlines()]
    return "\n".join(line for line in lines if line.strip())


def describe_types(domain: Domain) -> str:
    """`food and tool are kinds of item.`: what may fill a parameter of which type."""
    children: dict[str, list[str]] = {}
    for name, parent in domain.types.items():
        if parent is not None and parent != ROOT_TYPE:
            children.setdefault(parent, []).append(name)
    if not children:
        return "Every object has one of the types " + ", ".join(t for t in domain.types if t != ROOT_TYPE) + "."
    sentences = []
    for parent, kinds in children.items():
        joined = kinds[0] if len(kinds) == 1 else ", ".join(kinds[:-1]) + " and " + kinds[-1]
        verb = "is a kind" if len(kinds) == 1 else "are kinds"
        sentences.append(f"{joined} {verb} of {parent}")
    return "Types: " + "; ".join(sentences) + "; an object of a kind may fill a parameter of its parent type."


def describe_objects(objects: Mapping[str, str], places: Mapping[str, str] | None = None) -> str:
    """The problem's objects, a line each, with the place in the image of those sharing a label."""
    places = places or {}
    return "\n".join(f"- {name} - {kind}" + (f" ({places[name]})" if name in places else "")
                     for name, kind in objects.items())


def numbered(items: Sequence[str]) -> str:
    return "\n".join(f"{number}. {item}" for number, item in enumerate(items, start=1))
