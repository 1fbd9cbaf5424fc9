"""Contact strategies: which model a patch gets, with its settings.

A strategy is data: ``Strategy(name, model, thresholds=None, gap="asymmetric", dx_mm=None,
cells=24, tangential=None, grid_cells=None)``. ``model`` is one of the contact API's models
("hertz-fastsim", "kp", "exact") or "auto" (the nonellipticity switch) with the switch's
thresholds (t1, w1, t2, w2; None = the calibrated ones in models/switch/thresholds.json).
``gap`` is the gap grid of KP and the exact solver on wheel-rail points, ``dx_mm`` their
element size [mm] (None: sized from each patch, the contact API's default), ``cells`` the
elements per side on the Hertzian bank's patches, ``tangential`` the tangential model of the
Hertz and KP tiers (wrdyn.contact.tangential: "fastsim", "fastsim-elliptic", "fastsim-slope",
"fastsim-l-slip", "fastsim-blend", "fastrip", "carter-strips", "carter-strips-table", or
"hertz-model/kp-model"; None: the contact
API's default, which for auto is the switch's calibrated choice), ``grid_cells`` the elements
per side of the automatic KP / exact grids on wheel-rail points (None: 40 / 28, for auto the
calibrated resolution).

Built in: hertz-fastsim, kp, exact, auto, and the tangential variants of the two fast tiers
(hertz-fastsim-elliptic, hertz-fastsim-slope, hertz-fastsim-l-slip, hertz-fastsim-blend,
hertz-fastrip, hertz-carter-strips, hertz-carter-strips-table, kp-fastrip, kp-carter-strips,
kp-fastsim-blend), the switch's middle-tier candidates (kp-fastrip-24,
kp-carter-strips-table-24: nonelliptic gap, 24 cells) and
coarse exact grids (exact-16, exact-20 cells per side). More from a TOML file (``load_toml``)::

    [[strategy]]
    name = "auto-wide-kp"
    model = "auto"
    thresholds = [0.03, 0.005, 0.2, 0.02]     # t1, w1, t2, w2

    [[strategy]]
    name = "exact-coarse"
    model = "exact"
    dx_mm = 0.8

    [[strategy]]
    name = "auto-fastrip"
    model = "auto"
    tangential = "fastrip/fastrip"
"""
import hashlib
import json
import tomllib
from dataclasses import asdict, dataclass

from ..contact.point import check_thresholds
from ..errors import WrdynError, check_choice, check_range

MODELS = ("hertz-fastsim", "kp", "exact", "auto")
GAPS = ("elliptic", "nonelliptic", "asymmetric")


@dataclass(frozen=True)
class Strategy:
    name: str
    model: str
    thresholds: tuple = None
    gap: str = "asymmetric"
    dx_mm: float = None
    cells: int = 24
    tangential: str = None
    grid_cells: int = None
    exact_grid: str = None              # the exact solver's scheme (solve_contact's arguments)
    exact_discretisation: str = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name or "/" in self.name:
            raise WrdynError(f"strategy name must be a non-empty string without '/', got {self.name!r}")
        check_choice("model", self.model, MODELS)
        check_choice("gap", self.gap, GAPS)
        if self.thresholds is not None:
            if self.model != "auto":
                raise WrdynError(f"strategy {self.name!r}: thresholds belong to model 'auto', "
                                 f"not {self.model!r}")
            object.__setattr__(self, "thresholds",
                               tuple(float(v) for v in check_thresholds(self.thresholds)))
        if self.dx_mm is not None:
            object.__setattr__(self, "dx_mm", check_range("dx_mm", self.dx_mm, 0.01, 5.0, "mm"))
        if isinstance(self.cells, bool) or not isinstance(self.cells, int) or not 8 <= self.cells <= 96:
            raise WrdynError(f"strategy {self.name!r}: cells must be an integer in [8, 96], got {self.cells!r}")
        if self.tangential is not None:
            from ..contact.tangential.api import check_tangential
            if not isinstance(self.tangential, str):
                raise WrdynError(f"strategy {self.name!r}: tangential must be a model name or "
                                 f"'hertz-model/kp-model', got {self.tangential!r}")
            check_tangential(self.tangential_arg)
        if self.grid_cells is not None and (isinstance(self.grid_cells, bool) or not isinstance(
                self.grid_cells, int) or not 6 <= self.grid_cells <= 96):
            raise WrdynError(f"strategy {self.name!r}: grid_cells must be an integer in [6, 96], "
                             f"got {self.grid_cells!r}")

    @property
    def tangential_arg(self):
        """The contact API's tangential argument (None, a name or a (hertz, kp) pair)."""
        t = self.tangential
        return tuple(t.split("/", 1)) if t is not None and "/" in t else t

    @property
    def key(self):
        """Name and a digest of the definition: a changed definition under the same name is a
        new strategy to the store (its old results are not reused). For auto without
        thresholds or tangential models the calibrated ones (models/switch/thresholds.json)
        are part of the definition: a recalibration is a new strategy too."""
        d = asdict(self)
        for k in ("tangential", "grid_cells", "exact_grid", "exact_discretisation"):
            if d[k] is None:
                del d[k]            # the digests of the strategies from before these fields
        if self.model == "auto" and (self.thresholds is None or self.tangential is None):
            from ..contact.point import thresholds
            rec = thresholds()[1]
            d["calibrated"] = [rec["thresholds"], rec.get("tangential", "fastsim"),
                               rec.get("resolution")]
        d = json.dumps(d, sort_keys=True)
        return f"{self.name}@{hashlib.sha1(d.encode()).hexdigest()[:8]}"

    def solve_point(self, point, normal_force, creepage, mu, material):
        """ContactResult of a wheel-rail contact point (wrdyn.solve_contact)."""
        from ..contact.point import solve_contact
        dx = None if self.dx_mm is None else self.dx_mm * 1e-3
        return solve_contact(point, normal_force=normal_force, creepage=creepage, mu=mu,
                             material=material, model=self.model, gap=self.gap, dx=dx, dy=dx,
                             thresholds=self.thresholds, tangential=self.tangential_arg,
                             cells=self.grid_cells, exact_grid=self.exact_grid,
                             exact_discretisation=self.exact_discretisation)


