"""One declaration per skill: everything the system knows about a PDDL action, in one record.

A `SkillSpec` is a `contract.SkillDeclaration` (the action's parameters, feedback phrase,
implicated argument pairs, grasp, cut, role and execution class: what the reviser, the feedback
and the executor read) plus what only the motion level uses: how the action's container is built
and what its arguments must agree with in the world. The tables the motion planner, the feedback,
the reviser and the executor used to keep apart are all read from these records
(`motion/skills.py` holds the registry).
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Iterable, Iterator, Mapping

from vilain_tamp.contract.failures import Phase
from vilain_tamp.contract.skills import ExecutionClass, Pairs, Role, SkillDeclaration

if TYPE_CHECKING:
    from vilain_tamp.motion.arguments import Mismatch
    from vilain_tamp.motion.containers import StepRef
    from vilain_tamp.motion.core import Stage
    from vilain_tamp.motion.world_view import MotionWorld
    from vilain_tamp.world.state import WorldState

__all__ = ["ArgumentCheck", "ContainerBuilder", "SkillRegistry", "SkillSpec", "UnknownSkill"]

#: Builds the stages of one plan step (after the argument check, which every action gets first).
ContainerBuilder = Callable[["StepRef", "MotionWorld"], "list[Stage]"]
#: The first argument the world contradicts, or None (see motion/arguments.py).
ArgumentCheck = Callable[["StepRef", "WorldState"], "Mismatch | None"]


class UnknownSkill(KeyError):
    """No skill is declared for an action name."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else "unknown skill"


@dataclass(frozen=True, init=False, kw_only=True)  # kw_only: its fields follow the declaration's defaults
class SkillSpec(SkillDeclaration):
    """Everything about one domain action, declared once: its `SkillDeclaration` (every index
    counts the step's arguments, the robot being 0; see contract/skills.py) and `build`, the
    stages of its container, `type_name`, the container's type in feedback (the action's name in
    CamelCase by default), and `check_arguments`, what the step's arguments must agree with in the
    world before any motion."""

    build: ContainerBuilder
    type_name: str
    check_arguments: ArgumentCheck | None

    def __init__(self, action: str, parameters: tuple[str, ...], build: ContainerBuilder, phrase: str,
                 execution: ExecutionClass = ExecutionClass.TRACKABLE, type_name: str = "", implicated: Pairs = (),
                 implicated_by_phase: Mapping[Phase, Pairs] | None = None, check_arguments: ArgumentCheck | None = None,
                 grasps: int | None = None, cuts: tuple[int, int] | None = None, cut_on: int | None = None,
                 role: Role | None = None, places_after_grasp: bool = False) -> None:
        super().__init__(action, parameters, phrase, execution, implicated, dict(implicated_by_phase or {}), grasps,
                         cuts, cut_on, role, places_after_grasp)
        object.__setattr__(self, "build", build)
        object.__setattr__(self, "type_name", type_name or "".join(part.title() for part in action.split("_")))
        object.__setattr__(self, "check_arguments", check_arguments)


class SkillRegistry:
    """The declared skills by action name. Registering one is how a user adds a skill.

    `loader`, if given, is called once, before the registry is first used, with the registry:
    it declares the skills that are there by default (the package's, the installed plugins').
    """

    def __init__(self, specs: Iterable[SkillSpec] = (), loader: Callable[["SkillRegistry"], None] | None = None) -> None:
        self._specs: dict[str, SkillSpec] = {}
        self._loader = loader
        for spec in specs:
            self.register(spec)

    def _load(self) -> None:
        loader, self._loader = self._loader, None
        if loader is not None:
            loader(self)

    def register(self, spec: SkillSpec, *, replace: bool = False) -> SkillSpec:
        """Add a skill; an action already declared is an error unless `replace`."""
        self._load()
        if not isinstance(spec, SkillSpec):
            raise TypeError(f"expected a SkillSpec, got {type(spec).__name__}")
        if spec.action in self._specs and not replace:
            raise ValueError(f"a skill for action {spec.action!r} is already registered (pass replace=True)")
        self._specs[spec.action] = spec
        return spec

    def unregister(self, action: str) -> None:
        """Forget the skill of `action` (nothing if there is none)."""
        self._load()
        self._specs.pop(action.lower(), None)

    @contextmanager
    def registered(self, *specs: SkillSpec) -> Iterator[None]:
        """Skills that are declared only inside a `with` block (for tests and experiments); the
        registry is as it was before the block afterwards."""
        self._load()
        before = dict(self._specs)
        try:
            for spec in specs:
                self.register(spec, replace=True)
            yield
        finally:
            self._specs = before

    def get(self, action: str) -> SkillSpec | None:
        """The skill of `action` (any case), or None."""
        self._load()
        return self._specs.get(action.lower())

    def __getitem__(self, action: str) -> SkillSpec:
        spec = self.get(action)
        if spec is None:
            raise UnknownSkill(f"no skill is declared for action {action!r} (declared: {', '.join(self.names())})")
        return spec

    def __contains__(self, action: object) -> bool:
        self._load()
        return isinstance(action, str) and action.lower() in self._specs

    def names(self) -> tuple[str, ...]:
        """The declared actions, in the order they were declared."""
        self._load()
        return tuple(self._specs)

    def specs(self) -> tuple[SkillSpec, ...]:
        """The declared skills, in the order they were declared."""
        self._load()
        return tuple(self._specs.values())
