"""The shape of the code base: cohesive modules, no import cycles, layers that import downward only.

DESIGN.md section 2 fixes the layers; these tests read every module under src/vilain_tamp with
`ast` (nothing is imported or executed) and check the rules that otherwise erode quietly:
modules that each hold one idea (no facade module that only re-exports others, no module of one
small function, and a file over LONG_FILE lines says in its docstring why it is one file), no
cycle among imports, and every import of one package from another allowed by `MAY_IMPORT` below.
A package's `__init__` is its public face and may re-export; any other module holds code.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src"
PACKAGE = "vilain_tamp"
#: A module this long holds several ideas unless its docstring says why it is one (LONG_REASON).
LONG_FILE = 600
#: The words that open the docstring's paragraph saying why a long file is one file.
LONG_REASON = "One file because"
#: A module whose only definition is one function this short belongs with its callers.
SMALL_FUNCTION = 25

#: Which package may import which (DESIGN.md section 2: dependencies point downward only).
#: Every module may also import the package root (`vilain_tamp`) and `vilain_tamp.errors`.
#: From the top: interface (cli, api) -> curation (what writes and labels benchmarks: it runs
#: the planner and the corrective loop) -> pipeline (evaluation over pipeline) -> interpretation
#: (interpreter over models) -> execution -> tamp -> motion -> world, and symbolic beside world:
#: the two foundations import neither each other nor anything above. Perception (what the camera
#: says about the scene: camera geometry, perceived and observed scenes) sits on the world, below
#: tamp, execution and the interpreter. The packaged benchmark (`benchmark`: data, and reading it)
#: sits just above the foundations and perception (a photo's fitted camera), below the algorithm.
_FOUNDATIONS = {"symbolic", "world"}
#: The shared records (failures, feedback, their kinds) sit below every layer that writes or reads
#: them, and import nothing.
_CONTRACT = {"contract"}
#: Fresh-process pools (sweeps, the problem generator): the standard library only.
_WORKERS = {"workers"}
#: The packaged data: problems, their scenes and ground truths, read from files.
_DATA = {"benchmark"}
_PERCEPTION = {"perception"}
_BELOW_INTERPRETATION = {"execution", "tamp", "motion"} | _PERCEPTION | _FOUNDATIONS | _CONTRACT | _WORKERS | _DATA
_BELOW_PIPELINE = {"interpreter", "models"} | _BELOW_INTERPRETATION
MAY_IMPORT: dict[str, set[str]] = {
    "contract": set(),
    "workers": set(),
    "symbolic": set(_CONTRACT),  # its readers' Issue records are the task planner feedback's
    "world": set(_CONTRACT),  # a world state is written into records as a contract.WorldSnapshot
    "perception": {"world"} | _CONTRACT,
    "motion": {"world"} | _CONTRACT,
    "tamp": {"motion", "symbolic", "world"} | _PERCEPTION | _CONTRACT,
    "execution": {"tamp", "motion", "symbolic", "world"} | _PERCEPTION | _CONTRACT,
    "models": set(),
    "interpreter": {"models"} | _BELOW_INTERPRETATION,
    "benchmark": _FOUNDATIONS | _PERCEPTION | _CONTRACT,
    "pipeline": set(_BELOW_PIPELINE),
    "evaluation": {"pipeline"} | _BELOW_PIPELINE,
    # seeing what happened: the episode and sweep pages, failure snapshots; the live 3D viewer
    "pages": {"evaluation", "pipeline"} | _BELOW_PIPELINE,
    "viewer": {"pipeline"} | _BELOW_PIPELINE,
    "curation": {"pipeline"} | _BELOW_PIPELINE,
    "api": {"curation", "pages", "viewer", "evaluation", "pipeline"} | _BELOW_PIPELINE,
    # the command is a shell over the API: it reads flags and calls the API (or the pipeline)
    "cli": {"api", "curation", "pages", "viewer", "evaluation", "pipeline"} | _BELOW_PIPELINE,
    "__main__": {"cli"},
}
BASE = {"<root>", "errors"}

#: Third-party libraries a layer must not know about (DESIGN.md section 2, "must not know about").
MUST_NOT_IMPORT: dict[str, set[str]] = {
    "contract": {"mujoco", "ompl", "numpy", "openai", "unified_planning", "up_fast_downward"},  # plain records
    "symbolic": {"mujoco", "ompl", "numpy", "openai"},  # geometry, models
    "world": {"unified_planning", "up_fast_downward", "openai"},  # PDDL, models
    "perception": {"unified_planning", "up_fast_downward", "openai"},  # PDDL, models
    "motion": {"unified_planning", "up_fast_downward", "openai"},  # PDDL, prompts
    "tamp": {"openai"},  # model backends
    "execution": {"openai"},  # model backends
    "interpreter": {"mujoco", "ompl"},
    "models": {"mujoco", "ompl"},
}

#: Imports that break the table today, as (importing module, imported module), each with why it
#: is tolerated. Empty: the code follows the table. An entry that no longer occurs fails the test.
KNOWN_LAYER_EXCEPTIONS: dict[tuple[str, str], str] = {}


@dataclass(frozen=True)
class Import:
    """One `import`/`from ... import` of a vilain_tamp module, or of a third-party top-level name."""

    source: str  # importing module, e.g. vilain_tamp.world.scene
    target: str  # imported module (or package), or a third-party top-level name
    line: int
    where: str  # "module", "function" (inside a def) or "typing" (under `if TYPE_CHECKING:`)


def _modules() -> dict[str, Path]:
    """Every module of the package by dotted name (a package by its own name, for its __init__)."""
    found: dict[str, Path] = {}
    for path in sorted((SRC / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


MODULES = _modules()


def _owner(name: str) -> str:
    """The longest prefix of a dotted name that is one of our modules."""
    while name not in MODULES and "." in name:
        name = name.rpartition(".")[0]
    return name


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports_of(module: str, path: Path) -> list[Import]:
    """All imports in one file, each marked with where it sits (module level, a function, typing)."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: list[Import] = []

    def add(target: str, line: int, where: str) -> None:
        if target == PACKAGE or target.startswith(PACKAGE + "."):
            found.append(Import(module, _owner(target), line, where))
        else:
            found.append(Import(module, target.partition(".")[0], line, where))

    def visit(node: ast.AST, where: str) -> None:
        for child in ast.iter_child_nodes(node):
            inner = where
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                inner = "function" if where == "module" else where
            elif isinstance(child, ast.If) and _is_type_checking(child.test):
                for grandchild in child.body:
                    visit_one(grandchild, "typing")
                for grandchild in child.orelse:
                    visit_one(grandchild, where)
                continue
            visit_one(child, inner)

    def visit_one(child: ast.AST, where: str) -> None:
        if isinstance(child, ast.Import):
            for alias in child.names:
                add(alias.name, child.lineno, where)
        elif isinstance(child, ast.ImportFrom):
            if child.level:
                base = package.split(".")[: len(package.split(".")) - (child.level - 1)]
                stem = ".".join(base + ([child.module] if child.module else []))
            else:
                stem = child.module or ""
            for alias in child.names:
                full = f"{stem}.{alias.name}"
                add(full if full in MODULES else stem, child.lineno, where)
        visit(child, where)

    visit(ast.parse(path.read_text(encoding="utf-8"), str(path)), "module")
    return found


