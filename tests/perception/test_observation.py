"""The image source an observation carries is what an episode record keeps of it: written and read
back unchanged, records written before it was typed still load, and a malformed field of a record
file is refused with a message naming the field and what was expected."""

from __future__ import annotations

import hashlib
import json

import pytest

from tests.support.images import tiny_png
from vilain_tamp.contract.episode import EpisodeSpec
from vilain_tamp.perception.observation import ImageSource, Observation
from vilain_tamp.pipeline.episode import EpisodeRecord

IMAGE = tiny_png((90, 120, 60), (8, 6))


def _record(observation: ImageSource | None) -> EpisodeRecord:
    record = EpisodeRecord.from_attempts(EpisodeSpec("Put the apple on the plate.", None), [], interpreter="vilain",
                                         method="vilain-tamp", max_cp=0, seed=0, failure_mode=None)
    record.observation = observation
    return record


def test_a_source_says_what_was_sent() -> None:
    source = ImageSource.of(IMAGE, "photo", (8, 6), file="observation.png", original_size=(16, 12),
                            resized="too large")
    assert source.to_dict() == {"source": "photo", "file": "observation.png",
                                "sha256": hashlib.sha256(IMAGE).hexdigest(), "bytes": len(IMAGE), "size": [8, 6],
                                "original_size": [16, 12], "resized": "too large"}
    assert ImageSource.of(IMAGE, "render", (8, 6)).to_dict()["original_size"] == [8, 6]
    observation = Observation(image_png=IMAGE, robots=("a_bot",), source=source)
    assert observation.source is not None and observation.source.kind == "photo"


def test_the_record_file_keeps_the_source(tmp_path) -> None:
    source = ImageSource.of(IMAGE, "render", (8, 6))
    path = _record(source).write(tmp_path / "episode.json")
    assert EpisodeRecord.read(path).observation == source
    assert json.loads(path.read_text())["observation"] == source.to_dict()
    assert EpisodeRecord.read(_record(None).write(tmp_path / "none.json")).observation is None


def test_a_record_written_before_the_source_was_typed_still_loads(tmp_path) -> None:
    written = _record(None).to_dict()
    digest = hashlib.sha256(b"old").hexdigest()
    old = {**written, "observation": {"source": "photo", "file": "p.png", "sha256": digest, "bytes": 3,
                                      "size": [4, 2], "original_size": [4, 2], "resized": None}}
    del old["environment"]  # older still: no fingerprint either
    path = tmp_path / "old.json"
    path.write_text(json.dumps(old))
    read = EpisodeRecord.read(path).observation
    assert read == ImageSource("photo", digest, 3, (4, 2), (4, 2), "p.png", "")
    without = dict(old)
    del without["observation"]  # from before models were shown images
    path.write_text(json.dumps(without))
    assert EpisodeRecord.read(path).observation is None


@pytest.mark.parametrize(("change", "message"), [
    ({"source": "camera"}, r"observation\.source: expected one of photo, render, given, got 'camera'"),
    ({"sha256": "abc"}, r"observation\.sha256: expected 64 lower-case hex digits, got 'abc'"),
    ({"bytes": 0}, r"observation\.bytes: expected a positive integer, got 0"),
    ({"bytes": True}, r"observation\.bytes: expected a positive integer"),
    ({"size": [8]}, r"observation\.size: expected \[width, height\] in pixels, got \[8\]"),
    ({"original_size": "8x6"}, r"observation\.original_size: expected \[width, height\]"),
    ({"file": 3}, r"observation\.file: expected a path or null, got 3"),
    ({"resized": ["no"]}, r"observation\.resized: expected why it was scaled down, or null"),
    ({"colour": "red"}, r"observation: unknown field 'colour'"),
])
def test_a_malformed_source_is_refused_naming_its_field(tmp_path, change, message) -> None:
    written = _record(ImageSource.of(IMAGE, "render", (8, 6))).to_dict()
    path = tmp_path / "episode.json"
    path.write_text(json.dumps({**written, "observation": {**written["observation"], **change}}))
    with pytest.raises(ValueError, match=message):
        EpisodeRecord.read(path)


def test_a_source_that_is_not_an_object_or_misses_a_field_is_refused() -> None:
    with pytest.raises(ValueError, match="observation: expected an object, got list"):
        ImageSource.from_dict(["photo"])
    whole = ImageSource.of(IMAGE, "given", (8, 6)).to_dict()
    del whole["sha256"]
    with pytest.raises(ValueError, match="observation: missing field 'sha256'"):
        ImageSource.from_dict(whole)


def test_a_malformed_source_in_a_record_given_to_execute_is_an_input_error(tmp_path) -> None:
    from vilain_tamp.api import execute
    from vilain_tamp.errors import InputError

    written = _record(ImageSource.of(IMAGE, "render", (8, 6))).to_dict()
    path = tmp_path / "episode.json"
    path.write_text(json.dumps({**written, "observation": {**written["observation"], "size": [8, -6]}}))
    with pytest.raises(InputError, match=r"not an episode record \(observation\.size: expected \[width, height\]"):
        execute(path)
