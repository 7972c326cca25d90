"""The five-task cooking benchmark of the paper (Section V): scenes, instructions, ground truth."""

from vilain_tamp.benchmark.dataset import TASKS, BenchmarkProblem, list_problems, load_problem

__all__ = ["TASKS", "BenchmarkProblem", "list_problems", "load_problem"]
