"""Located validation errors of YAML files (trees, tasks, sidecars): ``FILE:LINE:COL:
message``, all of a file's errors at once."""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass

from acfbt.errors import UserError


@dataclass(frozen=True, order=True)
class TreeError:
    """One mistake in a tree file, at a 1-based line and column."""

    file: str
    line: int
    col: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}: {self.message}"


class TreeValidationError(UserError):
    """A tree file is invalid; carries every error found."""

    def __init__(self, errors: Iterable[TreeError]) -> None:
        self.errors = sorted(set(errors))
        super().__init__("\n".join(str(e) for e in self.errors))


def suggest(name: str, known: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the nearest known name, or an empty string."""
    close = difflib.get_close_matches(str(name), sorted(set(known)), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""
