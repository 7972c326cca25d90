"""Algorithm 1 of the paper: interpret, plan, and correct from feedback, as an episode record."""

from vilain_tamp.pipeline.episode import Attempt, EpisodeRecord, EpisodeSpec
from vilain_tamp.pipeline.run import run_episode

__all__ = ["Attempt", "EpisodeRecord", "EpisodeSpec", "run_episode"]
