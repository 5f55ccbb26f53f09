"""Trees: the YAML format, its loader and validation, the executor, the CLI, evaluation."""
