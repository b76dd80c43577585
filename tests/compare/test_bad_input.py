"""Bad input to compare: scene files (property-based, valid and invalid), the CLI, and the
public API (Scene.replace, run, the studies).

The contract for a scene file: loading either succeeds, and the scene round-trips through
``to_toml()``/``from_toml`` to an equal scene, or raises :class:`SceneError` whose
message is one line naming the file, the key, the value and what is allowed. Never a
traceback. The CLI turns bad files and arguments into one line on stderr and exit code 2.
"""

from __future__ import annotations

import dataclasses
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compare import cli as compare_cli
from compare.cli import main
from compare.scene import MAX_PHASES, SCENE_SCHEMA, Scene, SceneError, _toml, names
from continuum.solve import SOLVERS

# Bounded and reproducible: the same examples on every machine and in CI.
FUZZ = settings(max_examples=150, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture])
SOURCE = "fuzz/scene-file.toml"
SOLVER_NAMES = names("solvers")
BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


# -- writing any nested data as TOML text ---------------------------------------------
def _key(k: str) -> str:
    return k if BARE_KEY.match(k) else _value(k)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + "".join(c if c.isprintable() and c not in '"\\' else f"\\U{ord(c):08x}"
                             for c in v) + '"'
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else
                                            "-inf" if v == -math.inf else repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def dumps(data: dict) -> str:
    """Top-level scalars first, then one ``[table]`` per dict (``[solvers.x]`` nested)."""
    lines = [f"{_key(k)} = {_value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for name, table in data.items():
        if not isinstance(table, dict):
            continue
        if name == "solvers" and all(isinstance(o, dict) for o in table.values()):
            for method, opts in table.items():
                lines.append(f"[solvers.{_key(method)}]")
                lines += [f"{_key(k)} = {_value(v)}" for k, v in opts.items()]
            continue
        lines.append(f"[{_key(name)}]")
        lines += [f"{_key(k)} = {_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


# -- values: good ones per key, and values that are wrong for that key --------------------
def floats(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


TIMES_GOOD = st.lists(st.one_of(floats(0, 500), st.integers(0, 500),
                                floats(0, 3).map(lambda x: f"{x:g} Ts")), min_size=1,
                      max_size=4)
GOOD = {
    ("", "name"): st.text(max_size=12),
    ("", "description"): st.text(max_size=20),
    ("material", "p"): floats(0.05, 50),
    ("material", "delta0"): floats(0, 10),
    ("initial", "profile"): st.just("sech"),
    ("initial", "a"): floats(1e-4, 10),
    ("initial", "b"): floats(1e-3, 100),
    ("initial", "eps"): floats(1e-3, 10),
    ("initial", "direction"): st.sampled_from([1, -1]),
    ("initial", "center"): floats(-1e3, 1e3),
    ("chain", "sites"): st.one_of(st.just("auto"), st.integers(3, 10**6)),
    ("chain", "boundary"): st.sampled_from(["fixed", "periodic"]),
    ("effects", "contact_loss"): st.just(True),
    ("effects", "damping"): floats(0, 100),
    ("effects", "masses"): st.lists(floats(1e-3, 1e3), min_size=1, max_size=3),
    ("effects", "striker"): st.fixed_dictionaries({"velocity": floats(-10, 10)},
                                                  optional={"bead": st.integers(0, 100)}),
    ("outputs", "profile_times"): TIMES_GOOD,
    ("outputs", "spacetime"): st.booleans(),
    ("outputs", "edges"): st.just(False),
    ("outputs", "shock_time"): st.sampled_from([True, False, "predicted"]),
    ("outputs", "detectors"): st.lists(st.sampled_from(names("detectors")), max_size=2),
    ("outputs", "resolution"): floats(1e-3, 1e6),
    ("outputs", "theta"): floats(0.01, 0.99),
}
NUMBER_RANGES = {("material", "p"): (0, 50, True, False),
                 ("material", "delta0"): (0, 10, False, False),
                 ("initial", "a"): (0, 10, True, False), ("initial", "b"): (0, 100, True, False),
                 ("initial", "right"): (0, 10, False, False),
                 ("initial", "eps"): (0, 10, True, False),
                 ("effects", "damping"): (0, 100, False, False),
                 ("outputs", "resolution"): (0, 1e6, True, False),
                 ("outputs", "theta"): (0, 1, True, True),
                 ("solvers.lattice", "dt"): (0, 1e3, True, False)}
NOT_FINITE = st.sampled_from([math.nan, math.inf, -math.inf])
JUNK = st.one_of(st.text(max_size=8), st.booleans(), st.lists(st.integers(), max_size=2),
                 st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))


def _out_of_range(lo, hi, lo_open, hi_open):
    below = st.floats(max_value=lo, exclude_max=not lo_open, allow_nan=False,
                      allow_infinity=False, min_value=-1e300)
    above = st.floats(min_value=hi, exclude_min=not hi_open, allow_nan=False,
                      allow_infinity=False, max_value=1e300)
    return st.one_of(below, above)


def bad_value(table: str, key: str):
    """Values that the key must refuse."""
    if (table, key) in NUMBER_RANGES:
        return st.one_of(_out_of_range(*NUMBER_RANGES[table, key]), NOT_FINITE,
                         st.text(max_size=6), st.booleans(), st.lists(floats(0, 1), max_size=2))
    if key in ("name", "description", "integrator"):
        return st.one_of(st.integers(), st.floats(), st.booleans(),
                         st.lists(st.text(), max_size=2))
    if key == "sites":
        return st.one_of(st.integers(max_value=2), floats(3, 100), NOT_FINITE, st.text(max_size=4)
                         .filter(lambda s: s != "auto"), st.booleans())
    if key == "profile_times":
        bad_time = st.one_of(st.sampled_from(["0.5 T", "Ts", "0.5Ts s", "half Ts", "-1 Ts",
                                              "1e400", "nan Ts", "inf", "", "0.5 ts", "1..2",
                                              "--1"]),
                             NOT_FINITE, floats(-1e6, -1e-9), st.booleans(), st.lists(
                                 st.integers(), max_size=1))
        return st.one_of(st.just([]), st.lists(bad_time, min_size=1, max_size=2).flatmap(
            lambda bad: TIMES_GOOD.map(lambda good: good + bad)), floats(0, 1),
            st.text(max_size=3))
    if key in ("detectors", "scores"):
        return st.one_of(st.lists(st.text(max_size=6).filter(lambda s: s not in names(key)),
                                  min_size=1, max_size=2), st.text(max_size=4), st.integers(),
                         st.lists(st.integers(), min_size=1, max_size=2))
    if key == "masses":
        return st.one_of(st.just([]), st.lists(floats(-10, 0), min_size=1, max_size=2),
                         st.lists(NOT_FINITE, min_size=1, max_size=2), floats(0.1, 1),
                         st.lists(st.text(max_size=2), min_size=1, max_size=2))
    if key in ("striker", "piston"):
        return st.one_of(st.dictionaries(st.sampled_from(["velocity", "bead", "speed"]),
                                         st.one_of(NOT_FINITE, st.text(max_size=2),
                                                   st.integers(-5, -1)), min_size=1),
                         floats(0, 1), st.just({}), st.lists(st.integers(), max_size=2))
    if key == "direction":
        return st.one_of(st.integers().filter(lambda n: n not in (1, -1)), st.booleans(),
                         st.sampled_from(["+1", "right", 1.5]), NOT_FINITE)
    if key in ("spacetime", "contact_loss", "edges"):
        return st.one_of(st.integers(0, 1), st.sampled_from(["true", "yes", "no"]), NOT_FINITE)
    if key == "shock_time":
        return st.one_of(st.integers(0, 1), st.sampled_from(["yes", "numerical", ""]),
                         NOT_FINITE)
    if key == "center":
        return st.one_of(NOT_FINITE, st.text(max_size=3), st.booleans())
    if key == "profile":
        return st.one_of(st.sampled_from(["steps", "Sech", "gauss"]), st.integers())
    if key == "boundary":
        return st.one_of(st.sampled_from(["free", "open", "Fixed"]), st.integers())
    if key == "cells_per_site":
        return st.one_of(st.integers(max_value=0), floats(1, 8), NOT_FINITE, st.text(max_size=3))
    if key == "max_memory":
        return st.one_of(st.integers(max_value=0), floats(-1e6, 0.99), NOT_FINITE,
                         st.booleans(), st.sampled_from(["lots", "-1 GiB", "", "4 XB", "GiB"]))
    if key == "max_steps":
        return st.one_of(st.integers(max_value=0), floats(-1e6, 0.99), NOT_FINITE,
                         st.booleans(), st.text(max_size=3))
    if key == "phases":
        return st.one_of(st.integers(max_value=0), st.integers(MAX_PHASES + 1, 2**70),
                         floats(1, 8), NOT_FINITE, st.booleans(), st.text(max_size=3))
    if key == "score_params":
        return st.one_of(st.integers(), st.text(max_size=3), st.lists(st.integers(), max_size=2),
                         st.sampled_from([{"nope": {}}, {"onset": {"tolerance": -1.0}},
                                          {"linf": 3}, {"linf": {"region_tol": 2.0}}]))
    raise KeyError((table, key))


def misspell(key: str):
    """A key that is not in the schema: a typo of a real one, or random text."""
    typos = st.sampled_from([key + "s", key[:-1], key.upper(), key.replace("_", "-"),
                             "_" + key, key + "_"])
    return st.one_of(typos, st.text(min_size=1, max_size=8)).filter(
        lambda k: k != key)


# -- scenes --------------------------------------------------------------------------------
@st.composite
def valid_scenes(draw) -> dict:
    """A scene dict that satisfies every rule (values and the cross-table ones)."""
    data: dict = {}
    for table, schema in SCENE_SCHEMA.items():
        keys = [k for k in schema if (table, k) in GOOD]
        chosen = draw(st.lists(st.sampled_from(keys), unique=True, max_size=len(keys))) if keys \
            else []
        values = {k: draw(GOOD[table, k]) for k in chosen}
        if table:
            if values or draw(st.booleans()):
                data[table] = values
        else:
            data.update(values)
    methods = draw(st.lists(st.sampled_from(["characteristics", "lax_oleinik", "godunov",
                                             "muscl"]), unique=True, max_size=2))
    solvers = {}
    if draw(st.booleans()):
        solvers["lattice"] = draw(st.fixed_dictionaries({}, optional={
            "integrator": st.sampled_from(names("integrators")), "dt": floats(1e-3, 10)}))
    for m in methods:
        solvers[m] = draw(st.fixed_dictionaries({}, optional={
            "cells_per_site": st.integers(1, 8), "theta": floats(0.05, 0.95)}))
    if solvers:
        data["solvers"] = solvers
    outputs = data.setdefault("outputs", {})
    if methods and outputs.get("profile_times") and draw(st.booleans()):
        outputs["scores"] = draw(st.lists(st.sampled_from(names("scores")), unique=True,
                                          min_size=1, max_size=3))
    if draw(st.booleans()):  # the bonded law needs an integer p
        data.setdefault("effects", {})["contact_loss"] = False
        data.setdefault("material", {})["p"] = draw(st.integers(1, 5))
    if data.get("chain", {}).get("boundary", "fixed") == "fixed" and draw(st.booleans()):
        data.setdefault("effects", {})["piston"] = {"velocity": draw(floats(1e-3, 5))}
    return data


def _one_bad_key(draw, data):
    """Replace or add one key of ``data`` with a value it must refuse; (table, key, value)."""
    slots = [(t, k) for t, s in SCENE_SCHEMA.items() for k in s
             if not (t == "" and k in ("name", "description")) and k != "detectors"]
    slots += [("", "name"), ("outputs", "detectors"), ("solvers.lattice", "dt"),
              ("solvers.lattice", "integrator"), ("solvers.characteristics", "cells_per_site")]
    table, key = draw(st.sampled_from(slots))
    value = draw(bad_value(table, key))
    if table.startswith("solvers."):
        data.setdefault("solvers", {}).setdefault(table.split(".")[1], {})[key] = value
    elif table:
        data.setdefault(table, {})[key] = value
    else:
        data[key] = value
    return table, key, value


@st.composite
def scenes_with_one_bad_value(draw):
    data = draw(valid_scenes())
    return (data, *_one_bad_key(draw, data))


@st.composite
def scenes_with_one_bad_key(draw):
    data = draw(valid_scenes())
    table = draw(st.sampled_from([t for t in SCENE_SCHEMA if t]))
    key = draw(st.sampled_from(list(SCENE_SCHEMA[table])))
    wrong = draw(misspell(key))
    if wrong in SCENE_SCHEMA[table]:
        wrong = key + "_typo"
    data.setdefault(table, {})[wrong] = draw(GOOD.get((table, key), st.integers()))
    return data, table, wrong


garbage = st.recursive(
    st.one_of(st.integers(), st.floats(), st.text(max_size=6), st.booleans()),
    lambda inner: st.one_of(st.lists(inner, max_size=3),
                            st.dictionaries(st.text(max_size=6), inner, max_size=3)),
    max_leaves=8)


@st.composite
def any_scenes(draw):
    """Anything from a valid scene to nested garbage, as a dict for :func:`dumps`."""
    kind = draw(st.sampled_from(["valid", "value", "key", "garbage", "tables", "options"]))
    if kind == "valid":
        return draw(valid_scenes())
    if kind == "options":  # every solver, its own option names, any values
        data = draw(valid_scenes())
        method = draw(st.sampled_from(SOLVER_NAMES))
        fields = [f.name for f in dataclasses.fields(SOLVERS[method])]
        data.setdefault("solvers", {})[method] = draw(st.dictionaries(
            st.sampled_from([*fields, "cells_per_site"]), st.one_of(
                garbage, st.sampled_from(["mc", "van_leer", "outflow", "periodic", "euler",
                                          "averages", 0.5, 2, 0, -1, math.nan])),
            max_size=3))
        return data
    if kind == "value":
        return draw(scenes_with_one_bad_value())[0]
    if kind == "key":
        return draw(scenes_with_one_bad_key())[0]
    if kind == "tables":  # real and misspelt table names holding random keys
        tables = st.sampled_from([*SCENE_SCHEMA, "solvers", "materia", "Material", "output",
                                  "solver", "effect"]).filter(bool)
        keys = st.sampled_from([k for s in SCENE_SCHEMA.values() for k in s] + ["q", "P"])
        return draw(st.dictionaries(tables, st.dictionaries(keys, st.one_of(garbage, *GOOD
                                                                           .values()),
                                                            max_size=4), max_size=4))
    return draw(st.dictionaries(st.text(max_size=8), garbage, max_size=5))


def _check_error(exc: SceneError, source=SOURCE):
    msg = str(exc)
    assert len(msg.splitlines()) == 1, msg
    assert msg.startswith(f"{source}: "), msg
    assert exc.__cause__ is None or not isinstance(exc.__cause__, SceneError)
    return msg


def _load_or_refuse(text: str, source=SOURCE):
    """The contract: a scene that round-trips, or a one-line SceneError (returned)."""
    try:
        scene = Scene.from_toml(text, source=source)
    except SceneError as exc:
        _check_error(exc, source)
        return exc
    again = Scene.from_toml(scene.to_toml(), source=source)
    assert again == scene
    assert again.to_toml() == scene.to_toml()
    return scene


# -- scene files: properties ----------------------------------------------------------------
@FUZZ
@given(valid_scenes())
def test_scene_valid_files_load_and_round_trip(data):
    result = _load_or_refuse(dumps(data))
    assert isinstance(result, Scene), f"a valid scene was refused: {result}\n{dumps(data)}"


@FUZZ
@given(scenes_with_one_bad_value())
def test_scene_bad_value_names_file_key_value_and_allowed(case):
    data, table, key, value = case
    with pytest.raises(SceneError) as info:
        Scene.from_toml(dumps(data), source=SOURCE)
    msg = _check_error(info.value)
    where = f"[{table}] " if table else ""
    if key == "score_params" and f"{where}{key}." in msg:  # one entry named: its value
        path, _, rest = msg.split(f"{where}{key}.", 1)[1].partition(" = ")
        leaf = value
        for part in path.split("."):
            leaf = leaf[part]
        assert rest.startswith(repr(leaf)), (leaf, msg)
    else:
        assert f"{where}{key} = " in msg, msg
        shown = repr(_roundtrip_float(value)) if isinstance(value, float) else repr(value)
        assert shown in msg, (shown, msg)
    assert "allowed: " in msg and msg.split("allowed: ", 1)[1].strip(), msg


def _roundtrip_float(x: float) -> float:
    import tomllib

    return tomllib.loads(f"x = {_value(x)}")["x"]


@FUZZ
@given(scenes_with_one_bad_key())
def test_scene_unknown_key_names_file_key_and_allowed_keys(case):
    data, table, wrong = case
    with pytest.raises(SceneError) as info:
        Scene.from_toml(dumps(data), source=SOURCE)
    msg = _check_error(info.value)
    shown = wrong if BARE_KEY.match(wrong) else _toml(wrong)
    assert f"[{table}] unknown key `{shown}`" in msg, msg
    assert "allowed: " + ", ".join(SCENE_SCHEMA[table]) in msg, msg


@FUZZ
@given(any_scenes())
def test_scene_any_table_structure_loads_or_is_one_line(data):
    _load_or_refuse(dumps(data))


@FUZZ
@given(st.one_of(st.text(max_size=60),
                 st.lists(st.sampled_from(["[material]", "p = 1.5", "[[material]]", "p =",
                                           "= 3", "[solvers.lattice]", "[solvers]",
                                           "lattice = 3", "x = [1, ", "'''", "a.b.c = 1",
                                           "[material.p]", "p = 1.5\np = 2", "solvers = 1",
                                           "material = \"x\"", "[outputs]",
                                           "profile_times = []", "\x00", "\ufeff"]),
                          max_size=6).map("\n".join)))
def test_scene_any_text_loads_or_is_one_line(text):
    _load_or_refuse(text)


@pytest.mark.parametrize("value", ["0.5 T", "Ts", "half Ts", "-0.5 Ts", "nan Ts", "1e400",
                                   "inf", "", [], 1e400])
def test_scene_bad_time_spec_is_refused(value):
    text = dumps({"outputs": {"profile_times": value if isinstance(value, list) else [value]}})
    with pytest.raises(SceneError, match=r"\[outputs\] profile_times = .* is not allowed; "
                                         r"allowed: .*time"):
        Scene.from_toml(text, source=SOURCE)


@pytest.mark.parametrize(("text", "match"), [
    ("material = 3\n", r"`material` = 3 is not allowed; allowed: a table"),
    ("solvers = 3\n", r"`solvers` = 3 is not allowed; allowed: a table"),
    ("[solvers]\nlattice = 3\n", r"\[solvers\] lattice = 3 is not allowed; allowed: a table"),
    ('["a\\nb"]\nx = 1\n', r'unknown table \["a\\U0000000ab"\]'),
    ('[material]\n"p\\nq" = 1\n', r'unknown key `"p\\U0000000aq"`'),
    ('[outputs]\nscores = ["\\u001e"]\n', r"scores = \['\\x1e'\] .*\(unknown: '\\x1e'\)"),
    ("[initial]\ndirection = true\n", r"direction = True is not allowed; allowed: one of 1, -1"),
    ("[initial]\ndirection = 1.0\n", r"direction = 1.0 is not allowed; allowed: one of 1, -1"),
    ("[solvers.muscl]\nlimiter = 3\n", r"\[solvers.muscl\] .*limiter.*3"),
    ("[solvers.muscl]\ncfl = nan\n", r"\[solvers.muscl\] .*cfl.*nan"),
    # the solver's own check names the option (a list once crashed its lookup instead)
    ("[solvers.muscl]\nlimiter = [1.0]\n", r"\[solvers.muscl\] `limiter` must be one of "
                                          r"\('minmod', .*\), got \[1.0\]"),
    ("[solvers.godunov]\nboundary = {a = 1}\n", r"\[solvers.godunov\] .*boundary.*'a'"),
    ("[solvers.characteristics]\ncells_per_site = 0\n",
     r"\[solvers.characteristics\] cells_per_site = 0 is not allowed; allowed: an integer"),
    ("[sweep]\nkey = \"material.p\"\nvalues = [1.0, -1.0]\n", r"unknown table \[sweep\]; "
     r"allowed: .*outputs"),
])
def test_scene_structure_errors_name_key_value_and_allowed(text, match):
    with pytest.raises(SceneError, match=match) as info:
        Scene.from_toml(text, source=SOURCE)
    _check_error(info.value)


def test_scene_load_bad_files_are_one_line(tmp_path):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    for path in (binary, folder, tmp_path / "missing.toml"):
        with pytest.raises(SceneError) as info:
            Scene.load(path)
        _check_error(info.value, str(path))


# -- the command line --------------------------------------------------------------------
def _one_error_line(capsys, code, expected=2):
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == expected, captured
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err
    return lines[0]


@settings(FUZZ, max_examples=60)
@given(st.one_of(scenes_with_one_bad_value().map(lambda c: c[0]),
                 scenes_with_one_bad_key().map(lambda c: c[0])),
       st.sampled_from([["run"], ["run", "--dry-run"], ["converge"], ["work-precision"]]))
def test_cli_bad_scene_files_exit_2_one_line(tmp_path_factory, capsys, data, command):
    folder = tmp_path_factory.mktemp("bad")
    path = folder / "scene.toml"
    path.write_text(dumps(data), encoding="utf-8")
    argv = [command[0], str(path), *command[1:], "--out", str(folder / "out")]
    line = _one_error_line(capsys, main(argv))
    assert line.startswith(f"hertzshock: error: {path}: "), line
    assert not (folder / "out").exists()


@pytest.fixture
def bad_scene(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[material]\np = nan\n")
    return path


CLI_BAD = [
    (["run", "{bad}", "--out", "{tmp}/out"], r"bad.toml: \[material\] p = nan"),
    (["run", "{tmp}/missing.toml"], r"missing.toml: cannot read the scene file"),
    (["run", "no_such_scene"], r"no_such_scene: cannot read the scene file"),
    (["run", "{bad}", "--dry-run"], r"p = nan is not allowed"),
    (["run"], r"error: the following arguments are required: scene"),
    (["run", "fig1a", "--bogus"], r"unrecognized arguments: --bogus"),
    (["reproduce", "--quick", "--nope"], r"unrecognized arguments: --nope"),
    (["methods", "extra"], r"unrecognized arguments: extra"),
    (["converge", "{bad}", "--out", "{tmp}/c"], r"p = nan is not allowed"),
    (["converge", "fig1a", "--levels", "0", "--out", "{tmp}/c"], r"`levels` .*got 0"),
    (["converge", "fig1a", "--levels", "two"], r"--levels: invalid int value: 'two'"),
    (["converge", "fig1a", "--methods", "nosuch", "--out", "{tmp}/c"], r"nosuch"),
    (["work-precision", "fig1a", "--repeats", "0", "--out", "{tmp}/w"], r"`repeats` .*got 0"),
    (["work-precision", "{tmp}/missing.toml"], r"cannot read the scene file"),
    (["shock-time", "--p", "nan", "--delta0", "0"], r"`p`"),
    (["shock-time", "--p", "abc", "--delta0", "0"], r"abc"),
    (["shock-time", "--p", "1.5", "--delta0", "-1"], r"`delta0`"),
    (["run", "fig1b", "--out", "{bad}"], r"`--out` = '.*bad.toml': .* is not a folder"),
    (["reproduce", "--out", "{bad}/sub"], r"`--out` = .* is not a folder; allowed: a writable"),
    (["converge", "fig1a", "--out", "{bad}"], r"`--out` .* is not a folder"),
    (["work-precision", "fig1a", "--levels", "1", "--out", "{tmp}/w"], r"`levels` .*got 1"),
    (["bench", "nosuch"], r"invalid choice: 'nosuch'"),
    (["bench"], r"the following arguments are required: TOOL"),
    (["run", "--out", "{tmp}/out"], r"required: scene \(a scene file .*hertzshock run --list"),
    (["run", "fig1b", "-v", "-q"], r"`--verbose` and `--quiet` exclude each other"),
    (["no-such-command"], r"invalid choice: 'no-such-command'"),
]


@pytest.mark.parametrize(("argv", "match"), CLI_BAD)
def test_cli_bad_argument_exits_2_one_line(argv, match, tmp_path, bad_scene, capsys):
    argv = [a.format(tmp=tmp_path, bad=bad_scene) for a in argv]
    line = _one_error_line(capsys, main(argv))
    assert re.search(match, line), line
    assert not any(p.name in ("out", "c", "w") for p in tmp_path.iterdir())


@pytest.mark.parametrize("argv", [["bench", "lattice", "--nope"], ["bench", "fv", "--nope"],
                                  ["bench", "continuum", "--nope"], ["demo", "--nope"],
                                  ["demo", "--out"], ["bench", "hard-continuum", "--nope"]])
def test_cli_tool_and_demo_parsers_exit_2_one_line(argv, capsys):
    line = _one_error_line(capsys, main(argv))
    prog = " ".join(["hertzshock", *argv[:2 if argv[0] == "bench" else 1]])
    assert line.startswith(f"{prog}: error: "), line
    assert re.search(r"error: (unrecognized arguments: --nope|argument --out: expected one "
                     rf"argument) \(see `{prog} --help`\)$", line), line
    assert "error" in vars(compare_cli.Parser)  # a subclass says it in one line


def test_cli_no_command_is_one_line(capsys):
    line = _one_error_line(capsys, main([]))
    assert line == ("hertzshock: error: the following arguments are required: command "
                    "(see `hertzshock --help`)")


def test_cli_run_unwritable_out_exits_2_one_line(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    scene = tmp_path / "s.toml"
    scene.write_text('[material]\np = 1.5\ndelta0 = 0.01\n[outputs]\nshock_time = "predicted"\n')
    line = _one_error_line(capsys, main(["run", str(scene), "--out", str(blocker / "out")]))
    assert "a_file" in line
    assert blocker.read_text() == "not a folder"


def _console_script() -> Path:
    return Path(sys.executable).with_name("hertzshock")


@pytest.mark.skipif(not _console_script().exists(), reason="console script not installed")
@pytest.mark.parametrize(("argv", "match"), [
    (["run", "{bad}", "--out", "{tmp}/out"], r"^hertzshock: error: .*bad.toml: \[material\] "
                                             r"p = nan is not allowed; allowed: a finite"),
    (["converge", "fig1a", "--levels", "x"], r"^hertzshock converge: error: argument --levels"),
])
def test_console_script_bad_input_exits_2_one_line(argv, match, tmp_path, bad_scene):
    argv = [a.format(tmp=tmp_path, bad=bad_scene) for a in argv]
    proc = subprocess.run([str(_console_script()), *argv], capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2, proc.stderr
    assert len(lines) == 1 and re.search(match, lines[0]), proc.stderr
    assert proc.stdout == "" and not (tmp_path / "out").exists()


# -- the public API of compare ---------------------------------------------------------------
BASE = Scene.from_toml('[material]\np = 1.5\ndelta0 = 0.01\n[solvers.characteristics]\n'
                       '[outputs]\nprofile_times = [0.0, "0.5 Ts"]\n', source="base.toml")


@pytest.mark.parametrize(("changes", "match"), [
    ({"material.p": -2.0}, r"\[material\] p = -2.0 is not allowed; allowed: a finite number "
                           r"in \(0, 50\]"),
    ({"material.p": math.nan}, r"p = nan is not allowed"),
    ({"material.p": "1.5"}, r"p = '1.5' is not allowed; allowed: a number"),
    ({"material.q": 1.0}, r"\[material\] unknown key `q`"),
    ({"initial.eps": 0.0}, r"eps = 0.0 is not allowed; allowed: a finite number in \(0, 10\]"),
    ({"initial.eps": math.inf}, r"eps = inf is not allowed"),
    ({"chain.sites": 2}, r"sites = 2 is not allowed; allowed: an integer >= 3"),
    ({"chain.sites": 10.0}, r"sites = 10.0 is not allowed"),
    ({"outputs.profile_times": []}, r"profile_times = \[\] is not allowed"),
    ({"outputs.profile_times": ["0.5 T"]}, r"profile_times = \['0.5 T'\] is not allowed"),
    ({"outputs.scores": ["l3"]}, r"scores = \['l3'\] is not allowed; allowed: names from"),
    ({"solvers.lattice": {"integrator": "rk4"}}, r"integrator = 'rk4' is not allowed"),
    ({"solvers.muscl": {"limiter": "superbee2"}}, r"\[solvers.muscl\] .*`limiter`"),
    ({"solvers.nosuch": {}}, r"unknown table \[solvers.nosuch\]"),
    ({"nosuch.key": 1}, r"unknown table \[nosuch\]"),
])
def test_scene_replace_bad_values_name_key_value_and_allowed(changes, match):
    with pytest.raises(SceneError, match=match) as info:
        BASE.replace(**changes)
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("base.toml (modified): ")


@pytest.mark.parametrize(("value", "error", "match"), [
    (None, TypeError, r"`scene` must be a Scene, a scene file or a built-in scene name, "
                      r"got None"),
    (3.0, TypeError, r"`scene` must be a Scene.*got 3.0"),
    ("nosuch_scene", SceneError, r"nosuch_scene: cannot read the scene file"),
])
def test_run_refuses_what_is_not_a_scene(value, error, match):
    from compare.run import run

    with pytest.raises(error, match=match):
        run(value)


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"levels": 0}, ValueError, r"`levels` must be an integer with 2 <= levels <= 12, got 0"),
    ({"levels": 13}, ValueError, r"`levels` .* got 13"),
    ({"levels": 2.5}, ValueError, r"`levels` must be an integer .* got 2.5"),
    ({"levels": True}, ValueError, r"`levels` must be an integer .* got True"),
    ({"repeats": 0}, ValueError, r"`repeats` must be an integer with 1 <= repeats <= 100, "
                                 r"got 0"),
    ({"cells": -4}, ValueError, r"`cells` must be an integer with 1 <= cells .* got -4"),
    ({"dt": math.nan}, ValueError, r"`dt` must be a finite number with 0 < dt, got nan"),
    ({"dt": -1.0}, ValueError, r"`dt` must be a finite number with 0 < dt, got -1.0"),
    ({"methods": ["nosuch"]}, ValueError, r"`methods` entry 'nosuch' is not a continuum "
                                          r"solver or lattice integrator; allowed: \("),
    ({"methods": ["auto"]}, ValueError, r"`methods` entry 'auto' .*allowed"),
    ({"metric": "l3"}, ValueError, r"`metric` must be one of \('l1', 'l2', 'linf'\), "
                                   r"got 'l3'"),
    ({"options": 3}, TypeError, r"`options` must be a dict \{solver name: \{option: value\}\}, "
                                r"got 3"),
    ({"options": {"nosuch": {}}}, ValueError, r"`options` key 'nosuch' is not a continuum "
                                              r"solver; allowed: \('characteristics'"),
    ({"options": {"muscl": 3}}, TypeError, r"`options`\['muscl'\] must be a dict of muscl's "
                                           r"options, got 3"),
    ({"options": {"muscl": {"limiter": "x"}}}, ValueError, r"`options`\['muscl'\]: `limiter` "
                                                           r"must be one of .* got 'x'"),
    ({"options": {"godunov": {"width": 2}}}, TypeError, r"`options`\['godunov'\]: .*no "
                                                        r"option.*width.*allowed"),
])
@pytest.mark.parametrize("study", ["converge", "work_precision"])
def test_studies_refuse_bad_parameters(study, kwargs, error, match):
    from compare import studies

    with pytest.raises(error, match=match):
        getattr(studies, study)("fig1a", **kwargs)


@pytest.mark.parametrize(("cases", "error", "match"), [
    ("nosuch_scene", SceneError, r"nosuch_scene: cannot read the scene file"),
    ([], TypeError, r"`cases` must be a Scene, a scene name.*got \[\]"),
    ([1, 2], TypeError, r"`cases` must be .*got \[1, 2\]"),
])
def test_studies_refuse_bad_cases(cases, error, match):
    from compare.studies import converge

    with pytest.raises(error, match=match):
        converge(cases)


def test_scene_dataclass_fields_are_what_dumps_writes():
    # the fuzzing writer knows every table of the schema: a new table must be added here
    assert {f.name for f in dataclasses.fields(Scene)} == {
        "name", "description", "source", "solvers", *(t for t in SCENE_SCHEMA if t)}


def test_scene_phases_are_bounded_and_a_byte_order_mark_is_dropped():
    base = "[outputs]\nprofile_times = [1]\nphases = {}\n"
    assert Scene.from_toml(base.format(MAX_PHASES)).outputs["phases"] == MAX_PHASES == 64
    with pytest.raises(SceneError, match=r"^s.toml: \[outputs\] phases = 65 is not allowed; "
                                         r"allowed: an integer in \[1, 64\]"):
        Scene.from_toml(base.format(65), source="s.toml")
    text = base.format(4)
    assert Scene.from_toml("\ufeff" + text) == Scene.from_toml(text)


def test_scene_messages_show_python_numbers_not_numpy_reprs():
    import numpy as np

    with pytest.raises(SceneError) as info:
        Scene.from_dict({"material": {"p": np.float64(60.0)}}, source="s.toml")
    assert "p = 60.0 is not allowed" in str(info.value) and "np." not in str(info.value)
