"""The one exception type that means "the user gave us something we cannot use".

Raised by loaders and parsers for bad input (files, flags, scene descriptions); the CLI turns
it into a single line of error and a non-zero exit, never a traceback. Internal errors stay
ordinary exceptions so they are not mistaken for bad input.
"""

from __future__ import annotations


class InputError(Exception):
    """Bad input: what was wrong, where, and what was expected, in one message.

    `where` names a place in a file (a path, a JSON path); `argument` the parameter of the API
    call that was wrong (the CLI names its flag instead: `message` is the text without it)."""

    def __init__(self, message: str, *, where: str | None = None, argument: str | None = None) -> None:
        self.where = where
        self.argument = argument
        self.message = f"{where}: {message}" if where else message
        super().__init__(f"{argument}: {self.message}" if argument else self.message)
