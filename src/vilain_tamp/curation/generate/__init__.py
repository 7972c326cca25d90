"""Sampling new problems in the benchmark layout, each labelled by planning (`generator.generate`)."""

__all__: list[str] = []  # the modules are the interface: `generator` holds the entry point
