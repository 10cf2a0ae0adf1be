"""The sweep file: a pydantic model (JSON Schema ``schemas/batch-sweep.json``).

```yaml
name: movingai-k
jobs:
  - command: classes
    worlds: ["maps/real/movingai/*.map"]      # paths or globs, relative to the sweep file
    scen: null                                # or a .scen file (glob): one run per row
    options: {k: [1, 5, 20], connectivity: 8} # a list is swept: the product of all lists
    seeds: null                               # or [0, 1, 2]: --seed, for commands that take one
```
"""

from __future__ import annotations

import re
from typing import Any, Union

from pydantic import BaseModel, ConfigDict, Field, field_validator

OptionValue = Union[str, int, float, bool, None, list[Any]]


class ScenSelect(BaseModel):
    """A MovingAI ``.scen`` file and which of its rows to run."""

    model_config = ConfigDict(extra="forbid")

    file: str = Field(description="the .scen file (path or glob, relative to the sweep file)")
    buckets: tuple[int, int] | None = Field(None, description="inclusive bucket range [lo, hi]")
    sample: int | None = Field(None, ge=1, description="run this many rows, drawn with `sample_seed`")
    sample_seed: int = Field(0, description="seed of the row sample (recorded in the sweep manifest)")


class JobSpec(BaseModel):
    """One entry of ``jobs``: a subcommand over worlds with a product of options."""

    model_config = ConfigDict(extra="forbid")

    command: str = Field(description="subcommand: classes, plan-trajectory, separate, 'tow ground', "
                                     "'tow aerial', ... (any topocli subcommand that writes a run folder)")
    worlds: list[str] = Field(default_factory=list, description="world/scene files or globs; with `scen`, "
                              "optional (the map named in each row, beside the .scen file)")
    scen: Union[str, ScenSelect, None] = Field(None, description="a MovingAI .scen file: one run per row "
                                               "(--start and --goal from the row)")
    options: dict[str, OptionValue] = Field(default_factory=dict, description="option name (as on the "
                                            "command line, without dashes) -> value; a list is swept")
    seeds: list[int] | None = Field(None, description="values of --seed to sweep")

    @field_validator("command")
    @classmethod
    def _words(cls, value: str) -> str:
        return re.sub(r"\s+", " ", value.strip())


class Sweep(BaseModel):
    """A sweep file: a name and a list of jobs."""

    model_config = ConfigDict(extra="forbid")

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9._-]*$", description="names the batch folder")
    jobs: list[JobSpec] = Field(min_length=1)
