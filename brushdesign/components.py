"""The components catalogue (``components.yaml``) and the choice of defaults.

The catalogue lists bought parts: eccentric rotating mass (ERM) motors,
batteries, controller boards with radio and micro servos, each with the
datasheet or product page its numbers come from.  A spec names them under
``components`` or gives sizes and masses inline; a spec that names none gets
defaults chosen for its size and layout (:func:`resolve`):

* **motor**: the catalogue motor of the spec's motor shape whose diameter and
  length are closest to ``motor.diameter`` and ``motor.length``;
* **battery**: ``single`` layout: the largest coin cell whose diameter fits
  beside the motor on the body; otherwise the largest LiPo pouch cell that fits
  the body's bay (or the body footprint for ``holonomic``);
* **board**: none for ``single`` (the motor runs off the cell); otherwise the
  smallest board with radio (the paper's robots are driven over Wi-Fi);
* **servo**: three SG90-class micro servos for ``holonomic``, none otherwise.

>>> sorted(catalogue())
['batteries', 'boards', 'motors', 'servos']
>>> catalogue()["batteries"]["cr2032"].mass
0.0029
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

import yaml

from brushdesign.errors import SpecError
from brushdesign.spec.model import Component, Components
from brushdesign.spec.units import parse_quantity

#: Catalogue section of each component kind.
SECTIONS = {"motor": "motors", "battery": "batteries", "board": "boards", "servo": "servos"}
#: Fields read as quantities (dimension), the rest are kept as text.
_QUANTITIES = {
    "diameter": "length",
    "length": "length",
    "mass": "mass",
    "rated_speed": "angular_velocity",
    "unbalance": "unbalance",
    "flange_height": "length",
    "shaft_offset": "length",
    "speed": "angular_velocity",
}
_LISTS = {"size": "length", "flange": "length"}


def _component(kind: str, name: str, raw: dict, where: str) -> Component:
    """One component from its raw catalogue or inline entry (SI)."""
    if not isinstance(raw, dict):
        raise SpecError("expected a mapping of the component's figures", path=where)
    values: dict[str, object] = {}
    for key, value in raw.items():
        try:
            if value is None:
                values[key] = None
            elif key in _QUANTITIES:
                values[key] = parse_quantity(value, _QUANTITIES[key])
            elif key in _LISTS:
                if not isinstance(value, list) or len(value) != 3:
                    raise SpecError("expected [length, width, height]", path=f"{where}.{key}")
                values[key] = tuple(parse_quantity(v, _LISTS[key]) for v in value)
            elif key == "price_usd":
                values[key] = float(value)
            else:
                values[key] = str(value)
        except (ValueError, TypeError) as exc:
            raise SpecError(str(exc), path=f"{where}.{key}") from None
    if not isinstance(values.get("mass"), float) or not values["mass"] > 0:  # type: ignore[operator]
        raise SpecError("needs a positive mass", path=f"{where}.mass")
    shape = str(values.pop("shape", "box"))
    if shape not in ("box", "coin", "cylinder"):
        raise SpecError(f"shape {shape!r} is not one of box, coin, cylinder", path=f"{where}.shape")
    if "size" in values and values["size"] is not None:
        size = values.pop("size")
    elif values.get("diameter") and values.get("length"):
        d, length = values.pop("diameter"), values.pop("length")
        size = (length, d, d)
        shape = shape if shape != "box" else "cylinder"
    else:
        raise SpecError("needs size: [length, width, height] or diameter and length", path=where)
    if not all(float(v) > 0 for v in size):  # type: ignore[union-attr]
        raise SpecError("sizes must be positive", path=where)
    mass = values.pop("mass")
    price = values.pop("price_usd", None)
    source = str(values.pop("source", "given in the spec"))
    return Component(
        name=name,
        kind=kind,
        mass=float(mass),
        size=tuple(size),  # type: ignore[arg-type]
        shape=shape,
        price_usd=price,
        source=source,  # type: ignore[arg-type]
        data=tuple(sorted(values.items())),
    )


@lru_cache(maxsize=1)
def catalogue() -> dict[str, dict[str, Component]]:
    """Every catalogue entry, by section (``motors``, ...) and name."""
    text = resources.files("brushdesign").joinpath("components.yaml").read_text("utf-8")
    raw = yaml.safe_load(text)
    out: dict[str, dict[str, Component]] = {}
    for kind, section in SECTIONS.items():
        out[section] = {
            name: _component(kind, name, entry, f"components.yaml:{section}.{name}")
            for name, entry in raw[section].items()
        }
    return out


def lookup(kind: str, raw: object, path: str) -> Component:
    """A component a spec names (catalogue name) or gives inline (mapping)."""
    entries = catalogue()[SECTIONS[kind]]
    if isinstance(raw, str):
        if raw not in entries:
            import difflib

            hint = difflib.get_close_matches(raw, list(entries), n=1)
            extra = f"; did you mean {hint[0]!r}?" if hint else ""
            raise SpecError(
                f"unknown {kind} {raw!r}{extra} (catalogue: {', '.join(entries)})", path=path
            )
        return entries[raw]
    if isinstance(raw, dict):
        name = str(raw.get("name", "custom"))
        return _component(kind, name, {k: v for k, v in raw.items() if k != "name"}, path)
    raise SpecError("expected a catalogue name or a mapping with mass and size", path=path)


def _closest_motor(shape: str, diameter: float, length: float) -> Component:
    motors = [m for m in catalogue()["motors"].values() if m.shape == shape]
    return min(motors, key=lambda m: (abs(m.size[1] - diameter) + abs(m.size[0] - length), m.name))


def _footprint(component: Component) -> tuple[float, float]:
    """``(length, width)`` the component covers lying flat [m]."""
    if component.shape == "coin":
        return component.size[1], component.size[1]
    return component.size[0], component.size[1]


def fits(component: Component, length: float, width: float) -> bool:
    """Whether the component lies flat in a ``length x width`` area (either way round)."""
    a, b = _footprint(component)
    return (a <= length and b <= width) or (b <= length and a <= width)


def resolve(spec, bay: tuple[float, float] | None = None) -> Components:  # noqa: ANN001
    """The components of a spec: the ones it gives, defaults for the rest.

    Parameters
    ----------
    spec : Spec
    bay : (length, width) [m] or None
        Room the body leaves for the battery and board (the layout's bay);
        None: the body footprint.
    """
    from brushdesign.cad.rules import body_wall

    given = spec.components
    layout = spec.robot.layout
    body = spec.robot.body
    motor = given.motor or _closest_motor(spec.motor.shape, spec.motor.diameter, spec.motor.length)
    if bay is None and layout == "differential" and spec.robot.track_width is not None:
        track = spec.robot.track_width
        track = getattr(track, "max", track)
        wall = body_wall(spec.cad.min_wall)
        bay = (
            body.length - 2 * wall,
            float(track) - motor.size[1] - 2 * spec.cad.clearance - 2 * wall,
        )
    room = bay or (body.length, body.width)
    battery = given.battery
    if battery is None:
        cells = catalogue()["batteries"].values()
        if layout == "single":
            wall, gap = body_wall(spec.cad.min_wall), 2.0 * spec.cad.clearance
            along = motor.size[0]  # the axle along x: a cylinder's length, a coin's thickness
            beside = (room[0] - along - 3 * wall - 2 * gap, room[1] - 2 * wall - gap)
            candidates = [c for c in cells if c.shape == "coin" and fits(c, *beside)]
            fallback = min((c for c in cells if c.shape == "coin"), key=lambda c: c.mass)
        else:
            candidates = [c for c in cells if c.shape == "box" and fits(c, *room)]
            fallback = min((c for c in cells if c.shape == "box"), key=lambda c: c.mass)
        battery = max(candidates, key=lambda c: (c.mass, c.name)) if candidates else fallback
    board = given.board
    if board is None and layout != "single":
        boards = catalogue()["boards"].values()
        fitting = [b for b in boards if fits(b, *room)] or list(boards)
        board = min(fitting, key=lambda b: (b.size[0] * b.size[1] * b.size[2], b.name))
    servo = given.servo
    if servo is None and layout == "holonomic":
        servo = catalogue()["servos"]["sg90"]
    return Components(motor=motor, battery=battery, board=board, servo=servo)


def quantities(spec) -> dict[str, int]:  # noqa: ANN001
    """How many of each component kind one robot of the spec's layout carries."""
    sets = spec.robot.brush_sets
    return {
        "motor": sets,
        "battery": 1,
        "board": 1,
        "servo": 3 if spec.robot.layout == "holonomic" else 0,
    }


#: Fraction of the body box taken as printed material by the first mass guess.
PROVISIONAL_FILL = 0.35


def components_mass(spec, components: Components | None = None) -> float:  # noqa: ANN001
    """Mass of the bought parts of one robot [kg]."""
    chosen = components or resolve(spec)
    counts = quantities(spec)
    return sum(
        counts[kind] * part.mass for kind in SECTIONS if (part := getattr(chosen, kind)) is not None
    )


def provisional_mass(spec) -> float:  # noqa: ANN001
    """First guess of a robot's mass [kg] when the spec leaves ``robot.mass`` out.

    The components plus ``PROVISIONAL_FILL`` of the body box in print material;
    ``optimize`` replaces it by the built mass (mass closure).
    """
    body = spec.robot.body
    printed = PROVISIONAL_FILL * body.length * body.width * body.height * spec.cad.density
    return components_mass(spec) + printed
