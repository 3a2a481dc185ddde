"""The benchmark suite's instances: names, versions, categories, descriptions, best-known values."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources

from . import _builders as b

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable
    from typing import Any

    from pymoo.core.problem import Problem

__all__ = ["SuiteInstance", "benchmark_suite", "get_instance", "list_instances", "SUITE_VERSION",
           "CATEGORIES", "best_known_data", "is_suite_name"]

#: version of the suite as a whole (the set of instances); each instance has its own version
SUITE_VERSION = "2026.12"
#: the categories, in the order the docs and reports list them
CATEGORIES = ("paper", "design", "noisy", "mismatch", "scalable", "multi-objective")
_PREFIX = "suite-"


@dataclass(frozen=True)
class SuiteInstance:
    """One benchmark instance.

    Attributes
    ----------
    name : str
        Registry name, accepted by ``fm.get_problem`` (with or without ``"@<version>"``).
    version : str
        Instance version: bumped whenever its problem changes (target, box, model, objective),
        so that a result cited as ``name@version`` can always be compared.
    category : str
        One of :data:`CATEGORIES`.
    description : str
        What the instance tests, in one paragraph.
    degenerate : bool
        True for the paper's instances: their optimum is reachable (error 0) on a set of
        equivalent designs, so they rank algorithms poorly (kept for reproduction).
    """

    name: str
    version: str
    category: str
    description: str
    build: Callable[[], Problem] = field(repr=False, compare=False)
    degenerate: bool = False

    @property
    def id(self) -> str:
        """``"name@version"``: how to cite the instance."""
        return f"{self.name}@{self.version}"

    @property
    def problem(self) -> Problem:
        """The pymoo problem (built on first access and cached per process)."""
        return _problem(self.name)

    @property
    def n_var(self) -> int:
        """Number of design variables."""
        return int(self.problem.n_var)

    @property
    def n_obj(self) -> int:
        """Number of objectives."""
        return int(self.problem.n_obj)

    @property
    def best_known(self) -> Any:
        """Best known objective value (single objective, float); for a multi-objective instance
        a dict ``{"front": (k, n_obj) list, "ref_point": list, "hypervolume": float}``.
        Provenance in :meth:`provenance`; ``None`` when not computed yet."""
        entry = best_known_data()["instances"].get(self.name)
        if entry is None or entry.get("version") != self.version:
            return None
        if self.n_obj == 1:
            return float(entry["f"])
        return {"front": entry["front"], "ref_point": entry["ref_point"], "hypervolume": entry["hypervolume"]}

    def provenance(self) -> dict[str, Any] | None:
        """How the best-known value was obtained: algorithm, evaluations, seed, package versions,
        date (the stored entry of ``data/suite_best_known.json``)."""
        entry = best_known_data()["instances"].get(self.name)
        return None if entry is None else dict(entry)


def _i(name, version, category, description, build, degenerate=False):
    return SuiteInstance(_PREFIX + name, version, category, " ".join(description.split()), build, degenerate)


_INSTANCES = [
    _i("paper-sc-velocity", "1", "paper", """The paper's slider velocity synthesis (Eq. 27, Table I
       target, Table II box, the paper's linear model): reachable and degenerate, the velocity
       depends on l2 and l3 only, so four of six variables are free and DE, PSO and AC reach 0
       in every run; kept to reproduce the paper.""", lambda: b.paper("slider-crank-velocity"), True),
    _i("paper-sc-displacement", "1", "paper", """The paper's rod-deflection synthesis (Eq. 28):
       reachable (the target is inside the box) with a 3-D set of exact optima (only l2, l3 and
       E h^2 / rho are identifiable).""", lambda: b.paper("slider-crank-displacement"), True),
    _i("paper-sc-combined", "1", "paper", """The paper's combined synthesis (Eq. 29, weights 0.4,
       0.3, 0.3): the target design is inside the box, the error has a 3-D set of zeros.""",
       lambda: b.paper("slider-crank-combined"), True),
    _i("paper-fb-combined", "1", "paper", """The paper's four-bar combined synthesis (four
       lengths, Table III box, Table III target inside it): reachable, error 0.""",
       lambda: b.paper("four-bar-combined"), True),
    _i("design-sc-error", "1", "design", """The slider-crank design problem: crank and rod lengths,
       a catalogue material (continuous encoding, floor of the material column) and the rod
       section, Eq. 29 against the full-model Table I target on 8 elements, with stress, fatigue,
       buckling and frequency constraints: mixed-variable, constrained, a unique answer.""",
       lambda: b.design("slider-crank-design")),
    _i("design-sc-lightest", "1", "design", """The lightest slider-crank rod that matches the
       slider's motion to 1e-3 under the design constraints: minimise the rod mass (kg) with the
       error as a constraint; the optimum lies on the boundary of the feasible set (magnesium,
       buckling-limited).""", lambda: b.design("slider-crank-lightest")),
    _i("noisy-sc-1pct", "1", "noisy", """Eq. 29 against the Table I responses with seeded Gaussian
       noise of standard deviation 1 % of each response's range (signal-to-noise ratio about 30
       in RMS): the optimum error is positive and its location shifts with the noise.""",
       lambda: b.noisy(0.01)),
    _i("noisy-sc-3pct", "1", "noisy", """As noisy-sc-1pct with noise of 3 % of the range (SNR
       about 10).""", lambda: b.noisy(0.03)),
    _i("noisy-sc-10pct", "1", "noisy", """As noisy-sc-1pct with noise of 10 % of the range (SNR
       about 3): a rugged error surface dominated by the noise floor.""", lambda: b.noisy(0.10)),
    _i("mismatch-sc-outside", "1", "mismatch", """Eq. 29 against a reference design outside the
       box (crank 90 mm against an upper bound of 80, a 0.8 mm rod whose E h^2 / rho lies below
       the box's): the optimum sits on the boundary and its error is positive.""",
       lambda: b.outside()),
    _i("mismatch-sc-model", "1", "mismatch", """Eq. 29 against the Table I design simulated with the
       full model (elastic slider, geometric stiffness, rotating-frame term) and fitted with the
       paper's linear model and kinematic slider: the model cannot reproduce its target.""",
       lambda: b.model_mismatch()),
    _i("mismatch-fb-model", "1", "mismatch", """The four-bar's combined synthesis against the Table
       III design simulated with geometric stiffness and the rotating-frame term, fitted with the
       paper's linear model: positive optimum error in four variables.""",
       lambda: b.four_bar_model_mismatch()),
    _i("scalable-taper-4", "1", "scalable", """A tapered rod: l2, l3 and one thickness per rod
       element (4 elements, 6 variables), Eq. 29 against the uniform Table I rod plus 0.05 x the
       rod mass over Table I's: the lightest rod that keeps the deflection, thin at the pins;
       smooth and unique, the same physics as its 8- and 16-element versions.""",
       lambda: b.tapered(4)),
    _i("scalable-taper-8", "1", "scalable", """The tapered rod on 8 elements (10 variables).""",
       lambda: b.tapered(8)),
    _i("scalable-taper-16", "1", "scalable", """The tapered rod on 16 elements (18 variables).""",
       lambda: b.tapered(16)),
    _i("mo-sc-error-mass", "1", "multi-objective", """The designer's trade-off: Eq. 29's error
       against the rod mass (kg) for the slider-crank design problem (a catalogue material,
       strength constraints), a stored reference front and its hypervolume.""",
       lambda: b.design("slider-crank-error-mass")),
    _i("mo-sc-three-errors", "1", "multi-objective", """The three error terms (deflection, velocity,
       acceleration) as objectives against the full-model target fitted with the paper's model:
       the terms conflict, so the front is a surface, stored with its hypervolume.""",
       lambda: b.three_errors()),
]
_BY_NAME = {i.name: i for i in _INSTANCES}


