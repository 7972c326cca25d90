"""README "Reproduce the paper": its commands use flags `eval` has, and its model config is a model study."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

from vilain_tamp.cli import build_parser
from vilain_tamp.evaluation.model_study import study_variants
from vilain_tamp.pipeline.methods import MethodSettings

README = Path(__file__).resolve().parents[2] / "README.md"
T = "--tasks pick_and_place,pick_obstacle_dual,pick_obstacle_single,slice_food,slice_and_serve"
M = "--model gpt-4o --detector-model qwen2.5-vl-7b-instruct --detector-base-url http://127.0.0.1:8000/v1"


def section() -> str:
    return README.read_text(encoding="utf-8").split("## Reproduce the paper")[1].split("\n## ")[0]


def test_every_command_of_the_table_parses_and_runs_the_papers_protocol(tmp_path: Path) -> None:
    config = tmp_path / "open-models.toml"
    config.write_text(re.search(r"```toml\n(.*?)```", section(), re.DOTALL).group(1))
    commands = re.findall(r"`(vilain-tamp eval [^`]+)`", section())
    assert len(commands) == 6  # the five of the table, and the sweep from the recorded failures
    for command in commands:
        text = " ".join(command.split()).replace(" M ", f" {M} ").replace(" T ", f" {T} ")
        argv = shlex.split(text.replace("open-models.toml", str(config)))[1:]
        argv = [str(tmp_path / a) if a.startswith("runs/") else a for a in argv]
        args = build_parser().parse_args(argv)
        assert args.command == "eval" and args.protocol == "paper" and args.benchmark == "imported"
        assert args.interpreter == "vilain" or args.from_recorded_failures


def test_the_open_model_config_studies_two_models(tmp_path: Path) -> None:
    config = tmp_path / "open-models.toml"
    config.write_text(re.search(r"```toml\n(.*?)```", section(), re.DOTALL).group(1))
    variants = study_variants([MethodSettings(interpreter="vilain", config_file=str(config))])
    assert [v.model_flags["model"] for v in variants] == ["phi-4", "qwen2.5-coder-32b-instruct"]
    # the paper's open models are text models: they are never sent the image
    assert [v.model_flags.get("vision") for v in variants] == [False, False]
