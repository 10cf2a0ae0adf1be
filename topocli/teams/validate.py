"""What `separate --teams` refuses about a world (exit 2, nothing written): objects that are not
red or blue disks, baskets that overlap an object or each other or hold no disk, a cable too
short for any workspace. Ids and basket pairs are checked by the world model itself."""

from __future__ import annotations

from shapely.geometry import Point, Polygon

from topocli.errors import InputError
from topocli.teams.frame import Frame
from topocli.teams.transport import basket_slots
from topocli.teams.workspace import side_length
from topocli.world.model import DiskObstacle, World


def check_teams_world(world: World, margin: float) -> None:
    """Raise ``InputError`` (naming the field) for the first thing `--teams` cannot work with."""
    if not world.teams:
        raise InputError("the world has no teams", field="teams",
                         hint="add teams: [{id, robots: [[x, y], [x, y]], cable_length, baskets: [red, blue]}]")
    radii = []
    disks = []
    for i, ob in enumerate(world.obstacles):
        if not isinstance(ob, DiskObstacle) or ob.kind not in ("red", "blue"):
            raise InputError("every object of --teams is a red or blue disk", field=f"obstacles.{i}",
                             hint="give it type: disk and kind: red or blue")
        radii.append(ob.radius)
        disks.append(Point(ob.center).buffer(ob.radius, 64))
    shapes = []
    for i, b in enumerate(world.baskets):
        poly = Polygon(b.polygon)
        if not poly.is_valid or poly.area <= 0:
            raise InputError(f"basket {b.id!r} is not a simple polygon", field=f"baskets.{i}.polygon",
                             hint="give its outline without self-crossings")
        for j, d in enumerate(disks):
            if poly.intersects(d):
                raise InputError(f"basket {b.id!r} overlaps object {world.obstacles[j].id!r}",
                                 field=f"baskets.{i}.polygon", hint="move the basket off the objects")
        for k, other in enumerate(shapes):
            if poly.intersects(other):
                raise InputError(f"baskets {world.baskets[k].id!r} and {b.id!r} overlap",
                                 field=f"baskets.{i}.polygon", hint="give each basket its own area")
        shapes.append(poly)
        if radii and not basket_slots(b.polygon, max(radii), Frame(0)):
            raise InputError(f"basket {b.id!r} cannot hold an object of radius {max(radii):g}",
                             field=f"baskets.{i}.polygon", hint="make the basket larger")
    need = 2.0 * (max(radii, default=0.0) + margin)
    for i, t in enumerate(world.teams):
        if side_length(t.cable_length) < need:
            raise InputError(f"team {t.id!r}: a cable of {t.cable_length:g} m gives a workspace side of "
                             f"{side_length(t.cable_length):.3g} m (sqrt(2) l <= L), too short to hold an "
                             f"object with its margin ({need:.3g} m)", field=f"teams.{i}.cable_length",
                             hint=f"give a cable of at least {need * 2 ** 0.5:.3g} m or a smaller --margin")
