"""Sweep files: a base scene, axes of values over any scene key, and the outputs wanted.

A sweep file is strict TOML::

    name = "p-and-delta0"
    description = "shock time over p and delta0"
    base = "fig3a"              # a built-in scene, a scene file (relative to this file),
                                # or an inline [base] table holding a whole scene
    mode = "grid"               # every combination of the axes ("zip": values side by side)

    [axes]                      # any scene key, as "table.key" (or "solvers.lattice.dt")
    "material.p" = [1.2, 1.5, 2.0]                            # a list of values
    "material.delta0" = { log = [1e-4, 1e-1], num = 4 }      # log-spaced, ends included
    "initial.eps" = { linspace = [0.5, 1.0], num = 3 }      # evenly spaced, ends included
    "initial.a" = { range = [0.01, 0.03], step = 0.01 }     # start, start + step, ... <= stop

    [outputs]                   # the outputs wanted: these keys replace the base's [outputs]
    shock_time = true

Every point is the base scene with the axis values (and ``[outputs]``) put in, validated
as a scene; a point that cannot be a scene is a :class:`~compare.scene.SceneError` at load
time, naming the axis and the value.  The paper's Figs 3-4 are the built-in sweep files
``fig3a`` ... ``fig4b`` (:func:`builtin_sweeps`, in ``compare/sweeps/builtin/``), each
over the built-in scene of the same name.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path

from ..scene import SCENE_SCHEMA, Scene, SceneError, builtin_scenes, parse_toml, read_input

__all__ = ["Point", "Sweep", "axis_values", "builtin_sweeps", "point_key"]

#: Bumped when what a record holds changes: every stored record is then recomputed.
RECORD_VERSION = 1
_TOP_KEYS = {"name", "description", "base", "mode", "axes", "outputs"}
_MAX_POINTS = 100_000


def _fail(source, message):
    raise SceneError(f"{source}: {message}")


def _round(x: float) -> float:
    """Generated values to 12 significant digits, so that keys do not hang on round-off."""
    return float(f"{x:.12g}")


def _finite_pair(source, axis, kind, v):
    if (not isinstance(v, list) or len(v) != 2
            or not all(isinstance(x, int | float) and not isinstance(x, bool)
                       and math.isfinite(x) for x in v)):
        _fail(source, f'[axes] "{axis}" {kind} = {v!r} is not allowed; allowed: two finite '
                      f"numbers [start, stop]")
    return float(v[0]), float(v[1])


def _count(source, axis, spec):
    num = spec.get("num")
    if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= _MAX_POINTS:
        _fail(source, f'[axes] "{axis}" num = {num!r} is not allowed; allowed: an integer '
                      f"in [1, {_MAX_POINTS}]")
    return num


def axis_values(axis: str, spec, source: str = "<sweep>") -> tuple:
    """The values of one axis from its specification (a list, or a log/linspace/range table).

    Raises
    ------
    compare.scene.SceneError
        Naming the axis, the value and what is allowed.
    """
    if isinstance(spec, list):
        if not spec:
            _fail(source, f'[axes] "{axis}" = [] is not allowed; allowed: a non-empty list')
        return tuple(spec)
    forms = "a list, { log = [lo, hi], num = n }, { linspace = [lo, hi], num = n } or " \
            "{ range = [start, stop], step = s }"
    if not isinstance(spec, dict):
        _fail(source, f'[axes] "{axis}" = {spec!r} is not allowed; allowed: {forms}')
    kinds = [k for k in ("log", "linspace", "range") if k in spec]
    extra = set(spec) - {"log", "linspace", "range", "num", "step"}
    if len(kinds) != 1 or extra:
        _fail(source, f'[axes] "{axis}" = {spec!r} is not allowed; allowed: {forms}')
    kind = kinds[0]
    lo, hi = _finite_pair(source, axis, kind, spec[kind])
    if kind == "range":
        step = spec.get("step")
        if (set(spec) != {"range", "step"} or isinstance(step, bool)
                or not isinstance(step, int | float) or not math.isfinite(step) or step == 0
                or (hi - lo) / step < 0):
            _fail(source, f'[axes] "{axis}" step = {step!r} is not allowed; allowed: a '
                          "non-zero number of the sign of stop - start")
        span = hi / step - lo / step  # in steps: no overflow of hi - lo
        if not span < _MAX_POINTS:  # counted before any value is made (inf, nan too)
            _fail(source, f'[axes] "{axis}" range = {spec["range"]!r}, step = {step!r} gives '
                          f"{span + 1:.3g} values; allowed: at most {_MAX_POINTS}")
        n = math.floor(span * (1 + 1e-12) + 1e-9) + 1
        return _finite(source, axis, spec, tuple(_round(_nth(lo, step, i)) for i in range(n)))
    if set(spec) != {kind, "num"}:
        _fail(source, f'[axes] "{axis}" = {spec!r} is not allowed; allowed: {forms}')
    num = _count(source, axis, spec)
    if kind == "log":
        if lo <= 0 or hi <= 0:
            _fail(source, f'[axes] "{axis}" log = {spec["log"]!r} is not allowed; allowed: '
                          "two positive numbers")
        if num == 1:
            return (_round(lo),)
        a, b = math.log(lo), math.log(hi)  # in logs: hi / lo may be past a float
        values = [math.exp(a + (b - a) * i / (num - 1)) for i in range(num)]
        values[0], values[-1] = lo, hi  # the ends exactly
        return _finite(source, axis, spec, tuple(_round(v) for v in values))
    if num == 1:
        return (_round(lo),)
    return _finite(source, axis, spec, tuple(  # weights: hi - lo may be past a float
        _round(lo * (1 - i / (num - 1)) + hi * (i / (num - 1))) for i in range(num)))


def _nth(lo: float, step: float, i: int) -> float:
    """``lo + i step``, in units of the step where ``i step`` alone is past a float."""
    v = lo + i * step
    return v if math.isfinite(v) else (lo / step + i) * step


def _finite(source, axis, spec, values: tuple) -> tuple:
    """``values``, refused naming the axis when one is not a finite float."""
    bad = next((v for v in values if not math.isfinite(v)), None)
    if bad is not None:
        _fail(source, f'[axes] "{axis}" = {spec!r} gives the value {bad!r}; allowed: '
                      "values within a float's range")
    return values


def _check_axis_key(source, axis):
    table, _, key = axis.rpartition(".")
    if table in SCENE_SCHEMA and table and key in SCENE_SCHEMA[table]:
        return
    if table.startswith("solvers.") and key:
        return  # a solver option: checked when the points are built
    if table in SCENE_SCHEMA and table:
        _fail(source, f'[axes] "{axis}": unknown key `{key}` of [{table}]; allowed: '
                      f"{', '.join(SCENE_SCHEMA[table])}")
    tables = ", ".join(f"{t}.<key>" for t in SCENE_SCHEMA if t and t != "sweep")
    _fail(source, f'[axes] "{axis}" is not a scene key; allowed: {tables}, '
                  "solvers.<method>.<option>")


def _parse(text: str, source: str) -> dict:
    return parse_toml(text, source)


def point_key(scene: Scene) -> str:
    """The content key of a point: a hash of everything in the scene that changes its result
    (the resolved physics, solvers and outputs; not its name, description or source)."""
    d = scene.to_dict()
    for k in ("name", "description", "limits"):  # budgets do not change a result
        d.pop(k, None)
    text = json.dumps({"record_version": RECORD_VERSION, "scene": d}, sort_keys=True,
                      separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its axis values, its scene and its content key."""

    index: int
    values: dict
    scene: Scene
    key: str


