"""Fuzz: scene files against the scene reader, the model builder and `vilain-tamp render`.

Seeds are the shipped scenes (the benchmark's and the examples); inputs are their mutations
(wrong types, NaN and infinities, giant and tiny numbers, deleted, renamed, duplicated and
unknown keys, duplicated entries, unicode names, wrapped values), pure JSON junk, and text-level
damage (duplicate keys, 5,000-digit literals, cut-offs, nesting 100,000 deep, a BOM, other
encodings). The contract: `parse`/`load` return a `Scene` or raise `SceneError` (an
`InputError`); an accepted scene builds its MuJoCo model and its PDDL facts, and writes back out
as a scene that reads again; `render` exits 0/1/2 with one line of error and writes nothing on
failure.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, strategies as st

from tests.fuzz.contract import Case
from tests.fuzz.mutations import dumps_loose, json_text_mutation, json_values, mutated_json, pick
from tests.fuzz.seeds import problems, scene_names, scenes
from tests.fuzz.tally import examples
from vilain_tamp.errors import InputError
from vilain_tamp.world.scene.io import dumps, load, to_dict
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import Scene, SceneError


@st.composite
def scene_data(draw) -> object:
    """Mostly mutated real scenes; now and then pure junk."""
    if draw(st.integers(0, 9)) == 0:
        return draw(json_values(3))
    seed = draw(pick(scenes()))
    return draw(mutated_json(seed, scene_names(), most=draw(st.sampled_from([1, 1, 2, 3, 6]))))


@st.composite
def scene_bytes(draw) -> bytes:
    """The bytes of a scene file as they may reach `load`."""
    if draw(st.integers(0, 3)) == 0:  # only the text damaged: the reader then gets past the structure
        text = draw(json_text_mutation(dumps_loose(draw(pick(scenes())))))
    else:
        text = dumps_loose(draw(scene_data()))
        if draw(st.booleans()):
            text = draw(json_text_mutation(text))
    encoding = draw(st.sampled_from(["utf-8"] * 6 + ["utf-16", "latin-1", "utf-8-sig"]))
    return text.encode(encoding, "surrogatepass" if encoding.startswith("utf") else "replace")


def check_scene(case: Case, scene: Scene) -> None:
    """What an accepted scene must support: the model, the facts, and being written and read back."""
    from vilain_tamp.tamp.facts import scene_facts, scene_objects
    from vilain_tamp.world.model.kitchen import build_model

    case.call(build_model, scene, allowed=(InputError,))
    case.call(scene_objects, scene, allowed=(InputError,))
    case.call(scene_facts, scene, allowed=(InputError,))
    data = case.call(to_dict, scene)
    if isinstance(data, dict):
        again = case.call(parse, data, allowed=(SceneError,))
        if isinstance(again, SceneError):
            case.violation("an accepted scene, written back out, is refused", str(again))
    case.call(dumps, scene)


@examples(ci=60, fuzz=2000)
@given(scene_data())
def test_the_scene_reader_accepts_or_refuses_with_a_scene_error(data: object) -> None:
    with Case("scene", data) as case:
        scene = case.call(parse, data, "fuzz.json", allowed=(SceneError,))
        if isinstance(scene, SceneError):  # one line is the CLI's job (it flattens); here: a message
            case.check(bool(str(scene).strip()), "a scene error without a message", repr(scene))
        elif isinstance(scene, Scene):
            check_scene(case, scene)


@examples(ci=30, fuzz=900)
@given(scene_bytes())
def test_a_scene_file_is_loaded_or_refused_with_a_scene_error(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scene.json"
        path.write_bytes(data)
        with Case("scene", data[:2000]) as case:
            scene = case.call(load, path, allowed=(SceneError,))
            if isinstance(scene, Scene):
                check_scene(case, scene)


@examples(ci=4, fuzz=80, shrink=False)
@given(scene_bytes(), st.booleans())
def test_render_command_holds_the_cli_contract(data: bytes, annotate: bool) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path, image, boxes = Path(folder) / "scene.json", Path(folder) / "out.png", Path(folder) / "boxes.json"
        path.write_bytes(data)
        with Case("scene", data[:2000]) as case:
            argv = ["render", str(path), "--out", str(image), "--boxes", str(boxes), "--size", "32x24"]
            result = case.cli(argv + (["--annotate"] if annotate else []), outputs=[image, boxes])
            if result.code == 0:
                case.check(image.is_file() and boxes.is_file(), "render exit 0 without both files", result.stdout)


@examples(ci=1, fuzz=5, shrink=False)
@given(scene_bytes())
def test_render_as_a_real_process(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path, image = Path(folder) / "scene.json", Path(folder) / "out.png"
        path.write_bytes(data)
        with Case("scene", data[:2000]) as case:
            case.process(["render", str(path), "--out", str(image), "--size", "32x24"], outputs=[image])


@st.composite
def scene_and_instruction(draw) -> tuple[bytes, str]:
    """A lightly mutated benchmark scene and that problem's own instruction (so planning starts)."""
    problem = draw(pick(problems()))
    data = draw(mutated_json(problem.scene, scene_names(), most=draw(st.sampled_from([1, 1, 2]))))
    return dumps_loose(data).encode("utf-8", "surrogatepass"), problem.instruction


@examples(ci=2, fuzz=40, shrink=False)
@given(scene_and_instruction())
def test_run_on_a_fuzzed_scene_holds_the_cli_contract(pair: tuple[bytes, str]) -> None:
    """Accepted scenes go all the way: rules interpreter, Fast Downward, motion planning, the record."""
    data, instruction = pair
    with tempfile.TemporaryDirectory() as folder:
        path, out = Path(folder) / "scene.json", Path(folder) / "episode"
        path.write_bytes(data)
        with Case("scene", data[:2000]) as case:
            case.cli(["run", "--scene", str(path), "--instruction", instruction, "--max-cp", "1", "--motion-queries", "50000",
                      "--out", str(out), "--no-cache"], outputs=[out], written_ok=(0, 1), deadline_s=120.0)
