"""Reading the authors' published dataset layout into the benchmark layout (`importer.import_dataset`)."""

__all__: list[str] = []  # the modules are the interface: `importer` holds the entry point