BUILTIN = {s.name: s for s in (
    Strategy("hertz-fastsim", "hertz-fastsim"), Strategy("kp", "kp"),
    Strategy("exact", "exact"), Strategy("auto", "auto"),
    *(Strategy(f"hertz-{t}", "hertz-fastsim", tangential=t)
      for t in ("fastsim-elliptic", "fastsim-slope", "fastsim-l-slip", "fastsim-blend", "fastrip",
                "carter-strips", "carter-strips-table")),
    *(Strategy(f"kp-{t}", "kp", tangential=t) for t in ("fastrip", "carter-strips", "fastsim-blend")),
    Strategy("kp-fastrip-24", "kp", gap="nonelliptic", tangential="fastrip", grid_cells=24),
    Strategy("kp-carter-strips-table-24", "kp", gap="nonelliptic",
             tangential="carter-strips-table", grid_cells=24),
    *(Strategy(f"exact-{n}", "exact", grid_cells=n) for n in (16, 20)),
    # auto's exact tier (issue 23): the second order on the fitted 16-cell grid
    Strategy("exact-fitted-2nd-16", "exact", grid_cells=16, exact_grid="fitted",
             exact_discretisation="second-order"))}


def user_auto(values, name="auto-user"):
    """auto with the user's thresholds: 't1,w1,t2,w2' or four numbers."""
    if isinstance(values, str):
        try:
            values = [float(v) for v in values.split(",")]
        except ValueError:
            raise WrdynError(f"thresholds must be t1,w1,t2,w2, got {values!r}") from None
    return Strategy(name, "auto", thresholds=tuple(values))


def load_toml(path):
    """Strategies of a TOML file ([[strategy]] tables; see the module docstring)."""
    try:
        with open(path, "rb") as fh:
            doc = tomllib.load(fh)
    except OSError as e:
        raise WrdynError(f"strategy file {str(path)!r}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise WrdynError(f"strategy file {str(path)!r}: {e}") from None
    items = doc.get("strategy")
    if not isinstance(items, list) or not items:
        raise WrdynError(f"strategy file {str(path)!r}: no [[strategy]] tables")
    out = []
    known = {"name", "model", "thresholds", "gap", "dx_mm", "cells", "tangential", "grid_cells"}
    for i, it in enumerate(items):
        extra = set(it) - known
        if extra:
            raise WrdynError(f"strategy file {str(path)!r}, strategy {i + 1}: unknown keys "
                             f"{sorted(extra)} (known: {sorted(known)})")
        if "name" not in it or "model" not in it:
            raise WrdynError(f"strategy file {str(path)!r}, strategy {i + 1}: needs name and model")
        th = it.get("thresholds")
        out.append(Strategy(it["name"], it["model"], tuple(th) if th is not None else None,
                            it.get("gap", "asymmetric"), it.get("dx_mm"), it.get("cells", 24),
                            it.get("tangential"), it.get("grid_cells")))
    return out


DEFAULT = ("hertz-fastsim", "kp", "exact", "auto")


def select(names=None, thresholds=None, toml=None):
    """The run's strategies: built-in names (default DEFAULT; "all": every built-in one),
    auto-user from thresholds, and a TOML file's; names must be unique."""
    names = list(names or DEFAULT)
    if "all" in names:
        names = [n for n in names if n != "all"] + [n for n in BUILTIN if n not in names]
    out = [BUILTIN[check_choice("strategy", n, tuple(BUILTIN) + ("all",))] for n in names]
    if thresholds is not None:
        out.append(user_auto(thresholds))
    if toml is not None:
        out += load_toml(toml)
    seen = set()
    for s in out:
        if s.name in seen:
            raise WrdynError(f"strategy name {s.name!r} is given twice")
        seen.add(s.name)
    return out
