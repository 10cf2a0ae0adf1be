"""The exceptions that the command line turns into exit codes.

Exit 2 (`InputError`) is the user's: a bad file, field or option. Exit 3 is a
well-formed request with no feasible plan; it is not an exception but a result
whose ``status`` is not ``"ok"`` (the run folder is still written). Anything
else that escapes is a bug (exit 1).
"""

from __future__ import annotations


class InputError(Exception):
    """Bad input from the user: one clear message naming file, field and fix.

    Parameters
    ----------
    message
        What is wrong.
    file
        The file the problem is in, if any.
    field
        The field (dotted path) or option the problem is in, if any.
    hint
        What the user should do about it.
    """

    exit_code = 2

    def __init__(self, message: str, *, file: str | None = None, field: str | None = None,
                 hint: str | None = None) -> None:
        self.message = message
        self.file = file
        self.field = field
        self.hint = hint
        super().__init__(self.render())

    def render(self) -> str:
        where = ": ".join(p for p in (self.file, self.field) if p)
        text = f"{where}: {self.message}" if where else self.message
        if self.hint:
            text += f" ({self.hint})"
        return text

    def with_file(self, file: str) -> "InputError":
        """Return a copy of this error that names ``file`` (when it names none yet)."""
        return InputError(self.message, file=self.file or file, field=self.field, hint=self.hint)
