"""Reading tow scene files (the one reader of `tow ground` and `tow aerial` scenes).

A scene file is YAML (JSON is YAML too) validated by a pydantic scene model
(``GroundScene`` or ``AerialScene``). Every coordinate is finite (the models' ``Finite``
floats), and every obstacle goes through the world package's one geometry validator
(``topocli.world.geometry.check_polygon`` / ``check_point``), so a bow-tie polygon, a NaN
vertex or a degenerate ring is refused exactly as in a world file.
"""

from __future__ import annotations

from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel, ValidationError

from topocli.errors import InputError, from_validation
from topocli.world.geometry import check_point, check_polygon
from topocli.world.model import DiskObstacle, Obstacle

M = TypeVar("M", bound=BaseModel)


def check_scene_obstacles(obstacles: list[Obstacle], *, file: str | None = None) -> None:
    """Refuse degenerate obstacle geometry in a scene (NaN/Inf, bow-ties, zero area).

    Raises
    ------
    InputError
        Naming ``obstacles.{i}.points`` (or ``.holes.{k}``, ``.center``).
    """
    for i, ob in enumerate(obstacles):
        if isinstance(ob, DiskObstacle):
            check_point(ob.center, file=file, field=f"obstacles.{i}.center")
        else:
            check_polygon(ob.points, file=file, field=f"obstacles.{i}.points", holes=ob.holes)


def load_scene(path: Path, model: type[M]) -> M:
    """Read a YAML (or JSON) scene file into ``model``.

    Parameters
    ----------
    path
        The scene file.
    model
        The pydantic scene model.

    Returns
    -------
    M
        The validated scene.

    Raises
    ------
    InputError
        Missing or unreadable file, bad YAML, or a scene that fails validation (naming the
        dotted field path).
    """
    import yaml

    path = Path(path)
    if not path.is_file():
        raise InputError("scene file not found", file=str(path), hint="give the path of a YAML scene")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the scene: {exc}", file=str(path)) from None
    except yaml.YAMLError as exc:
        raise InputError(f"not valid YAML: {exc}".replace("\n", " "), file=str(path)) from None
    if not isinstance(data, dict):
        raise InputError("a scene must be a mapping of fields", file=str(path),
                         hint="see maps/tow/*.yaml for examples")
    try:
        scene = model.model_validate(data)
    except InputError as err:  # raised by a model validator through the geometry validator
        raise err.with_file(str(path)) from None
    except ValidationError as exc:
        raise from_validation(exc, file=str(path), what="scene") from None
    except (ValueError, TypeError, ArithmeticError) as exc:  # a validator's arithmetic on odd values
        raise InputError(f"invalid scene ({exc})", file=str(path)) from None
    return scene
