"""The declared description of a planar linkage: ground pivots, a driven crank, Assur dyads.

A linkage is built joint by joint, each from joints already placed (this is its dyad
decomposition, so every joint has a closed-form position):

* :class:`Ground` a fixed pivot ``(x, y)``;
* :class:`Crank` a rigid crank from a ground pivot, turning at the constant rate ``omega`` from
  the angle ``phase`` at ``t = 0``;
* :class:`RRR` two links (``first -> joint`` and ``second -> joint``) meeting at a pin; branch
  ``"left"`` puts the joint on the left of the directed line ``first -> second`` (the package's
  open four-bar keeps ``C`` on the left of ``B -> D``), ``"right"`` on its right;
* :class:`RRP` a link from ``first`` to a slider on a straight ground guide through a ground pivot
  at the angle ``guide_angle`` (degrees); branch ``"ahead"`` puts the slider ahead of the foot of
  the perpendicular from ``first`` along the guide's direction, ``"behind"`` behind it. The slider
  carries the point mass ``slider_mass`` (kg).

A dimension (a length, a coordinate, a link's density, modulus or section) is a number in the
paper's units (mm, kg/m^3, Pa, mm) or the name of a design :class:`Variable`, which maps it onto
the design vector. Several links may share a joint (compound joints: a dyad may hang from any
joint already placed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["Variable", "Ground", "Crank", "RRR", "RRP", "Link", "Linkage", "KINDS"]

#: the kinds of design variable and their unit (design vectors are in the paper's units)
KINDS = {"length": "mm", "coordinate": "mm", "density": "kg/m^3", "modulus": "Pa", "section": "mm"}

Value = float | str  # a number in the variable's unit, or the name of a design variable


@dataclass(frozen=True, kw_only=True)
class Variable:
    """A design variable: ``name``, ``kind`` (see :data:`KINDS`, which fixes its unit) and optional
    bounds ``(low, high)`` in that unit (the box a synthesis searches)."""

    name: str
    kind: str = "length"
    bounds: tuple[float, float] | None = None
    description: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"variable {self.name!r}: kind = {self.kind!r} is not one of {', '.join(KINDS)}")
        if self.bounds is not None:
            lo, hi = (float(v) for v in self.bounds)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ValueError(f"variable {self.name!r}: bounds = {self.bounds!r} must be two finite "
                                 "numbers with low < high")
            if self.kind != "coordinate" and lo <= 0:
                raise ValueError(f"variable {self.name!r}: bounds = {self.bounds!r} must be > 0 (a {self.kind})")
            object.__setattr__(self, "bounds", (lo, hi))

    @property
    def unit(self) -> str:
        """The variable's unit, fixed by its kind (mm, kg/m^3 or Pa)."""
        return KINDS[self.kind]


@dataclass(frozen=True, kw_only=True)
class Ground:
    """A ground pivot at ``(x, y)`` (mm, numbers or coordinate variables)."""

    name: str
    x: Value = 0.0
    y: Value = 0.0


@dataclass(frozen=True, kw_only=True)
class Crank:
    """The driven crank: ``link`` from the ground pivot ``pivot`` to the joint ``joint``, of length
    ``length`` (mm), at the angle ``phase`` (rad) at ``t = 0``; rigid and massless (the motor
    holds its speed whatever the torque)."""

    joint: str
    pivot: str
    length: Value
    link: str = "crank"
    phase: float = 0.0


@dataclass(frozen=True, kw_only=True)
class RRR:
    """Two links meeting at ``joint``: ``first_link`` from ``first`` (length ``first_length``, mm)
    and ``second_link`` from ``second`` (``second_length``, mm); each link's chord frame points
    from its outer joint to ``joint``. ``branch``: ``"left"`` or ``"right"`` of ``first -> second``."""

    joint: str
    first: str
    second: str
    first_length: Value
    second_length: Value
    first_link: str
    second_link: str
    branch: str = "left"

    @property
    def links(self) -> tuple[str, str]:
        """The dyad's two links, first then second."""
        return (self.first_link, self.second_link)


@dataclass(frozen=True, kw_only=True)
class RRP:
    """A link ``link`` from ``first`` to the slider ``joint`` (length ``length``, mm) on a ground
    guide through the ground pivot ``guide`` at ``guide_angle`` degrees; the slider carries
    ``slider_mass`` kg. ``branch``: ``"ahead"`` or ``"behind"`` (see the module)."""

    joint: str
    first: str
    length: Value
    link: str
    guide: str
    guide_angle: float = 0.0
    branch: str = "ahead"
    slider_mass: float = 0.0

    @property
    def links(self) -> tuple[str]:
        """The dyad's one link."""
        return (self.link,)


