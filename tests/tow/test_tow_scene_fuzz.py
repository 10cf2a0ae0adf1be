"""Fuzz of tow scene files through the library loader: random mutations of the bundled scenes
(NaN, Inf, huge, negative, wrong types, missing keys, truncated files) give InputError or a valid
scene, never another exception."""

from __future__ import annotations

import copy
import math
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from topocli.errors import InputError
from topocli.tow.aerial_model import AerialScene
from topocli.tow.ground_model import GroundScene
from topocli.tow.scene import load_scene

MAPS = Path(__file__).parents[2] / "maps" / "tow"
SCENES = sorted(MAPS.glob("*.yaml"))
TMP = Path(tempfile.mkdtemp(prefix="tow-fuzz-"))

ODD = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 1e-308, 0, -1, -0.5, 2**63, "x", "", None,
                       True, [], {}, [1.0], [1.0, 2.0, 3.0, 4.0], {"a": 1}, [[0, 0], [1, 1], [1, 0], [0, 1]]])


def _leaves(node, path=()):  # noqa: ANN001, ANN202
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, path + (i,))
    yield path


def _mutate(data, draw):  # noqa: ANN001, ANN202
    data = copy.deepcopy(data)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _leaves(data) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = data
        for k in path[:-1]:
            parent = parent[k]
        if draw(st.booleans()) and isinstance(parent, dict):
            del parent[path[-1]]
        else:
            parent[path[-1]] = copy.deepcopy(draw(ODD))
    return data


@st.composite
def scene_texts(draw):  # noqa: ANN001, ANN202
    path = draw(st.sampled_from(SCENES))
    data = yaml.safe_load(path.read_text())
    text = yaml.safe_dump(_mutate(data, draw))
    if draw(st.integers(0, 9)) == 0:  # a truncated file
        text = text[: draw(st.integers(0, len(text)))]
    model = AerialScene if path.name.startswith("aerial") else GroundScene
    return text, model


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene_texts())
def test_mutated_scenes_load_or_give_input_error(case) -> None:  # noqa: ANN001
    text, model = case
    f = TMP / "scene.yaml"
    f.write_text(text)
    try:
        scene = load_scene(f, model)
    except InputError as err:
        assert err.file == str(f) and err.message
        return
    assert isinstance(scene, model)
    # a scene that loads is usable: every number in it is finite
    for value in _numbers(scene.model_dump()):
        assert math.isfinite(value)


def _numbers(node):  # noqa: ANN001, ANN202
    if isinstance(node, bool):
        return
    if isinstance(node, (int, float)):
        yield float(node)
    elif isinstance(node, dict):
        for v in node.values():
            yield from _numbers(v)
    elif isinstance(node, (list, tuple)):
        for v in node:
            yield from _numbers(v)
