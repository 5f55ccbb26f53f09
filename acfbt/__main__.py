"""``python -m acfbt`` is the ``acfbt`` command."""

from acfbt.cli import main

main()
