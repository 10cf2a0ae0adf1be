"""CLI fuzz: random bad (and good) options and argument strings for classes, signature, validate
and schema must give exit 0, 2 or 3, never 1, never a traceback, never a partial folder.

A few dozen cases per command in `make test`; `make test-slow` runs many more.
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from topocli.cli import app

ROOT = Path(__file__).resolve().parents[2]
WORLD = str(ROOT / "maps/two_blocks.yaml")
runner = CliRunner()

FAST, SLOW = 40, 400
SIZES = [pytest.param(FAST, id="fast"), pytest.param(SLOW, id="slow", marks=pytest.mark.slow)]

NUMBERS = st.sampled_from(["nan", "inf", "-inf", "0", "-1", "abc", "", "1e400", "1e-309", "0x10", "1",
                           "0.5", "3", "1e9", "-0"])
POINTS = st.sampled_from(["nan,1", "1", "1,2,3", "a,b", "", ",", "1e400,1", "3.5,3.5", "1,1", "9,9",
                          "11,1", "-1,5", " 2 , 2 ", "inf,inf", "1,1,"])
CLASSES = st.sampled_from(["", " ", "e", "r1+", "r9+", "[1,0]", "[1]", "[", "r0+", "rx", "1,-2",
                           "[1.5, 0]", "[true, 0]", "r1+ r1-", "()", "r1+r2+", "[0,0]", "r2- r1+"])
RESOLUTIONS = st.sampled_from(["nan", "inf", "0", "-1", "abc", "", "1e-309", "0.5", "0.25", "1e-5", "2"])

OPTION_VALUES = {
    "-k": st.sampled_from(["0", "-1", "x", "1", "3", "1e3", ""]),
    "--max-states": st.sampled_from(["0", "-5", "x", "1", "10", "5000", "1.5"]),
    "--max-cost": NUMBERS,
    "--class": CLASSES,
    "--exclude": CLASSES,
    "--start": POINTS,
    "--goal": POINTS,
    "--invariant": st.sampled_from(["homotopy", "homology", "", "knot"]),
    "--connectivity": st.sampled_from(["4", "8", "0", "6", "x"]),
    "--min-obstacle-area": NUMBERS,
    "--resolution": RESOLUTIONS,
}
FLAGS = ["--no-repeat", "--json", "--bogus", "--no-plot"]


def world_args(tmp: Path) -> st.SearchStrategy[str]:
    """A good world, a missing one, a folder, a non-world file, a truncated or garbled world."""
    text = Path(WORLD).read_text()
    cut = tmp / "cut.yaml"
    cut.write_text(text[: len(text) // 2])
    garbled = tmp / "garbled.yaml"
    garbled.write_text(text.replace("radius: 1.0", "radius: nan").replace("[3, 3]", "[3, 3, 3]"))
    return st.sampled_from([WORLD, WORLD, WORLD, str(tmp / "missing.yaml"), str(tmp), str(ROOT / "README.md"),
                            str(cut), str(garbled), ""])


def out_args(tmp: Path) -> st.SearchStrategy[list[str]]:
    """--out: new, a file, under a file, a non-empty folder, or not given (default runs/ root)."""
    a_file = tmp / "a_file"
    a_file.write_text("mine")
    full = tmp / "full"
    full.mkdir(exist_ok=True)
    (full / "keep.txt").write_text("mine")
    return st.sampled_from([["--out", str(tmp / "new")], ["--out", str(a_file)],
                            ["--out", str(a_file / "x")], ["--out", str(full)]])


def check(result, tmp: Path, out: Path | None) -> None:
    """The fuzz invariant."""
    assert result.exit_code in (0, 2, 3), (result.exit_code, result.output, result.exception)
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in result.output
    assert not [p for p in tmp.rglob(".tmp*")], "a partial folder was left behind"
    if out is not None and result.exit_code == 2 and out.name == "new":
        assert not out.exists(), "bad input wrote a folder"
    assert (tmp / "a_file").read_text() == "mine" and (tmp / "full" / "keep.txt").read_text() == "mine"


def fresh_tmp() -> Path:
    return Path(tempfile.mkdtemp(prefix="topocli-fuzz-"))


@pytest.mark.parametrize("examples", SIZES)
def test_fuzz_classes(examples):
    tmp = fresh_tmp()
    try:
        worlds, outs = world_args(tmp), out_args(tmp)

        @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
        @given(world=worlds, out=outs,
               opts=st.dictionaries(st.sampled_from(sorted(OPTION_VALUES)), st.none(), max_size=4),
               flags=st.lists(st.sampled_from(FLAGS), max_size=2, unique=True), data=st.data())
        def case(world, out, opts, flags, data):
            argv = ["classes", world, *out, "--max-states", "20000"]
            for name in opts:
                argv += [name, data.draw(OPTION_VALUES[name], label=name)]
            argv += flags
            new = tmp / "new"
            shutil.rmtree(new, ignore_errors=True)
            check(runner.invoke(app, argv), tmp, new if str(new) in argv else None)

        case()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-10, 20) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(
        st.sampled_from(["type", "coordinates", "geometry", "features", "x"]), inner, max_size=3),
    max_leaves=12)
PATHS = st.one_of(
    JSON_VALUES,
    st.lists(st.lists(st.floats(-2, 12) | st.sampled_from([math.nan, math.inf]), min_size=1, max_size=3),
             max_size=6),
    st.lists(st.lists(st.sampled_from([0, 1, 3, 3.75, 4.5, 5, 6.5, 9, 10, 11]), min_size=2, max_size=2),
             min_size=2, max_size=6).map(lambda c: {"type": "LineString", "coordinates": c}),
)


@pytest.mark.parametrize("examples", SIZES)
def test_fuzz_signature(examples):
    tmp = fresh_tmp()
    try:
        worlds = world_args(tmp)
        out_args(tmp)

        @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
        @given(world=worlds, path=PATHS, raw=st.booleans(), as_json=st.booleans())
        def case(world, path, raw, as_json):
            file = tmp / "path.json"
            file.write_text(json.dumps(path) if not raw else json.dumps(path)[: max(1, len(json.dumps(path)) // 2)])
            argv = ["signature", world, "--path", str(file)] + (["--json"] if as_json else [])
            check(runner.invoke(app, argv), tmp, None)

        case()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


@pytest.mark.parametrize("examples", SIZES)
def test_fuzz_validate(examples):
    tmp = fresh_tmp()
    try:
        worlds = world_args(tmp)
        out_args(tmp)
        values = {"--resolution": RESOLUTIONS, "--min-obstacle-area": NUMBERS, "--start": POINTS,
                  "--goal": POINTS}

        @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
        @given(world=worlds, opts=st.dictionaries(st.sampled_from(sorted(values)), st.none(), max_size=3),
               data=st.data())
        def case(world, opts, data):
            argv = ["validate", world]
            for name in opts:
                argv += [name, data.draw(values[name], label=name)]
            check(runner.invoke(app, argv), tmp, None)

        case()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


@pytest.mark.parametrize("examples", [pytest.param(15, id="fast"),
                                      pytest.param(100, id="slow", marks=pytest.mark.slow)])
def test_fuzz_schema(examples):
    tmp = fresh_tmp()
    try:
        outs = out_args(tmp)

        @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
        @given(out=outs, force=st.booleans(), extra=st.sampled_from([[], ["--bogus"], ["x"]]))
        def case(out, force, extra):
            argv = ["schema", *out] + (["--force"] if force else []) + extra
            check(runner.invoke(app, argv), tmp, None)

        case()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
