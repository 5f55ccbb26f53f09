"""User-facing errors: the CLI prints these as one clear message, never a traceback."""

from __future__ import annotations


class UserError(Exception):
    """A mistake in the user's input (a file, an id, an option). Exit code 2."""

    exit_code = 2