def is_suite_name(name: str) -> bool:
    """Whether ``name`` (optionally ``name@version``) names a suite instance."""
    return isinstance(name, str) and name.split("@", 1)[0] in _BY_NAME


def get_instance(name: str) -> SuiteInstance:
    """The instance ``name`` or ``name@version`` (a wrong version is refused, naming the current).

    Examples
    --------
    >>> get_instance("suite-noisy-sc-3pct@1").category
    'noisy'
    """
    base, _, version = str(name).partition("@")
    inst = _BY_NAME.get(base)
    if inst is None:
        import difflib

        near = difflib.get_close_matches(base, list(_BY_NAME), n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise ValueError(f"unknown suite instance {name!r}{hint}; see flexmech_problems.list_instances()")
    if version and version != inst.version:
        raise ValueError(f"{base}: version {version!r} is not available; this package has version "
                         f"{inst.version!r} ({inst.id})")
    return inst


def list_instances(category: str | None = None) -> list[str]:
    """Instance names, in suite order, optionally of one category (:data:`CATEGORIES`)."""
    if category is not None and category not in CATEGORIES:
        raise ValueError(f"category must be one of {', '.join(CATEGORIES)}; got {category!r}")
    return [i.name for i in _INSTANCES if category is None or i.category == category]


def benchmark_suite(category: str | None = None) -> list[SuiteInstance]:
    """The benchmark suite: every instance (or those of one category), in suite order.

    Parameters
    ----------
    category : str, optional
        One of :data:`CATEGORIES`.

    Returns
    -------
    list of SuiteInstance
        Each with ``name``, ``version``, ``id`` (``name@version``), ``category``,
        ``description``, ``problem`` (a pymoo problem, the same as ``fm.get_problem(name)``),
        ``n_var``, ``best_known`` (objective value; for a multi-objective instance the reference
        front and its hypervolume reference point) and ``provenance()``.

    Examples
    --------
    >>> import flexmech_problems as fm
    >>> suite = fm.benchmark_suite()
    >>> len(suite), sorted({i.category for i in suite}) == sorted(fm.suite.CATEGORIES)
    (17, True)
    """
    return [_BY_NAME[n] for n in list_instances(category)]


@lru_cache(maxsize=None)
def _problem(name: str) -> Problem:
    return _BY_NAME[name].build()


@lru_cache(maxsize=1)
def best_known_data() -> dict:
    """The stored best-known values with their provenance (``data/suite_best_known.json``)."""
    path = resources.files("flexmech_problems.data").joinpath("suite_best_known.json")
    if not path.is_file():
        return {"instances": {}}
    return json.loads(path.read_text())
