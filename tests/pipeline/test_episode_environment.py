"""Episode records name their environment: written and read back, valid against the schema; a record
written before records did reads as unknown, and a malformed environment is refused naming the field."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import pytest

from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.contract.stats import Times
from vilain_tamp.pipeline.episode import EpisodeRecord

NO_TIME = Times(total_s=0.0)


def _record() -> EpisodeRecord:
    return EpisodeRecord(instruction="Put the apple on the plate.", interpreter="rules", method="vilain-tamp", max_cp=0,
                         seed=0, success=False, plan_found=False, goal_reached_on_ground_truth=None, plan=[],
                         attempts=[], tp_attempts=0, mp_attempts=0, time=NO_TIME)


def _validator():
    from jsonschema import Draft202012Validator
    from referencing import Registry, Resource

    folder = resources.files("vilain_tamp").joinpath("data", "schemas")
    schemas = [json.loads(folder.joinpath(name).read_text()) for name in ("episode.schema.json", "scene.schema.json")]
    registry = Registry().with_resources([(s["$id"], Resource.from_contents(s)) for s in schemas])
    return Draft202012Validator(schemas[0], registry=registry)


def test_a_new_record_names_this_environment_and_reads_it_back(tmp_path: Path) -> None:
    record = _record()
    assert record.environment == current_environment()
    path = record.write(tmp_path / "episode.json")
    data = json.loads(path.read_text())
    assert data["environment"] == current_environment().to_dict()
    assert not [error.message for error in _validator().iter_errors(data)]
    assert EpisodeRecord.read(path).environment == current_environment()


def test_a_record_from_before_environments_reads_as_unknown(tmp_path: Path) -> None:
    data = _record().to_dict()
    del data["environment"]
    path = tmp_path / "old.json"
    path.write_text(json.dumps(data))
    assert EpisodeRecord.read(path).environment is None
    assert EpisodeRecord.read(path).to_dict()["environment"] is None
    assert not list(_validator().iter_errors({**data, "environment": None}))


def test_a_malformed_environment_is_refused_naming_the_field(tmp_path: Path) -> None:
    data = _record().to_dict()
    data["environment"]["mujoco"] = 4
    with pytest.raises(ValueError, match="environment: 'mujoco' must be"):
        EpisodeRecord.from_dict(data)
    assert list(_validator().iter_errors(data))
    data["environment"] = {**current_environment().to_dict(), "hostname": "lab-7"}
    with pytest.raises(ValueError, match="unknown field 'hostname'"):
        EpisodeRecord.from_dict(data)
    assert list(_validator().iter_errors(data))