@dataclass(frozen=True, kw_only=True)
class Link:
    """Material and section of a dyad link: ``flexible`` (beam elements) or rigid (its inertia
    only); ``rho`` (kg/m^3), ``E`` (Pa), ``h`` (in-plane thickness, mm), ``a`` (width, mm), each a
    number, a variable's name or ``None`` (the simulation's option of that name)."""

    name: str
    flexible: bool = True
    rho: Value | None = None
    E: Value | None = None
    h: Value | None = None
    a: Value | None = None


@dataclass(frozen=True, kw_only=True)
class Linkage:
    """A planar linkage of one driven crank and a sequence of Assur dyads.

    Parameters
    ----------
    name : str
    variables : tuple of Variable
        The design vector's columns, in order.
    grounds : tuple of Ground
    crank : Crank
    dyads : tuple of RRR or RRP
        In the order they are solved; each hangs from joints placed before it.
    links : tuple of Link
        Material and section of the dyad links (a dyad link not listed is flexible, with the
        simulation's material and section options).
    joint_force_correction : bool
        Feed the flexible links' elastic inertia back into the joint forces and axial loads when the
        model has geometric stiffness (the four-bar does; the slider-crank leaves it out, a change
        below 4e-4 there: docs/validation.md).
    joint_shortening : bool
        The default of :func:`simulate_linkage`'s option of that name (False: as the specialised
        simulators; the six-bar declares True).
    reference_designs : dict of str to tuple of float
        Named example designs, in the variables' units.
    description : str
    """

    name: str
    variables: tuple[Variable, ...]
    grounds: tuple[Ground, ...]
    crank: Crank
    dyads: tuple[RRR | RRP, ...]
    links: tuple[Link, ...] = ()
    joint_force_correction: bool = True
    joint_shortening: bool = False
    reference_designs: dict = field(default_factory=dict)
    description: str = ""

    def __post_init__(self):
        for attr in ("variables", "grounds", "dyads", "links"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))
        object.__setattr__(self, "reference_designs",
                           {str(k): tuple(float(v) for v in d) for k, d in dict(self.reference_designs).items()})
        _validate(self)

    # -- what the layers above read -------------------------------------------------------
    @property
    def variable_names(self) -> tuple[str, ...]:
        """The design vector's column names, in order."""
        return tuple(v.name for v in self.variables)

    @property
    def units(self) -> tuple[str, ...]:
        """The design vector's units, in order."""
        return tuple(v.unit for v in self.variables)

    @property
    def dyad_links(self) -> tuple[str, ...]:
        """Every link that has mass, in dyad order (the crank is driven and carries none)."""
        return tuple(name for d in self.dyads for name in d.links)

    def link(self, name: str) -> Link:
        """The declared material and section of a dyad link (a flexible link with the call's
        options when it is not declared)."""
        for lk in self.links:
            if lk.name == name:
                return lk
        return Link(name=name)

    @property
    def flexible_links(self) -> tuple[str, ...]:
        """The flexible dyad links, in dyad order (their modes come in this order)."""
        return tuple(n for n in self.dyad_links if self.link(n).flexible)

    @property
    def joints(self) -> tuple[str, ...]:
        """Every joint in the order it is placed: ground pivots, the crank pin, the dyads' joints."""
        return tuple(g.name for g in self.grounds) + (self.crank.joint,) + tuple(d.joint for d in self.dyads)

    @property
    def sliders(self) -> tuple[str, ...]:
        """The slider joints of the RRP dyads."""
        return tuple(d.joint for d in self.dyads if isinstance(d, RRP))

    def lengths(self, link: str) -> Value:
        """The length of a link as declared (number in mm or a variable's name)."""
        if link == self.crank.link:
            return self.crank.length
        for d in self.dyads:
            if isinstance(d, RRR) and link in d.links:
                return d.first_length if link == d.first_link else d.second_length
            if isinstance(d, RRP) and link == d.link:
                return d.length
        raise KeyError(link)

    def ends(self, link: str) -> tuple[str, str]:
        """``(start, end)`` joints of a link's chord frame."""
        if link == self.crank.link:
            return self.crank.pivot, self.crank.joint
        for d in self.dyads:
            if isinstance(d, RRR) and link in d.links:
                return (d.first if link == d.first_link else d.second), d.joint
            if isinstance(d, RRP) and link == d.link:
                return d.first, d.joint
        raise KeyError(link)


