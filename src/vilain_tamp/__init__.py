"""vilain-tamp: a grounded vision-language interpreter for bimanual task and motion planning.

Layers (dependencies point downward only): interface (cli) -> pipeline/evaluation ->
interpretation (interpreter, models) -> tamp -> motion -> world | symbolic.
"""

__version__ = "0.1.0"