IMPORTS = [imp for module, path in MODULES.items() for imp in _imports_of(module, path)]
OWN_IMPORTS = [imp for imp in IMPORTS if imp.target in MODULES and imp.target != imp.source]


def _package(module: str) -> str:
    """The layer-table key of a module: `world` for vilain_tamp.world.scene, `<root>` for vilain_tamp."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "<root>"


def _cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as a path of module names (first = last), or None (iterative DFS)."""
    state: dict[str, int] = {}  # 1 on the current path, 2 done
    for start in sorted(edges):
        if state.get(start):
            continue
        path = [start]
        stack = [iter(sorted(edges.get(start, ())))]
        state[start] = 1
        while stack:
            step = next(stack[-1], None)
            if step is None:
                state[path.pop()] = 2
                stack.pop()
            elif state.get(step) == 1:
                return path[path.index(step):] + [step]
            elif not state.get(step):
                state[step] = 1
                path.append(step)
                stack.append(iter(sorted(edges.get(step, ()))))
    return None


def _graph(kinds: set[str]) -> dict[str, set[str]]:
    """Module -> the modules it imports. Importing `p.q.m` from outside the package `p.q` first runs
    `p.q`'s `__init__` (and `p`'s), so that is an edge too: a package face that imports a module
    which imports back into the importer closes a cycle Python meets only in that import order
    (from inside the package the face has already run, so no edge)."""
    edges: dict[str, set[str]] = {}
    for imp in OWN_IMPORTS:
        if imp.where in kinds:
            edges.setdefault(imp.source, set()).add(imp.target)
            parts = imp.target.split(".")
            for k in range(2, len(parts)):
                parent = ".".join(parts[:k])
                inside = imp.source == parent or imp.source.startswith(parent + ".")
                if parent in MODULES and parent != imp.target and not inside and parent != PACKAGE:
                    edges[imp.source].add(parent)
    return edges