def _short(axes) -> dict:
    """Column names of the axes: the last part of the key where unambiguous."""
    last = [a.rpartition(".")[2] for a in axes]
    return {a: (s if last.count(s) == 1 else a) for a, s in zip(axes, last, strict=True)}


@dataclass(frozen=True, eq=False)
class Sweep:
    """A validated sweep: the base scene, the axes and the points they span."""

    name: str
    description: str
    base: Scene
    axes: dict
    mode: str = "grid"
    source: str = "<sweep>"
    text: str = ""

    # -- construction ----------------------------------------------------------------
    @classmethod
    def load(cls, path) -> Sweep:
        """A sweep file, or a built-in sweep by name (``"fig3a"``, :func:`builtin_sweeps`)."""
        p = Path(path)
        if not p.exists() and str(path) in builtin_sweeps():
            from importlib import resources

            text = resources.files("compare.sweeps.builtin").joinpath(f"{path}.toml").read_text()
            return cls.from_toml(text, source=f"builtin:{path}")
        text = read_input(path, "sweep")
        data = _parse(text, str(path))
        return cls.from_dict(data, source=str(path), folder=p.parent, text=text)

    @classmethod
    def from_toml(cls, text: str, source: str = "<string>", folder=".") -> Sweep:
        return cls.from_dict(_parse(text, source), source=source, folder=folder, text=text)

    @classmethod
    def from_dict(cls, data: dict, source: str = "<dict>", folder=".", text: str = "") -> Sweep:
        if not isinstance(data, dict):
            _fail(source, "a sweep is a table")
        unknown = sorted(set(data) - _TOP_KEYS)
        if unknown:
            _fail(source, f"unknown key `{unknown[0]}`; allowed: {', '.join(sorted(_TOP_KEYS))}")
        for key in ("name", "description"):
            if key in data and not isinstance(data[key], str):
                _fail(source, f"{key} = {data[key]!r} is not allowed; allowed: a string")
        mode = data.get("mode", "grid")
        if mode not in ("grid", "zip"):
            _fail(source, f"mode = {mode!r} is not allowed; allowed: 'grid' or 'zip'")
        # the axes first: their sizes are counted and refused before the base scene
        # (and the continuum's registry its methods need) is loaded
        axes = data.get("axes")
        if not isinstance(axes, dict) or not axes:
            _fail(source, "[axes] is missing or empty; allowed: a table of scene keys, e.g. "
                          '"material.p" = [1.2, 1.5]')
        values = {}
        for axis, spec in axes.items():
            if isinstance(spec, dict) and not {"log", "linspace", "range"} & set(spec):
                # a dotted bare key (material.p = [...]) parses as a nested table
                for k, v in spec.items():
                    values[f"{axis}.{k}"] = v
            else:
                values[axis] = spec
        parsed = {}
        for axis, spec in values.items():
            _check_axis_key(source, axis)
            parsed[axis] = axis_values(axis, spec, source)
        if mode == "zip" and len({len(v) for v in parsed.values()}) > 1:
            _fail(source, "mode = 'zip' needs axes of one length; got "
                          + ", ".join(f"{a}: {len(v)}" for a, v in parsed.items()))
        n = math.prod(len(v) for v in parsed.values()) if mode == "grid" else \
            len(next(iter(parsed.values())))
        if n > _MAX_POINTS:
            _fail(source, f"the axes span {n} points; allowed: at most {_MAX_POINTS}")
        base = cls._base(data.get("base"), source, Path(folder))
        outputs = data.get("outputs", {})
        if not isinstance(outputs, dict):
            _fail(source, f"outputs = {outputs!r} is not allowed; allowed: a table")
        if outputs:
            d = base.to_dict()
            d["outputs"].update(outputs)
            try:
                base = Scene.from_dict(d, source=f"{source} [outputs]")
            except SceneError as exc:
                raise SceneError(str(exc).replace("[outputs] [outputs]", "[outputs]")) from None
        sweep = cls(name=data.get("name", base.name), description=data.get("description", ""),
                    base=base, axes=parsed, mode=mode, source=source, text=text)
        sweep.points()  # every point must be a valid scene: fail now, not mid-sweep
        return sweep

    @staticmethod
    def _base(base, source, folder) -> Scene:
        if isinstance(base, dict):
            return Scene.from_dict(base, source=f"{source} [base]")
        if not isinstance(base, str):
            _fail(source, f"base = {base!r} is not allowed; allowed: a built-in scene "
                          f"({', '.join(builtin_scenes())}), a scene file or a [base] table")
        path = folder / base
        if not path.exists() and base not in builtin_scenes():
            _fail(source, f"base = {base!r} is not allowed; allowed: a built-in scene "
                          f"({', '.join(builtin_scenes())}) or a scene file (relative to "
                          "the sweep file)")
        return Scene.load(path if path.exists() else base)

    def thinned(self, step: int = 2, **changes) -> Sweep:
        """Every ``step``-th value of each axis, the base with ``changes``
        (``{"outputs.resolution": 1.0}``): the quick version of a sweep."""
        base = self.base.replace(**changes) if changes else self.base
        base = dataclasses.replace(base, source=self.base.source)
        return Sweep(name=self.name, description=self.description, base=base,
                     axes={k: tuple(v[::step]) for k, v in self.axes.items()},
                     mode=self.mode, source=self.source, text=self.text)

    # -- views -----------------------------------------------------------------------
    @property
    def columns(self) -> dict:
        """Axis key -> its column name in the summaries (``"material.p"`` -> ``"p"``)."""
        return _short(self.axes)

    def points(self) -> list[Point]:
        """Every point, in order (the last axis varies fastest in a grid).

        Built (every point a validated scene) once per sweep, when it is loaded, and
        shared after: the points are frozen."""
        cached = self.__dict__.get("_points")
        if cached is None:
            cached = self._build_points()
            object.__setattr__(self, "_points", cached)
        return list(cached)

    def _build_points(self) -> list[Point]:
        names = list(self.axes)
        combos = (itertools.product(*self.axes.values()) if self.mode == "grid"
                  else zip(*self.axes.values(), strict=True))
        points = []
        for i, combo in enumerate(combos):
            values = dict(zip(names, combo, strict=True))
            label = ", ".join(f"{self.columns[a]}={v:g}" if isinstance(v, float)
                              else f"{self.columns[a]}={v}" for a, v in values.items())
            try:
                scene = self.base.replace(**values, name=f"{self.name}[{label}]")
            except SceneError as exc:
                raise SceneError(f"{self.source}: [axes] point {i} ({label}): "
                                 f"{str(exc).split(': ', 1)[-1]}") from None
            points.append(Point(i, values, scene, point_key(scene)))
        return points

    def to_toml(self) -> str:
        """The sweep as it was read."""
        return self.text


def builtin_sweeps() -> list[str]:
    """Names of the sweep files shipped with the package (the paper's Figs 3-4)."""
    from importlib import resources

    folder = resources.files("compare.sweeps.builtin")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))