def _validate(lk: Linkage) -> None:
    where = f"linkage {lk.name!r}"
    names = [v.name for v in lk.variables]
    if len(set(names)) != len(names):
        raise ValueError(f"{where}: variable names must be unique; got {names}")
    kinds = {v.name: v.kind for v in lk.variables}
    used: set[str] = set()

    def value(v, what, allowed):
        if isinstance(v, str):
            if v not in kinds:
                raise ValueError(f"{where}: {what} = {v!r} names no design variable (variables: "
                                 f"{', '.join(names) or 'none'})")
            if kinds[v] not in allowed:
                raise ValueError(f"{where}: {what} = {v!r} is a {kinds[v]} variable; a {allowed[0]} is needed")
            used.add(v)
            return
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"{where}: {what} = {v!r} must be a finite number or a variable's name")
        if allowed[0] != "coordinate" and v <= 0:
            raise ValueError(f"{where}: {what} = {v!r} must be > 0")

    placed: list[str] = []

    def new_joint(name, what):
        if not isinstance(name, str) or not name:
            raise ValueError(f"{where}: {what} must be a non-empty name; got {name!r}")
        if name in placed:
            raise ValueError(f"{where}: joint {name!r} is placed twice ({what})")
        placed.append(name)

    def existing(name, what):
        if name not in placed:
            raise ValueError(f"{where}: {what} = {name!r} is no joint placed before it (placed: {', '.join(placed)})")

    if not lk.grounds:
        raise ValueError(f"{where}: at least one ground pivot is needed (the crank's)")
    grounds = set()
    for g in lk.grounds:
        new_joint(g.name, "a ground pivot's name")
        value(g.x, f"ground {g.name!r} x", ("coordinate", "length"))
        value(g.y, f"ground {g.name!r} y", ("coordinate", "length"))
        grounds.add(g.name)
    c = lk.crank
    if c.pivot not in grounds:
        raise ValueError(f"{where}: crank pivot = {c.pivot!r} is no ground pivot ({', '.join(sorted(grounds))})")
    value(c.length, "crank length", ("length",))
    if not math.isfinite(c.phase):
        raise ValueError(f"{where}: crank phase = {c.phase!r} must be finite (rad)")
    new_joint(c.joint, "the crank's joint")
    link_names = [c.link]
    if not lk.dyads:
        raise ValueError(f"{where}: at least one dyad is needed")
    for i, d in enumerate(lk.dyads):
        tag = f"dyad {i} ({d.joint!r})"
        if isinstance(d, RRR):
            existing(d.first, f"{tag} first")
            existing(d.second, f"{tag} second")
            if d.first == d.second:
                raise ValueError(f"{where}: {tag} first and second are the same joint {d.first!r}")
            if d.branch not in ("left", "right"):
                raise ValueError(f"{where}: {tag} branch = {d.branch!r} must be 'left' or 'right'")
            value(d.first_length, f"{tag} first_length", ("length",))
            value(d.second_length, f"{tag} second_length", ("length",))
        elif isinstance(d, RRP):
            existing(d.first, f"{tag} first")
            if d.guide not in grounds:
                raise ValueError(f"{where}: {tag} guide = {d.guide!r} is no ground pivot")
            if d.branch not in ("ahead", "behind"):
                raise ValueError(f"{where}: {tag} branch = {d.branch!r} must be 'ahead' or 'behind'")
            if not math.isfinite(d.guide_angle):
                raise ValueError(f"{where}: {tag} guide_angle = {d.guide_angle!r} must be finite (degrees)")
            if not (math.isfinite(d.slider_mass) and 0 <= d.slider_mass <= 1e6):
                raise ValueError(f"{where}: {tag} slider_mass = {d.slider_mass!r} kg must lie in [0, 1e6]")
            value(d.length, f"{tag} length", ("length",))
        else:
            raise ValueError(f"{where}: dyad {i} must be an RRR or an RRP; got {type(d).__name__}")
        new_joint(d.joint, f"{tag} joint")
        link_names += list(d.links)
    if len(set(link_names)) != len(link_names):
        raise ValueError(f"{where}: link names must be unique; got {link_names}")
    dyad_links = set(link_names[1:])
    for spec in lk.links:
        if spec.name not in dyad_links:
            raise ValueError(f"{where}: link {spec.name!r} is no dyad link ({', '.join(link_names[1:])})")
        for prop, kind in (("rho", "density"), ("E", "modulus"), ("h", "section"), ("a", "section")):
            v = getattr(spec, prop)
            if v is not None:
                value(v, f"link {spec.name!r} {prop}", (kind,))
    rigid = {spec.name for spec in lk.links if not spec.flexible}
    if dyad_links and dyad_links <= rigid:
        # the engine's responses are the flexible links' (modal) ones; a rigid linkage has none
        raise ValueError(f"{where}: every dyad link is rigid ({', '.join(link_names[1:])}); at least one must be "
                         f"flexible (flexible = true, the default)")
    unused = [n for n in names if n not in used]
    if unused:
        raise ValueError(f"{where}: design variables {unused} are used by no dimension")
    for key, design in lk.reference_designs.items():
        if len(design) != len(names):
            raise ValueError(f"{where}: reference design {key!r} has {len(design)} values; "
                             f"the variables are {names}")
