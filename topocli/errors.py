"""The exceptions that the command line turns into exit codes.

Exit 2 (`InputError`) is the user's: a bad file, field or option. Exit 3 is a
well-formed request with no feasible plan; it is not an exception but a result
whose ``status`` is not ``"ok"`` (the run folder is still written). Anything
else that escapes is a bug (exit 1).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any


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


# Discriminated unions add their tag after a list index in an error location; these are the
# tags of the project's unions (obstacle types), dropped from the dotted field path.
_UNION_TAGS = frozenset({"polygon", "disk"})


def field_of(loc: tuple[Any, ...], prefix: str = "", option: bool = False,
             options: Mapping[str, str] | None = None) -> str:
    """Dotted field path of a pydantic error location, without discriminator tags.

    ``option=True`` spells a one-part path as a command-line option (``max_states`` becomes
    ``--max-states``), for request models built from options; ``options`` names the fields
    whose option is spelt otherwise.

    Examples
    --------
    >>> field_of(("obstacles", 2, "polygon", "points"))
    'obstacles.2.points'
    >>> field_of(("max_states",), option=True)
    '--max-states'
    >>> field_of(("class_spec",), option=True, options={"class_spec": "--class"})
    '--class'
    """
    parts: list[str] = []
    for i, p in enumerate(loc):
        if i > 0 and isinstance(loc[i - 1], int) and p in _UNION_TAGS and i + 1 < len(loc):
            continue
        parts.append(str(p))
    if option and len(parts) == 1:
        return (options or {}).get(parts[0]) or "--" + parts[0].replace("_", "-")
    dotted = ".".join(parts)
    if prefix:
        return f"{prefix}.{dotted}" if dotted else prefix
    return dotted


def from_validation(exc: Any, *, file: str | None = None, prefix: str = "", option: bool = False,
                    options: Mapping[str, str] | None = None, what: str = "file") -> InputError:
    """The one translation of a pydantic ``ValidationError`` into an ``InputError``.

    Reports the first problem (field path, message and a fix) and how many more there are.

    Parameters
    ----------
    exc
        A ``pydantic.ValidationError`` (duck-typed: anything with ``errors()``, so this module
        does not import pydantic).
    file
        The file that was validated, if any.
    prefix
        Dotted path prepended to the field (when a sub-mapping was validated).
    option
        The model was built from command-line options: name the field as ``--option``.
    options
        Field name -> option, for the fields whose option is not ``--field-name``.
    what
        Name of the format in the generic hint ("world", "scene", ...).
    """
    errs = exc.errors(include_url=False)
    if not errs:
        return InputError(str(exc), file=file)
    err = errs[0]
    loc = tuple(err.get("loc", ()))
    field = field_of(loc, prefix, option, options) or None
    kind = err.get("type", "")
    msg = str(err.get("msg", "invalid value")).removeprefix("Value error, ")
    if kind == "extra_forbidden":
        name = str(loc[-1]) if loc else "?"
        msg = f"unknown field {name!r}"
        hint = "remove it or fix its spelling; `topocli schema` lists the allowed fields"
    elif kind == "missing":
        hint = "add this field"
    elif kind == "union_tag_not_found":
        msg = "obstacle has no 'type'"
        hint = "add `type: polygon` with points, or `type: disk` with center and radius"
    elif kind == "union_tag_invalid":
        hint = "type must be polygon or disk"
    elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal", "finite_number"):
        hint = f"got {err.get('input')!r}"
    elif option:
        hint = f"got {err.get('input')!r}; see `topocli <command> --help`"
    else:
        hint = f"see `topocli schema` for the {what} format"
    if len(errs) > 1:
        msg += f" (and {len(errs) - 1} more problem{'s' if len(errs) > 2 else ''})"
    return InputError(msg, file=file, field=field, hint=hint)