def _show(module: str) -> str:
    return str(MODULES[module].relative_to(SRC.parent))


# ------------------------------------------------------------------------------------- cohesion


def _top_level(path: Path) -> tuple[ast.Module, list[ast.stmt]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    body = [n for n in tree.body if not (isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant))]
    return tree, body


def _is_all(node: ast.stmt) -> bool:
    targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
    return any(isinstance(t, ast.Name) and t.id == "__all__" for t in targets)


def _ordinary_modules() -> dict[str, Path]:
    return {m: p for m, p in MODULES.items() if p.name not in ("__init__.py", "__main__.py")}


def test_no_module_only_re_exports_others() -> None:
    """A facade module (imports and `__all__`, nothing else) hides where a name lives; a
    package's `__init__` is the one place names are gathered."""
    facades = []
    for module, path in _ordinary_modules().items():
        _, body = _top_level(path)
        if all(isinstance(n, (ast.Import, ast.ImportFrom)) or _is_all(n) for n in body):
            facades.append(_show(module))
    assert not facades, "modules that only re-export (import the names from their home module):\n" + "\n".join(facades)


def test_no_module_is_one_small_function() -> None:
    """One small function is not an idea of its own: it belongs in the module of its callers
    (a module of one class, a record type, is fine)."""
    small = []
    for module, path in _ordinary_modules().items():
        _, body = _top_level(path)
        functions = [n for n in body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
        rest = [n for n in body if not isinstance(n, (ast.Import, ast.ImportFrom, ast.FunctionDef, ast.AsyncFunctionDef))
                and not _is_all(n)]
        if len(functions) == 1 and not rest and (functions[0].end_lineno or 0) - functions[0].lineno + 1 < SMALL_FUNCTION:
            small.append(f"{_show(module)}: {functions[0].name}")
    assert not small, "modules of a single small function (merge it into its callers' module):\n" + "\n".join(small)


def test_a_long_file_says_why_it_is_one_file() -> None:
    unexplained = []
    for module, path in MODULES.items():
        tree, _ = _top_level(path)
        lines = len(path.read_text(encoding="utf-8").splitlines())
        if lines > LONG_FILE and LONG_REASON not in (ast.get_docstring(tree) or ""):
            unexplained.append(f"{_show(module)}: {lines} lines")
    assert not unexplained, (f"over {LONG_FILE} lines without a docstring paragraph '{LONG_REASON} ...' "
                             "(split it along its ideas, or say why they are one):\n" + "\n".join(unexplained))


def test_the_cohesion_rules_see_what_they_check() -> None:
    """A guard: the rules would pass vacuously if they saw no module."""
    assert len(_ordinary_modules()) > 100
    assert any(p.name == "__init__.py" for p in MODULES.values())


# --------------------------------------------------------------------------------------- cycles


def test_the_import_graph_is_read() -> None:
    """A guard for the other tests: they would pass vacuously on an empty graph."""
    assert f"{PACKAGE}.world.scene" in MODULES and f"{PACKAGE}.symbolic.problem" in MODULES
    assert any(imp.source == f"{PACKAGE}.symbolic.validate" and imp.target == f"{PACKAGE}.symbolic.problem.reader" for imp in OWN_IMPORTS)
    assert any(imp.where == "function" for imp in OWN_IMPORTS)
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]


def test_no_cycle_among_module_level_imports() -> None:
    cycle = _cycle(_graph({"module"}))
    assert cycle is None, "import cycle at module level: " + " -> ".join(cycle or [])


