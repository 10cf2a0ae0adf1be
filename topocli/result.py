"""The one result envelope every command's result extends.

Every ``plan.json`` carries ``schema``, ``status`` (one of ``STATUSES``), ``notes``, ``stats`` and
``verification`` (``passed`` plus the named checks that decided it). A result whose verification
did not pass is never successful: ``finalize`` turns a successful status into ``unverified``.

Exit codes (documented in the README's "Failure modes" table):

====  ============================================================================
code  meaning
====  ============================================================================
0     ok, optimal, feasible, complete: an answer that passed its independent check
1     a bug in topocli (an uncaught exception; please report it)
2     bad input: nothing was written
3     infeasible, truncated, stalled: no (complete) answer; the run folder is written
4     unverified: an answer was produced but failed its independent check
5     error: an external solver failed (crash, time-out); the run folder is written
====  ============================================================================
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, Field

Status = Literal["ok", "optimal", "feasible", "complete", "infeasible", "truncated", "stalled",
                 "unverified", "error"]

STATUSES: dict[str, str] = {
    "ok": "an answer, verified",
    "optimal": "an answer proven optimal by its solver, verified",
    "feasible": "an answer, verified, not proven optimal",
    "complete": "a simulation that reached its goal (explore: coverage reached), verified",
    "infeasible": "no answer exists for this request (or none within the given bounds)",
    "truncated": "a budget (states, steps, iterations, seconds) ended the run before an answer; raise it",
    "stalled": "a simulation that cannot make progress (explore: unreachable unknown remains)",
    "unverified": "an answer was produced but failed its independent verification: do not use it",
    "error": "an external solver failed (crash, time-out)",
}

SUCCESS: frozenset[str] = frozenset({"ok", "optimal", "feasible", "complete"})

EXIT_CODES: dict[str, int] = {"ok": 0, "optimal": 0, "feasible": 0, "complete": 0,
                              "infeasible": 3, "truncated": 3, "stalled": 3,
                              "unverified": 4, "error": 5}


def exit_code(status: str) -> int:
    """Exit code of a result status (see the module docstring)."""
    return EXIT_CODES[status]


class Check(BaseModel):
    """One named independent check of a result."""

    name: str
    passed: bool
    detail: str = ""


class Verification(BaseModel):
    """Outcome of the independent verification of a result.

    ``passed`` is true only when every check passed; ``method`` says what was recomputed and by
    what code (never the code that produced the answer).
    """

    passed: bool
    checks: list[Check] = Field(default_factory=list)
    method: str = ""

    @classmethod
    def of(cls, checks: list[Check], method: str = "") -> "Verification":
        """A verification whose ``passed`` is the conjunction of ``checks``."""
        return cls(passed=all(c.passed for c in checks), checks=checks, method=method)


def measured(default: Any = ..., *, description: str = "", **kwargs: Any) -> Any:
    """A field that is measured on the machine (wall seconds, peak memory), not computed.

    Such fields stay on the model (the CLI prints them, batch tables read them) but are left out
    of ``plan.json`` so that identical inputs and options give a byte-identical plan; the run
    folder keeps them in ``timings.json`` (see :func:`measurements`).
    """
    note = "measured, not part of plan.json: written to timings.json"
    return Field(default, exclude=True, description=f"{description} ({note})" if description else note, **kwargs)


def measurements(model: BaseModel) -> dict[str, Any]:
    """The measured fields of ``model`` and of the models nested in it, in the same nesting.

    Parameters
    ----------
    model
        A result model (or any pydantic model).

    Returns
    -------
    dict
        Field name -> value for fields declared with :func:`measured`; nested models and lists
        of models contribute their own measured fields (lists keyed by position). Empty when the
        model has none.
    """
    found: dict[str, Any] = {}
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        if info.exclude:
            found[name] = value
        elif isinstance(value, BaseModel):
            inner = measurements(value)
            if inner:
                found[name] = inner
        elif isinstance(value, (list, tuple)):
            items = {str(i): m for i, v in enumerate(value) if isinstance(v, BaseModel) and (m := measurements(v))}
            if items:
                found[name] = items
        elif isinstance(value, dict):
            items = {str(k): m for k, v in value.items() if isinstance(v, BaseModel) and (m := measurements(v))}
            if items:
                found[name] = items
    return found


class ResultBase(BaseModel):
    """Fields every result has; each command's result model extends this class."""

    schema_: str = Field(alias="schema")
    status: Status
    notes: list[str] = Field(default_factory=list)
    stats: Any = None
    verification: Verification

    model_config = {"populate_by_name": True}

    def finalize(self) -> "ResultBase":
        """Make ``status`` honest: a successful status whose verification failed becomes
        ``unverified`` (with a note naming the failed checks). Returns ``self``."""
        if self.status in SUCCESS and not self.verification.passed:
            failed = ", ".join(c.name for c in self.verification.checks if not c.passed) or "verification"
            self.notes.append(f"status {self.status!r} withheld: failed check(s): {failed}")
            self.status = "unverified"
        return self
