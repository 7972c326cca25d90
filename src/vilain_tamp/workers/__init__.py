"""Running work in fresh processes: the pool both sweeps and the problem generator use."""

from vilain_tamp.workers.pool import default_workers, fresh_process_pool, stop_pool

__all__ = ["default_workers", "fresh_process_pool", "stop_pool"]