def test_no_cycle_hidden_by_function_level_imports() -> None:
    """An import inside a function that closes a cycle only postpones it; move the shared part down."""
    cycle = _cycle(_graph({"module", "function"}))
    assert cycle is None, "import cycle through a function-level import: " + " -> ".join(cycle or [])


def test_no_cycle_hidden_by_type_checking_imports() -> None:
    """Every import counts, at module level, in a function or under `if TYPE_CHECKING:`: a cycle
    that only the type checker sees still ties two modules into one idea. Move the shared part down."""
    cycle = _cycle(_graph({"module", "function", "typing"}))
    assert cycle is None, "import cycle (function-level and TYPE_CHECKING imports included): " + " -> ".join(cycle or [])


def test_the_cycle_check_sees_every_kind_of_import() -> None:
    """A guard: the imports inside functions and under TYPE_CHECKING are read, and each closes a cycle."""
    kinds = {imp.where for imp in OWN_IMPORTS}
    assert kinds == {"module", "function", "typing"}, kinds
    for where in ("function", "typing"):
        imp = next(imp for imp in OWN_IMPORTS if imp.where == where)
        edges = _graph({"module", "function", "typing"})
        edges.setdefault(imp.target, set()).add(imp.source)  # the way back, as a cycle would have it
        assert _cycle(edges) is not None, f"a {where}-level import is left out of the cycle check"


# --------------------------------------------------------------------------------------- layers


def test_every_package_has_a_place_in_the_layer_table() -> None:
    packages = {_package(module) for module in MODULES} - BASE
    assert packages <= set(MAY_IMPORT), f"add to MAY_IMPORT (and DESIGN.md): {sorted(packages - set(MAY_IMPORT))}"
    assert all(allowed <= set(MAY_IMPORT) for allowed in MAY_IMPORT.values())
    # the table itself points one way: no two packages may import each other, even indirectly
    assert _cycle({name: set(allowed) for name, allowed in MAY_IMPORT.items()}) is None
    assert not MAY_IMPORT["world"] & {"symbolic"} and not MAY_IMPORT["symbolic"] & {"world"}


def test_imports_point_down_the_layers() -> None:
    """Module-level, function-level and TYPE_CHECKING imports alike: all three are knowledge."""
    wrong, seen = set(), set()
    for imp in OWN_IMPORTS:
        source, target = _package(imp.source), _package(imp.target)
        if source == target or target in BASE or target in MAY_IMPORT.get(source, set()):
            continue
        seen.add((imp.source, imp.target))
        if (imp.source, imp.target) not in KNOWN_LAYER_EXCEPTIONS:
            wrong.add(f"{_show(imp.source)}:{imp.line} ({imp.where}) imports {imp.target}: {source} may not import {target}")
    assert not wrong, "imports against DESIGN.md's layers:\n" + "\n".join(sorted(wrong))
    stale = set(KNOWN_LAYER_EXCEPTIONS) - seen
    assert not stale, f"remove from KNOWN_LAYER_EXCEPTIONS (no longer imported): {sorted(stale)}"


def test_layers_do_not_import_the_libraries_they_must_not_know() -> None:
    wrong = {
        f"{_show(imp.source)}:{imp.line} imports {imp.target}"
        for imp in IMPORTS
        if imp.target in MUST_NOT_IMPORT.get(_package(imp.source), set())
    }
    assert not wrong, "libraries a layer must not know about (DESIGN.md section 2):\n" + "\n".join(sorted(wrong))


# ------------------------------------------------------------------------------------- type checker


def test_every_type_ignore_names_its_error_and_says_why() -> None:
    """`make test` runs mypy; a silenced error must say which (`[code]`) and why, on the line, so a
    reader can tell a limit of a library's types from a bug being hidden."""
    import re

    pattern = re.compile(r"#\s*type:\s*ignore(?P<rest>.*)$")
    bare = []
    for module, path in MODULES.items():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            found = pattern.search(line)
            if found and not re.match(r"\[[-a-z, ]+\]\s+#\s*\S", found.group("rest")):
                bare.append(f"{_show(module)}:{number}: {line.strip()}")
    assert not bare, "type: ignore without [code] and a reason after it:\n" + "\n".join(bare)
