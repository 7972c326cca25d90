"""Algorithm 1 of the paper: interpret, plan, and correct from feedback, as an episode record.

`run_episode(proposer, spec, max_cp=...)` runs a proposer (an interpreter for ViLaIn-TAMP, the
baseline planner for VLM-as-a-planner: `run_baseline_episode`) through the corrective loop on an
`EpisodeSpec` and returns an `EpisodeRecord`; `run_with` makes the method's proposer from
`MethodSettings` (the `METHODS` and `INTERPRETERS` registries) as the CLI does; `classify_failure`
gives the paper's four failure modes. Names are imported on first use, so importing the package
loads no MuJoCo.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".episode" for name in ("RECORD_VERSION", "Attempt", "EpisodeRecord", "EpisodeSpec")},
    "run_episode": ".run",
    "run_baseline_episode": ".run",
    **{name: ".methods" for name in ("INTERPRETERS", "METHODS", "Method", "MethodSettings", "render_observation_png",
                                     "run_with")},
    "FAILURE_MODES": ".failure_modes",
    "classify_failure": ".failure_modes",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
