"""Scenes: a strict TOML description of the physics and of the outputs wanted.

A scene names the material, the initial pulse, the chain, the effects, the solvers and
the outputs; :func:`compare.plan.plan` derives from it the minimal runs.  Loading is
strict: an unknown table or key, a value of the wrong type or out of range is a
:class:`SceneError` naming the file, the key, the value and what is allowed.

Times in ``[outputs]`` are lattice times ``t`` or multiples of the predicted shock
time written ``"0.5 Ts"``.  Lengths in ``[initial]`` are continuum lengths ``X = eps n``.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import asdict, dataclass, field
from importlib import resources
from pathlib import Path

from ._checks import parse_size

__all__ = ["MAX_DT", "MAX_FILE_BYTES", "MAX_NESTING", "MAX_PHASES", "SCENE_SCHEMA", "Scene",
           "SceneError", "TimeSpec", "builtin_scenes", "names", "parse_toml", "read_input",
           "shown"]

#: Largest scene or sweep file read, in bytes (the built-in scenes are about 1 KB).
MAX_FILE_BYTES = 1 << 20
#: Deepest nesting of arrays and inline tables in a scene or sweep file.
MAX_NESTING = 32


class SceneError(ValueError):
    """A scene file that cannot be used; the message names file, key, value, allowed."""


def read_input(path, what: str = "scene", hint: str = "") -> str:
    """The text of a scene or sweep file: a regular file (no device, pipe or folder) of
    at most :data:`MAX_FILE_BYTES`, UTF-8; anything else is a :class:`SceneError`
    naming the file.  Opened without blocking, so a named pipe is refused, not waited on
    (:func:`compare._checks.read_regular`, the reader of every input)."""
    from ._checks import FileKindError, read_regular

    try:
        data = read_regular(path, MAX_FILE_BYTES, what=f"{what} file")
    except FileKindError as exc:
        if exc.kind != "too large":
            raise SceneError(f"{path}: the {what} file is {exc.kind}; allowed: a regular "
                             "TOML file") from None
        if exc.size is None:  # grew while read
            raise SceneError(f"{path}: the {what} file has more than {MAX_FILE_BYTES} "
                             "bytes; allowed: at most 1 MiB") from None
        raise SceneError(f"{path}: the {what} file has {exc.size} bytes; allowed: at most "
                         f"{MAX_FILE_BYTES} bytes (1 MiB)") from None
    except OSError as exc:
        raise SceneError(f"{path}: cannot read the {what} file ({exc.strerror}){hint}"
                         ) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SceneError(f"{path}: not valid TOML: not UTF-8 text (byte "
                         f"{data[exc.start]:#04x} at offset {exc.start})") from None


#: Strings and comments, skipped when counting the nesting of brackets.
_SKIP = re.compile(r'"""[\s\S]*?"""|\'\'\'[\s\S]*?\'\'\'|"(?:\\.|[^"\\\n])*"|\'[^\'\n]*\'|#[^\n]*')


def parse_toml(text: str, source: str) -> dict:
    """``tomllib.loads`` with the nesting of arrays and inline tables bounded
    (:data:`MAX_NESTING`): a :class:`SceneError` naming ``source``, never a RecursionError.
    A UTF-8 byte order mark at the start (which some editors write) is dropped: TOML
    text is UTF-8, and the mark is not part of it."""
    text = text.removeprefix("\ufeff")
    depth = deepest = 0
    for ch in re.sub(r"[^\[\]{}]", "", _SKIP.sub("", text)):
        depth = depth + 1 if ch in "[{" else depth - 1
        deepest = max(deepest, depth)
    if deepest > MAX_NESTING:
        raise SceneError(f"{source}: not valid here: arrays or inline tables nested "
                         f"{deepest} deep; allowed: at most {MAX_NESTING}")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(f"{source}: not valid TOML: {exc}") from None
    except RecursionError:
        raise SceneError(f"{source}: not valid here: nested too deep; allowed: at most "
                         f"{MAX_NESTING} levels") from None


# -- value checks: each returns the cleaned value or raises ValueError(allowed) --------
def _number(lo=-math.inf, hi=math.inf, lo_open=False, hi_open=False):
    def check(v):
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise ValueError("a number")
        v = float(v)
        ok = math.isfinite(v) and (v > lo if lo_open else v >= lo) and (
            v < hi if hi_open else v <= hi)
        if not ok:
            left = "(" if lo_open else "["
            right = ")" if hi_open else "]"
            raise ValueError(f"a finite number in {left}{lo:g}, {hi:g}{right}")
        return v
    return check


def _integer(lo):
    def check(v):
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v < _INT_LIMIT:
            raise ValueError(f"an integer >= {lo} (and < 2^63)")
        return int(v)
    return check


def _choice(*allowed):
    def check(v):  # the type too: true is not 1, 1.0 is not 1
        if not any(type(v) is type(a) and v == a for a in allowed):
            raise ValueError("one of " + ", ".join(repr(a) for a in allowed))
        return v
    return check


def _boolean(v):
    if not isinstance(v, bool):
        raise ValueError("true or false")
    return v


def _sites(v):
    if v == "auto":
        return v
    return _integer(3)(v)


def _optional(check):
    def inner(v):
        return None if v is None else check(v)
    return inner


def _shock_output(v):
    if v is True or v is False or v == "predicted":
        return v
    raise ValueError('false, "predicted" (the characteristics only) or true (predicted and '
                     'numerical)')


def _string(v):
    if not isinstance(v, str):
        raise ValueError("a string")
    return v


_TIME = re.compile(r"^\s*([-+0-9.eE]+)\s*(Ts)?\s*$")


@dataclass(frozen=True)
class TimeSpec:
    """A lattice time, absolute (``value``) or in units of the predicted ``t_s``."""

    value: float
    in_ts: bool = False

    @classmethod
    def parse(cls, v) -> TimeSpec:
        if isinstance(v, bool):
            raise ValueError('a time >= 0 (a number, or a string like "0.5 Ts")')
        if isinstance(v, int | float):
            x = float(v)
            unit = False
        elif isinstance(v, str) and (m := _TIME.match(v)):
            try:
                x = float(m.group(1))
            except ValueError:
                raise ValueError('a time >= 0 (a number, or "0.5 Ts")') from None
            unit = m.group(2) is not None
        else:
            raise ValueError('a time >= 0 (a number, or a string like "0.5 Ts")')
        if not (math.isfinite(x) and x >= 0):
            raise ValueError('a time >= 0 (a number, or a string like "0.5 Ts")')
        return cls(x, unit)

    def resolve(self, t_s: float | None) -> float:
        """The lattice time; ``t_s`` is the predicted shock time in lattice units."""
        if not self.in_ts:
            return self.value
        if t_s is None or not math.isfinite(t_s) or t_s <= 0:
            raise SceneError(f"time {self} is in units of Ts, but the predicted shock time is "
                             f"{shown(t_s)}; give absolute times (or theta for degenerate cases)")
        return self.value * t_s

    def __str__(self):
        return f"{self.value:g} Ts" if self.in_ts else f"{self.value:g}"


def _times(v):
    if not isinstance(v, list) or not v:
        raise ValueError('a non-empty list of times (numbers or "0.5 Ts")')
    return tuple(TimeSpec.parse(x) for x in v)


def _names(registry_name):
    def check(v):
        allowed = names(registry_name)
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            raise ValueError(f"a list of names from: {', '.join(allowed)}")
        bad = [x for x in v if x not in allowed]
        if bad:
            raise ValueError(f"names from: {', '.join(allowed)} (unknown: "
                             f"{', '.join(map(repr, bad))})")
        return tuple(v)
    return check


def _score_params(v):
    """``{score name = {parameter = value, ...}}``, each set checked by building the score."""
    from .scores import get_score

    if not isinstance(v, dict) or not all(isinstance(x, dict) for x in v.values()):
        raise ValueError("a table { <score> = { <parameter> = <value>, ... } } (e.g. "
                         "{ onset = { tolerance = 0.05 } })")
    for name, params in v.items():
        try:
            get_score(name, **params)
        except (TypeError, ValueError) as exc:
            msg = " ".join(str(exc).split())
            named = re.search(r"`(\w+)`", msg)
            unknown = re.search(r"no parameter\(s\) \['([^']*)'", msg)
            if named and named.group(1) in params:  # the parameter at fault
                raise _SubkeyError(f"{name}.{named.group(1)}", params[named.group(1)],
                                   msg) from None
            if unknown:
                raise _SubkeyError(f"{name}.{unknown.group(1)}", params[unknown.group(1)],
                                   msg) from None
            raise _SubkeyError(name, params, msg) from None
    return {name: dict(params) for name, params in v.items()}


class _SubkeyError(ValueError):
    """A value check's refusal of one entry inside a table-valued key (``score_params =
    { onset = { base = "x" } }``): the entry's dotted path below the key, its value and
    what is allowed, for :func:`_table` to word as ``key.path = value``."""

    def __init__(self, path: str, value, allowed: str):
        super().__init__(allowed)
        self.path, self.value = path, value


def _striker(v):
    if not isinstance(v, dict) or set(v) - {"velocity", "bead"} or "velocity" not in v:
        raise ValueError("a table { velocity = <number>, bead = <integer, default 0> }")
    return {"velocity": _number()(v["velocity"]), "bead": _integer(0)(v.get("bead", 0))}


def _piston(v):
    if not isinstance(v, dict) or set(v) != {"velocity"}:
        raise ValueError("a table { velocity = <number > 0> }")
    return {"velocity": _number(0, lo_open=True)(v["velocity"])}


def _masses(v):
    if isinstance(v, list | tuple) and v and all(isinstance(x, int | float)
                                                 and not isinstance(x, bool)
                                                 and math.isfinite(x) and x > 0 for x in v):
        return tuple(float(x) for x in v)
    raise ValueError("a list of finite positive masses, repeated along the chain (e.g. "
                     "[1.0, 2.0])")


def _size(v):
    try:
        return parse_size(v)
    except ValueError:
        raise ValueError('a size in bytes >= 1: a number, or a string like "4 GiB" or '
                         '"500 MB"') from None


def _phases(v):
    if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= MAX_PHASES:
        raise ValueError(f"an integer in [1, {MAX_PHASES}] (sub-bead shifts of the pulse; "
                         "4 is the default, 16 already gives the spread within a few per "
                         "cent)")
    return int(v)


def _steps(v):
    if isinstance(v, bool) or not isinstance(v, int | float) or not (
            math.isfinite(v) and v >= 1):
        raise ValueError("a number of steps >= 1")
    return int(v)

#: Sub-bead phases of the initial pulse every lattice-continuum score is taken over by
#: default (docs/scores.md: the spread of 4 phases is within a few per cent of that of
#: 16, at 4 times the lattice cost of the scored times).
PHASES = 4
#: Most sub-bead phases a scene may ask for: each is one more lattice run to the scored
#: times, held in memory at once, and the spread of 16 is within a few per cent of the
#: finest measured (docs/scores.md), so 64 (shifts of 1/64 bead) is more than any
#: statistic of the spread needs.
MAX_PHASES = 64


#: table -> key -> (check, default).  The one description of a scene file.
SCENE_SCHEMA: dict[str, dict[str, tuple]] = {
    "": {"name": (_string, "scene"), "description": (_string, "")},
    "material": {"p": (_number(0, 50, lo_open=True), 1.5),
                 "delta0": (_number(0, 10), 0.0)},
    "initial": {"profile": (_choice("sech", "front", "step"), "sech"),
                "a": (_number(0, 10, lo_open=True), 0.01),
                "right": (_number(0, 10), 0.0),
                "b": (_number(0, 100, lo_open=True), 0.3),
                "eps": (_number(0, 10, lo_open=True), 1.0),
                "direction": (_choice(1, -1), 1),
                "center": (_optional(_number()), None)},
    "chain": {"sites": (_sites, "auto"), "boundary": (_choice("fixed", "periodic"), "fixed")},
    "effects": {"contact_loss": (_boolean, True), "damping": (_number(0, 100), 0.0),
                "masses": (_optional(_masses), None), "striker": (_optional(_striker), None),
                "piston": (_optional(_piston), None)},
    "outputs": {"profile_times": (_optional(_times), None),
                "spacetime": (_boolean, False),
                "shock_time": (_shock_output, False),
                "edges": (_boolean, False),
                "detectors": (_names("detectors"), ("hump", "paper")),
                "resolution": (_number(0, 1e6, lo_open=True), 0.5),
                "theta": (_optional(_number(0, 1, lo_open=True, hi_open=True)), None),
                "scores": (_names("scores"), ()),
                "score_params": (_optional(_score_params), None),
                "phases": (_phases, PHASES)},
    # budgets checked before running (compare.cost; defaults there): bytes or "4 GiB"
    "limits": {"max_memory": (_optional(_size), None),
               "max_steps": (_optional(_steps), None)},
}
#: The largest lattice step a scene holds (``[solvers.lattice] dt``, given or resolved).
MAX_DT = 1e3
LATTICE_SOLVER = {"integrator": (_string, "auto"),
                  "dt": (_optional(_number(0, MAX_DT, lo_open=True)), None)}
#: Scene-level keys of a [solvers.<method>] table; the rest are the method's own options.
#: cells_per_site defaults to 1 for the exact methods (their cell centres sit on the
#: contacts X = eps n: point values, no interpolation) and to 4 for time-stepping ones.
CONTINUUM_KEYS = {"cells_per_site": (_optional(_integer(1)), None)}


@dataclass(frozen=True, kw_only=True)
class Scene:
    """A validated scene (see the module docstring and docs/scenes.md)."""

    name: str = "scene"
    description: str = ""
    material: dict = field(default_factory=dict)
    initial: dict = field(default_factory=dict)
    chain: dict = field(default_factory=dict)
    effects: dict = field(default_factory=dict)
    solvers: dict = field(default_factory=dict)
    outputs: dict = field(default_factory=dict)
    limits: dict = field(default_factory=dict)
    source: str = "<dict>"

    # -- construction ----------------------------------------------------------------
    @classmethod
    def load(cls, path) -> Scene:
        """Load a TOML file, or a built-in scene by name (``"fig1a"``)."""
        return cls.from_toml(*_scene_text(path))

    @classmethod
    def load_lattice_part(cls, path) -> Scene:
        """The scene of ``path`` without its continuum methods and scores: its lattice
        part, checked without importing the continuum (numba, scipy). What a lower bound
        of the lattice's cost needs (:func:`compare.plan.bound`): the part's bound is
        never above the whole scene's, so what it refuses the whole scene is refused for.
        """
        text, source = _scene_text(path)
        data = parse_toml(text, source)
        solvers, outputs = data.get("solvers"), data.get("outputs")
        if isinstance(solvers, dict):
            data["solvers"] = {k: v for k, v in solvers.items() if k == "lattice"}
        if isinstance(outputs, dict):
            data["outputs"] = {k: v for k, v in outputs.items()
                               if k not in ("scores", "score_params")}
        return cls.from_dict(data, source=source)

    @classmethod
    def from_toml(cls, text: str, source: str = "<string>") -> Scene:
        return cls.from_dict(parse_toml(text, source), source=source)

    @classmethod
    def from_dict(cls, data: dict, source: str = "<dict>") -> Scene:
        if not isinstance(data, dict):
            raise SceneError(f"{source}: a scene is a table of tables")
        tables = set(SCENE_SCHEMA) - {""} | {"solvers"}
        top = {k: v for k, v in data.items() if not isinstance(v, dict)}
        for key in sorted(set(data) - set(top)):
            if key not in tables:
                raise SceneError(f"{source}: unknown table [{_key(key)}]; allowed: "
                                 f"{', '.join(sorted(tables))}")
        if not_tables := sorted(tables & set(top)):
            key = not_tables[0]
            raise SceneError(f"{source}: `{key}` = {top[key]!r} is not allowed; allowed: "
                             f"a table [{key}]")
        out = {"source": source, **_table(source, "", top, SCENE_SCHEMA[""])}
        for table in ("material", "initial", "chain", "effects", "outputs", "limits"):
            out[table] = _table(source, table, data.get(table, {}), SCENE_SCHEMA[table])
        solvers = data.get("solvers", {"lattice": {}})
        resolved = {}
        for name, opts in solvers.items():
            # the continuum's registry is imported only for a continuum method (a
            # lattice-only scene is checked, and maybe refused, without it)
            if name != "lattice" and name not in (allowed := ["lattice", *names("solvers")]):
                raise SceneError(f"{source}: unknown table [solvers.{_key(name)}]; allowed: "
                                 f"{', '.join(allowed)}")
            if not isinstance(opts, dict):
                raise SceneError(f"{source}: [solvers] {name} = {opts!r} is not allowed; "
                                 f"allowed: a table [solvers.{name}]")
            if name == "lattice":
                resolved[name] = _table(source, "solvers.lattice", opts, LATTICE_SOLVER)
                _check_integrator(source, resolved[name]["integrator"])
            else:
                resolved[name] = _continuum_options(source, name, opts)
        out["solvers"] = resolved
        scene = cls(**out)
        scene._check_consistency()
        return scene

    def _check_consistency(self):
        p, fx = self.material["p"], self.effects
        if not fx["contact_loss"] and p != round(p):
            raise SceneError(f"{self.source}: [effects] contact_loss = false needs an integer "
                             f"p (the bonded law), got [material] p = {p!r}")
        if self.initial["profile"] in ("front", "step") and (
                self.initial["direction"] != 1 or self.chain["boundary"] != "fixed"
                or fx["piston"] or fx["striker"]):
            raise SceneError(f"{self.source}: [initial] profile = "
                             f"{self.initial['profile']!r} (a strained chain behind a "
                             "right-moving wave, its left wall a piston) needs direction = "
                             "1, [chain] boundary = 'fixed' and no striker or piston")
        if self.outputs["edges"] and self.initial["profile"] != "step":
            raise SceneError(f"{self.source}: [outputs] edges = true measures a Riemann "
                             "problem's dispersive shock or fan, which needs [initial] "
                             f"profile = 'step', got {self.initial['profile']!r}")
        if self.initial["profile"] == "step" and self.initial["right"] == self.initial["a"]:
            raise SceneError(f"{self.source}: [initial] profile = 'step' needs `right` "
                             f"(the strain ahead) to differ from `a` (the strain behind), "
                             f"got both {self.initial['a']!r}")
        if fx["piston"] and self.chain["boundary"] != "fixed":
            raise SceneError(f"{self.source}: [effects] piston needs [chain] boundary = "
                             f"'fixed', got {self.chain['boundary']!r}")
        needs_continuum = bool(self.outputs["scores"])
        if needs_continuum and not self.continuum_methods:
            raise SceneError(f"{self.source}: [outputs] scores need a continuum method: add a "
                             "[solvers.<method>] table (e.g. [solvers.characteristics])")
        given = self.outputs["score_params"] or {}
        if extra := sorted(set(given) - set(self.outputs["scores"])):
            raise SceneError(f"{self.source}: [outputs] score_params sets {extra[0]!r}, "
                             "which is not in [outputs] scores; allowed: "
                             f"{', '.join(self.outputs['scores']) or 'a score listed there'}")
        if self.outputs["scores"] and not self.outputs["profile_times"]:
            raise SceneError(f"{self.source}: [outputs] scores need [outputs] profile_times "
                             "(the times at which lattice and continuum are compared)")

    # -- views -----------------------------------------------------------------------
    @property
    def p(self) -> float:
        return self.material["p"]

    @property
    def delta0(self) -> float:
        return self.material["delta0"]

    @property
    def eps(self) -> float:
        return self.initial["eps"]

    @property
    def continuum_methods(self) -> tuple[str, ...]:
        return tuple(k for k in self.solvers if k != "lattice")

    def to_dict(self) -> dict:
        d = asdict(self)
        d.pop("source")
        out = d["outputs"]
        if out["profile_times"] is not None:
            out["profile_times"] = [str(t) if t.in_ts else t.value
                                    for t in self.outputs["profile_times"]]
        for k in ("detectors", "scores"):
            out[k] = list(out[k])
        if d["effects"]["masses"] is not None:
            d["effects"]["masses"] = list(d["effects"]["masses"])
        return d

    def to_toml(self) -> str:
        """The resolved scene as TOML (every default made explicit)."""
        d = self.to_dict()
        lines = [f"name = {_toml(d['name'])}", f"description = {_toml(d['description'])}"]
        for table in ("material", "initial", "chain", "effects", "outputs", "limits"):
            items = [f"{k} = {_toml(v)}" for k, v in d[table].items() if v is not None]
            if items or table != "limits":
                lines += [f"\n[{table}]", *items]
        if not d["solvers"]:  # no solver at all, not the default lattice
            lines.append("\n[solvers]")
        for name, opts in d["solvers"].items():
            lines.append(f"\n[solvers.{name}]")
            lines += [f"{k} = {_toml(v)}" for k, v in opts.items() if v is not None]
        return "\n".join(lines) + "\n"

    def replace(self, **changes) -> Scene:
        """A new scene with ``{"material.p": 0.5, ...}``-style changes, validated again."""
        d = self.to_dict()
        for key, value in changes.items():
            table, _, k = key.rpartition(".")
            target = d
            for part in table.split(".") if table else []:
                target = target.setdefault(part, {})
            target[k] = value
        return Scene.from_dict(d, source=f"{self.source} (modified)")


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):  # control characters escaped: TOML refuses them raw
        return '"' + "".join(c if c.isprintable() and c not in '"\\' else "\\" + c
                             if c in '"\\' else f"\\U{ord(c):08x}" for c in v) + '"'
    if isinstance(v, int | float):
        return repr(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_toml(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {v!r} as TOML")


def _key(k: str) -> str:
    """A key as written in TOML: bare, or quoted with its control characters escaped."""
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else _toml(k)


def _table(source, table, given, schema) -> dict:
    where = f"[{table}] " if table else ""
    if not isinstance(given, dict):
        raise SceneError(f"{source}: [{table}] must be a table")
    unknown = sorted(set(given) - set(schema))
    if unknown:
        import difflib

        close = difflib.get_close_matches(unknown[0], list(schema), n=1)
        hint = f"; did you mean `{close[0]}`?" if close else ""
        raise SceneError(f"{source}: {where}unknown key `{_key(unknown[0])}`; allowed: "
                         f"{', '.join(schema)}{hint}")
    out = {}
    for key, (check, default) in schema.items():
        if key not in given:
            out[key] = default
            continue
        _refuse_huge(source, f"{where}{key}", given[key])
        try:
            out[key] = check(given[key])
        except _SubkeyError as exc:
            why, _, allowed = str(exc).rpartition("; allowed: ")
            why = f": {why}" if why else ""
            raise SceneError(f"{source}: {where}{key}.{exc.path} = {shown(exc.value)} is not "
                             f"allowed{why}; allowed: {allowed}") from None
        except ValueError as exc:
            raise SceneError(f"{source}: {where}{key} = {shown(given[key])} is not allowed; "
                             f"allowed: {exc}") from None
    return out


#: TOML's integers are 64-bit signed ones (tomllib reads larger ones, Python's ints):
#: the integer keys of a scene (sites, cells, a bead, phases) stay below this.
_INT_LIMIT = 2**63
#: The integers a float can hold (``float(2**1024)`` overflows).
_FLOAT_LIMIT = 2**1024


def _huge(value):
    """The first integer of ``value`` (nested lists and tables too) past a float's range
    (which every number check would meet as an ``OverflowError``)."""
    if isinstance(value, int) and not isinstance(value, bool):
        return value if abs(value) >= _FLOAT_LIMIT else None
    items = value.values() if isinstance(value, dict) else (
        value if isinstance(value, list | tuple) else ())
    return next((h for h in map(_huge, items) if h is not None), None)


def _refuse_huge(source, key: str, value) -> None:
    """A :class:`SceneError` for an integer past a float's range in ``value``, named with
    its key, before a number check meets it as an ``OverflowError``."""
    if _huge(value) is not None:
        text = shown(value)
        text = text if len(text) <= 120 else f"{text[:56]} ... {text[-56:]}"
        raise SceneError(f"{source}: {key} = {text} is not allowed; allowed: numbers within "
                         "a float's range (|x| < 1.8e308)")


def shown(value) -> str:
    """``repr(value)`` with numpy's numbers as Python's (``1e+120``, never
    ``np.float64(1e+120)``), inside lists, tuples and tables too: how a message shows
    a value."""
    return repr(_plain(value))


def _plain(value):
    if type(value).__module__ == "numpy" and hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, list | tuple):
        return type(value)(_plain(x) for x in value)
    if isinstance(value, dict):
        return {k: _plain(x) for k, x in value.items()}
    return value


def _check_integrator(source, name):
    from lattice import INTEGRATORS

    if name not in INTEGRATORS:
        raise SceneError(f"{source}: [solvers.lattice] integrator = {name!r} is not allowed; "
                         f"allowed: {', '.join(INTEGRATORS)}")


def _continuum_options(source, name, opts) -> dict:
    from continuum.solve import get_solver

    own = _table(source, f"solvers.{name}", {k: v for k, v in opts.items()
                                             if k in CONTINUUM_KEYS}, CONTINUUM_KEYS)
    method_opts = {k: v for k, v in opts.items() if k not in CONTINUUM_KEYS}
    for key, value in method_opts.items():
        _refuse_huge(source, f"[solvers.{name}] {key}", value)
    try:
        get_solver(name, **method_opts)
    except (TypeError, ValueError) as exc:
        raise SceneError(f"{source}: [solvers.{name}] {_option_error(name, method_opts, exc)}"
                         ) from None
    return {**own, **method_opts}


def _option_error(name, opts, exc) -> str:
    """The solver's message, or, when it names no option (a value of the wrong type
    reaching a lookup), the option at fault with its value and type."""
    msg = " ".join(str(exc).split())
    if "`" in msg or len(opts) == 0:
        return msg
    import dataclasses

    from continuum.solve import SOLVERS, get_solver

    types = {f.name: f.type for f in dataclasses.fields(SOLVERS[name])}
    if set(opts) - set(types):  # an unknown option: the solver's message lists them
        return msg
    for key, value in opts.items():
        try:
            get_solver(name, **{key: value})
        except (TypeError, ValueError):
            return (f"{key} = {value!r} is not allowed; allowed: a value of type "
                    f"{types[key]} ({msg})")
    return msg


def _scene_text(path) -> tuple[str, str]:
    """The TOML text of a scene file or built-in scene, and its source label."""
    if not Path(path).exists() and str(path) in builtin_scenes():
        return (resources.files("compare.scenes").joinpath(f"{path}.toml").read_text(),
                f"builtin:{path}")
    text = read_input(path, "scene", f"; built-in scenes: {', '.join(builtin_scenes())}")
    return text, str(path)


def builtin_scenes() -> list[str]:
    """Names of the scenes shipped with the package (the paper's panels)."""
    folder = resources.files("compare.scenes")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def names(kind: str) -> list[str]:
    """Registered names of ``kind``: "solvers", "integrators", "scores" or "detectors"."""
    if kind == "solvers":
        from continuum.solve import SOLVERS

        return list(SOLVERS)
    if kind == "integrators":
        from lattice import INTEGRATORS

        return list(INTEGRATORS)
    if kind == "scores":
        from .scores import SCORES

        return list(SCORES)
    if kind == "detectors":
        from .detect import DETECTORS

        return list(DETECTORS)
    raise ValueError(f"`kind` = {kind!r} is unknown; allowed: solvers, integrators, scores, "
                     "detectors")
