r"""``fields.nc``: a scene's result as one CF-1.8 NetCDF file, and back.

:func:`fields_dataset` builds the ``xarray.Dataset`` that ``hertzshock run`` writes as
``fields.nc``; :func:`result_parts` reads one back into the parts of a
:class:`~compare.result.SceneResult` (what :func:`compare.load` returns). The file holds
everything the report shows, so ``hertzshock plot DIR`` redraws it without computing.

Layout (every variable and coordinate has ``units`` and ``long_name``; all quantities
are nondimensional, ``units = "1"``, the scaling in ``long_name`` / ``comment``):

* coordinates ``t`` (lattice time of the snapshots), ``continuum_time`` (``T = eps
  t``), ``n`` (contact index, ``axis = "X"``), ``X = eps n``, ``bead``, ``t_record``
  (the space-time record);
* the lattice: ``lattice_strain(t, n)``, ``lattice_velocity(t, bead)``,
  ``lattice_energy(t)``, ``lattice_record_strain(t_record, n)`` and the initial state as
  data, ``lattice_initial_strain(n)``, ``lattice_initial_displacement(bead)``,
  ``lattice_initial_velocity(bead)``; the integrator, ``dt``, steps and the chain are
  attributes of ``lattice_strain`` (and ``integrator``/``dt`` of the record too);
* each continuum method on its own cells: ``continuum_<method>(t, x_<method>)`` (its own
  ``t_<method>`` when its times differ; its exact ``T`` in ``continuum_time_<method>``),
  its options, flux, grid and cost as attributes;
* the aligned view, every method on the lattice's points ``X = eps n`` at the lattice
  times: ``continuum(method, t, n)``, ``residual(method, t, n) = lattice - continuum``
  (NaN where a method has no snapshot) and ``amplitude(method)``: one method's residual
  is ``ds.residual.sel({"method": "wave_propagation"})`` (a dict, because ``sel``'s own
  keyword ``method`` would take ``sel(method=...)`` for its matching rule and select
  nothing);
* the shock times: ``numerical_shock_time(detector)`` and global
  ``predicted_shock_time``; the score records, the detector sensitivity, timings and
  versions as small tables (one dimension each, one variable per column);
* global attributes: ``Conventions``, ``title``, ``history`` (UTC time and command
  line), ``source`` (hertzshock version and git commit), ``references`` (the paper),
  ``date_created``, the scene parameters typed (``p``, ``delta0``, ``eps``,
  ``initial_a``, ``chain_sites``, ...), the planned ``plan_sites`` and ``plan_center``,
  and ``scene_toml``, the resolved scene itself.

Nested provenance (``meta`` of a run or field) is flattened into attributes
``meta__<key>__<subkey>``: numbers, strings and numeric lists as themselves, booleans as
bytes (``int8``), ``None`` as ``<name>__none = 1`` and anything else as
``<name>__json``, so reading gives back the same values (tuples come back as lists).
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import shlex
import sys
import types

import numpy as np

from ._io import COMMAND
from .citation import paper_reference, source

__all__ = ["COMMAND", "CONVENTIONS", "describe_summary", "fields_dataset", "flatten",
           "global_attrs", "read_table", "result_parts", "table_variables", "unflatten"]

#: The CF version the attributes follow.
CONVENTIONS = "CF-1.8"
#: Separator of nested keys in flattened attribute names.
SEP = "__"
_INT32 = 2**31 - 1
_NONDIM = "1"


# --- nested dicts <-> typed attributes ---------------------------------------------------

def _is_number(v) -> bool:
    return isinstance(v, int | float | np.integer | np.floating) and not isinstance(
        v, bool | np.bool_)


def flatten(d: dict, prefix: str) -> dict:
    """Typed attributes ``<prefix>__<key>...`` of the nested dict ``d`` (see the module
    docstring); :func:`unflatten` reverses it."""
    out = {}
    for key, v in d.items():
        name = f"{prefix}{SEP}{key}"
        if isinstance(v, dict) and v:
            out.update(flatten(v, name))
        elif v is None:
            out[f"{name}{SEP}none"] = np.int8(1)
        elif isinstance(v, bool | np.bool_):
            out[name] = np.int8(bool(v))
        elif _is_number(v) and not (isinstance(v, int | np.integer) and abs(int(v)) > _INT32):
            out[name] = np.int32(v) if isinstance(v, int | np.integer) else np.float64(v)
        elif isinstance(v, str) and v:
            out[name] = v
        elif (isinstance(v, list | tuple | np.ndarray) and len(v)
              and all(isinstance(x, float | np.floating) for x in v)):
            out[name] = np.asarray(v, dtype=np.float64)
        else:
            out[f"{name}{SEP}json"] = json.dumps(_plain_json(v))
    return out


def _plain_json(v):
    from ._io import plain

    return plain(v, keep_nonfinite=True)


def _value(v):
    if isinstance(v, np.ndarray):
        if v.dtype == np.int8:
            return [bool(x) for x in v] if v.ndim else bool(v)
        return v.tolist() if v.ndim else v.item()
    if isinstance(v, np.int8):
        return bool(v)
    if isinstance(v, np.generic):
        return v.item()
    return v


def unflatten(attrs: dict, prefix: str) -> dict:
    """The nested dict that :func:`flatten` wrote under ``prefix`` (attribute order)."""
    out: dict = {}
    head = prefix + SEP
    for name, v in attrs.items():
        if not name.startswith(head):
            continue
        path = name[len(head):].split(SEP)
        if path[-1] == "none":
            path, value = path[:-1], None
        elif path[-1] == "json":
            path, value = path[:-1], json.loads(v)
        else:
            value = _value(v)
        target = out
        for part in path[:-1]:
            target = target.setdefault(part, {})
        target[path[-1]] = value
    return out


# --- lists of records <-> one dimension of column variables --------------------------------

_MISSING = object()


#: Suffix of the variable that keeps each table record's key order.
ORDER = "__keys"


def table_variables(name: str, records: list, long_name: str) -> dict:
    """Variables ``<name>_<key>`` over the dimension ``<name>``, one per key of the
    ``records`` (dicts), the key also in the attribute ``column`` (a name that would
    differ from another only in case gets the column's index appended). Numeric columns
    are float64 with the cells that were ints, booleans, None or missing listed in the
    attributes ``int_at``, ``bool_at``, ``none_at``, ``missing_at``; string columns
    likewise (None and missing as ""); any other column holds each cell as JSON
    (``encoding = "json"``)."""
    columns = list(dict.fromkeys(k for r in records for k in r))
    out = {}
    taken: set[str] = set()
    for i, key in enumerate(columns):
        cells = [r.get(key, _MISSING) for r in records]
        where = {kind: [i for i, c in enumerate(cells) if test(c)] for kind, test in (
            ("missing_at", lambda c: c is _MISSING), ("none_at", lambda c: c is None),
            ("bool_at", lambda c: isinstance(c, bool | np.bool_)),
            ("int_at", lambda c: isinstance(c, int | np.integer)
             and not isinstance(c, bool | np.bool_)))}
        present = [c for c in cells if c is not _MISSING and c is not None]
        attrs = {"long_name": f"{long_name}: {key}", "units": _NONDIM, "column": str(key)}
        if all(_is_number(c) or isinstance(c, bool | np.bool_) for c in present):
            data = np.array([np.nan if c is _MISSING or c is None else float(c)
                             for c in cells], dtype=np.float64)
        elif all(isinstance(c, str) for c in present):
            data = np.array(["" if c is _MISSING or c is None else c for c in cells],
                            dtype=str)
            where.pop("int_at"), where.pop("bool_at")
            del attrs["units"]
        else:
            data = np.array(["" if c is _MISSING else json.dumps(_plain_json(c))
                             for c in cells], dtype=str)
            where = {"missing_at": where["missing_at"]}
            attrs["encoding"] = "json"
            del attrs["units"]
        attrs.update({k: np.asarray(v, dtype=np.int32) for k, v in where.items() if v})
        var = f"{name}_{key}"
        if var.lower() in taken:  # CF: names must differ by more than case (t and T)
            var = f"{name}_{key}_{i}"
        taken.add(var.lower())
        out[var] = ((name,), data, attrs)
    # each record's own key order (records with other keys interleave their columns)
    out[f"{name}{ORDER}"] = ((name,), np.array([json.dumps([str(k) for k in r])
                                                for r in records], dtype=str),
                             {"long_name": f"{long_name}: the record's keys in order"})
    return out


def read_table(ds, name: str) -> list[dict]:
    """The records that :func:`table_variables` wrote under ``name`` ([] if none)."""
    if name not in ds.dims:
        return []
    size = ds.sizes[name]
    records: list[dict] = [{} for _ in range(size)]
    head = f"{name}_"
    for var in ds.data_vars:
        if not var.startswith(head) or ds[var].dims != (name,) or var == f"{name}{ORDER}":
            continue
        da = ds[var]
        key = str(da.attrs.get("column", var[len(head):]))
        at = {k: set(np.atleast_1d(da.attrs.get(k, [])).tolist())
              for k in ("missing_at", "none_at", "bool_at", "int_at")}
        values = da.values
        for i in range(size):
            if i in at["missing_at"]:
                continue
            v = values[i]
            if i in at["none_at"]:
                cell = None
            elif da.attrs.get("encoding") == "json":
                cell = json.loads(str(v))
            elif i in at["bool_at"]:
                cell = bool(v)
            elif i in at["int_at"]:
                cell = int(v)
            else:
                cell = str(v) if isinstance(v, str | np.str_) else float(v)
            records[i][key] = cell
    if f"{name}{ORDER}" in ds:
        orders = [json.loads(str(v)) for v in ds[f"{name}{ORDER}"].values]
        records = [{k: r[k] for k in order if k in r} for r, order in zip(records, orders,
                                                                         strict=True)]
    return records


# --- the dataset -------------------------------------------------------------------------

def _nd(long_name: str, **more) -> dict:
    return {"units": _NONDIM, "long_name": long_name, **more}


def _scene_attrs(scene) -> dict:
    """``p``, ``delta0``, ``eps`` and every scalar scene key as ``<table>_<key>``."""
    attrs = {"scene_name": str(scene.name), "eps": float(scene.eps), "p": float(scene.p),
             "delta0": float(scene.delta0)}
    source_ = getattr(scene, "source", None)
    if source_ is not None:
        attrs["scene_source"] = str(source_)
    attrs["scene_toml"] = scene.to_toml()
    for table, values in scene.to_dict().items():
        if not isinstance(values, dict):
            continue
        for key, v in values.items():
            name = f"{table}_{key}"
            if isinstance(v, bool):
                attrs[name] = np.int8(v)
            elif _is_number(v):
                attrs[name] = np.int32(v) if isinstance(v, int) else np.float64(v)
            elif isinstance(v, str) and v:
                attrs[name] = v
            elif isinstance(v, list) and v and all(isinstance(x, str) for x in v):
                attrs[name] = " ".join(v)
    return attrs


def _lattice_vars(run, eps: float, data: dict, coords: dict) -> None:
    t = np.asarray(run.t, dtype=float)
    n = np.asarray(run.n)
    coords.update(
        t=("t", t, _nd("lattice time t of the snapshots (nondimensional)")),
        n=("n", n, _nd("contact index n (contact n joins beads n-1 and n)", axis="X")),
        X=("n", eps * n.astype(float), _nd("continuum position X = eps n")),
        bead=("bead", np.arange(np.shape(run.velocity)[1]), _nd("bead index")))
    meta = dict(run.meta)
    initial = meta.pop("initial_state", None)
    attrs = _nd("lattice contact strain y_n = u_(n-1) - u_n (positive in compression)",
                **flatten(_plain_json(run.stats), "stats"), **flatten(meta, "meta"))
    data["lattice_strain"] = (("t", "n"), np.asarray(run.strain), attrs)
    data["lattice_velocity"] = (("t", "bead"), np.asarray(run.velocity),
                                _nd("bead velocity du_n/dt"))
    check = {k: v for k, v in _plain_json(run.stats).items()
             if k.startswith("energy_") and v is not None}
    data["lattice_energy"] = (("t",), np.asarray(run.energy),
                              _nd("total energy H = sum v^2/2 + sum W(y)", **check))
    if isinstance(initial, dict):
        for key, dim, what in (("strain", "n", "initial contact strain y_n(0)"),
                               ("displacement", "bead", "initial bead displacement u_n(0)"),
                               ("velocity", "bead", "initial bead velocity v_n(0)")):
            if initial.get(key) is not None:
                data[f"lattice_initial_{key}"] = ((dim,), np.asarray(initial[key]), _nd(what))
        scalars = {k: v for k, v in initial.items()
                   if k not in ("strain", "displacement", "velocity")}
        data["lattice_strain"][2].update(flatten(scalars, "initial_state"))
    if run.record_t is not None:
        coords["t_record"] = ("t_record", np.asarray(run.record_t, dtype=float),
                              _nd("lattice time t of the space-time record"))
        data["lattice_record_strain"] = (
            ("t_record", "n"), np.asarray(run.record_strain),
            _nd("lattice contact strain y_n on the space-time record",
                integrator=str(run.stats.integrator),
                dt=np.float64(math.nan if run.stats.dt is None else run.stats.dt),
                record_interval=np.float64(np.nan if meta.get("record") is None
                                           else meta["record"])))


def _continuum_vars(result, eps: float, data: dict, coords: dict) -> None:
    t_shared = coords["t"][1] if "t" in coords else None
    for method, field in result.continuum.items():
        t = np.asarray(field.t, dtype=float) / eps
        if t_shared is None:
            t_shared = t
            coords["t"] = ("t", t, _nd("lattice time t of the snapshots (nondimensional)"))
        same = t.shape == t_shared.shape and np.allclose(t, t_shared)
        tdim = "t" if same else f"t_{method}"
        if tdim not in coords:
            coords[tdim] = (tdim, t, _nd(f"lattice time t = T / eps of the {method} "
                                         "snapshots"))
        coords[f"x_{method}"] = (f"x_{method}", np.asarray(field.x, dtype=float),
                                 _nd(f"continuum position X of the {method} cell centres"))
        coords[f"continuum_time_{method}"] = (tdim, np.asarray(field.t, dtype=float),
                                 _nd(f"continuum time T of the {method} snapshots"))
        attrs = _nd(f"continuum strain Y(X, T = eps t) ({method}, "
                    f"{field.meta.get('values', 'averages')})",
                    **flatten(_plain_json(field.stats), "stats"), **flatten(field.meta, "meta"))
        data[f"continuum_{method}"] = ((tdim, f"x_{method}"), np.asarray(field.strain), attrs)
        if field.velocity is not None:
            data[f"continuum_{method}_velocity"] = (
                (tdim, f"x_{method}"), np.asarray(field.velocity),
                _nd(f"continuum W = -(bead velocity) ({method})"))


def _aligned_vars(result, eps: float, data: dict, coords: dict) -> list[str]:
    """The aligned view over ``method``; returns the methods of ``result.aligned``."""
    from .align import align

    run = result.lattice
    if run is None or not result.continuum:
        return []
    t = np.asarray(run.t, dtype=float)
    methods = list(result.continuum)
    view = np.full((len(methods), t.size, np.size(run.n)), np.nan)
    amplitude = np.full(len(methods), np.nan)
    for i, method in enumerate(methods):
        al = result.aligned.get(method)
        if al is None:
            field = result.continuum[method]
            keep = np.isclose(t[:, None] * eps, np.asarray(field.t)[None, :], rtol=1e-12,
                              atol=1e-300).any(axis=1)
            if not keep.any():
                continue
            sub = types.SimpleNamespace(t=t[keep], n=run.n, strain=run.strain[keep])
            al = align(sub, field, eps, amplitude=1.0, outside="nan")
            rows = keep
        else:
            rows = np.isin(t, al.t)
            amplitude[i] = al.amplitude
        view[i, rows] = al.continuum
    coords["method"] = ("method", np.array(methods, dtype=str),
                        {"long_name": "continuum method"})
    data["continuum"] = (("method", "t", "n"), view,
                         _nd("continuum strain Y(eps n, eps t) at the lattice points "
                             "(linear interpolation of the cell values; NaN: no snapshot)"))
    data["residual"] = (("method", "t", "n"), np.asarray(run.strain)[None] - view,
                        _nd("lattice strain - continuum strain at the lattice points"))
    data["amplitude"] = (("method",), amplitude,
                         _nd("reference strain of the relative scores (NaN: not scored)"))
    return [m for m in methods if m in result.aligned]


def _shock_vars(shock, data: dict, coords: dict, attrs: dict) -> None:
    predicted = None if shock is None else shock.predicted
    attrs["predicted_shock_time"] = np.float64(math.nan if predicted is None else predicted)
    if shock is None:
        return
    attrs.update(flatten({"predicted": shock.predicted, "degenerate": shock.degenerate,
                          "reason": shock.reason, "resolution": shock.resolution}, "shock"))
    names = list(shock.numerical)
    coords["detector"] = ("detector", np.array(names, dtype=str),
                          {"long_name": "shock detector"})
    data["numerical_shock_time"] = (
        ("detector",), np.array([np.nan if shock.numerical[k] is None
                                 else float(shock.numerical[k]) for k in names]),
        _nd("first lattice time the detector tripped (NaN: never)"))
    params = [{"detector": d, "parameter": k, "value": v}
              for d, ps in shock.detectors.items() for k, v in ps.items()]
    data.update(table_variables("detector_parameter", params, "shock detector parameter"))
    data.update(table_variables("sensitivity", list(shock.sensitivity),
                                "shock time against the detector settings"))


def global_attrs(title: str, *, command: str | None = None,
                 history: str | None = None) -> dict:
    """The global attributes of every NetCDF file hertzshock writes: ``Conventions``,
    ``title``, ``institution``, ``source``, ``history`` (earlier lines, then the UTC time
    and the command line: ``command``, else :data:`COMMAND`, else ``sys.argv``),
    ``references``, ``date_created`` and ``comment`` (the units)."""
    now = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    command = command if command is not None else COMMAND.get() or shlex.join(sys.argv)
    line = f"{now}: {command}"
    return {"Conventions": CONVENTIONS, "title": title,
            "institution": "hertzshock developers", "source": source(),
            "history": line if not history else f"{history}\n{line}",
            "references": paper_reference(), "date_created": now,
            "comment": "Nondimensional chain units: lattice time t and contact index n; the "
                       "continuum's X = eps n and T = eps t; strain positive in compression "
                       "(units 1)."}


#: What the columns of a sweep's summary.nc are (the rest: the column's name).
SUMMARY_NAMES = {
    "predicted": "predicted shock time t_s (lattice time)",
    "numerical": "numerical shock time T_S of the hump detector (lattice time)",
    "seconds": "wall seconds of the point", "point": "point index",
    "p": "exponent p", "delta0": "precompression delta0", "eps": "long-wave scale eps",
    "a": "pulse amplitude a", "b": "pulse inverse width b", "status": "point status",
    "error": "error of a failed point", "key": "content key of the point",
}


def describe_summary(ds):
    """``ds`` (a sweep's point table) with ``long_name`` on every variable and
    coordinate and ``units = "1"`` on the numeric ones (every quantity is
    nondimensional); attributes already set are kept."""
    for name in (*ds.data_vars, *ds.coords):
        attrs = ds[name].attrs
        what = SUMMARY_NAMES.get(name) or (
            f"numerical shock time of the {name[len('numerical_'):]} detector (lattice time)"
            if name.startswith("numerical_") else name.replace("_", " "))
        attrs.setdefault("long_name", what)
        if ds[name].dtype.kind in "fiub":
            attrs.setdefault("units", _NONDIM)
    return ds


def fields_dataset(result, *, command: str | None = None, history: str | None = None):
    """The result's fields as one CF-style ``xarray.Dataset`` (what ``fields.nc``
    holds; the layout is in the module docstring).

    Parameters
    ----------
    result : SceneResult
    command : str, optional
        The command line for ``history`` (default: :data:`COMMAND`, else ``sys.argv``).
    history : str, optional
        Earlier ``history`` lines to keep (a re-plotted folder appends its command).

    Returns
    -------
    xarray.Dataset
    """
    import xarray as xr

    scene = result.scene
    eps = float(scene.eps)
    data: dict = {}
    coords: dict = {}
    if result.lattice is not None:
        _lattice_vars(result.lattice, eps, data, coords)
    _continuum_vars(result, eps, data, coords)
    scored = _aligned_vars(result, eps, data, coords)
    if "t" in coords:
        coords["continuum_time"] = ("t", eps * coords["t"][1], _nd("continuum time T = eps t"))
    attrs = global_attrs(f"hertzshock fields: {scene.name}", command=command, history=history)
    attrs.update(_scene_attrs(scene))
    plan = getattr(result, "plan", None)
    for key in ("sites", "center", "t_s", "lattice_end", "record"):
        value = getattr(plan, key, None)
        if _is_number(value):
            attrs[f"plan_{key}"] = np.float64(value) if key != "sites" else np.int32(value)
    if result.continuum:  # the file's variable order is the backend's, not this one
        attrs["continuum_methods"] = " ".join(result.continuum)
    if scored:
        attrs["scored_methods"] = " ".join(scored)
    _shock_vars(result.shock, data, coords, attrs)
    data.update(table_variables("scores", list(result.scores), "score record"))
    data.update(table_variables("timings", [{"stage": k, "seconds": v}
                                            for k, v in result.timings.items()],
                                "wall seconds of a stage"))
    data.update(table_variables("versions", [{"package": k, "version": v}
                                             for k, v in result.versions.items()],
                                "package version"))
    ds = xr.Dataset(data, coords={k: v for k, v in coords.items()}, attrs=attrs)
    return ds


# --- reading back ------------------------------------------------------------------------

def _lattice_from(ds):
    from lattice.simulate import LatticeRun, RunStats

    if "lattice_strain" not in ds:
        return None
    attrs = dict(ds["lattice_strain"].attrs)
    stats = unflatten(attrs, "stats")
    meta = unflatten(attrs, "meta")
    initial = unflatten(attrs, "initial_state")
    for key in ("strain", "displacement", "velocity"):
        if f"lattice_initial_{key}" in ds:
            initial[key] = ds[f"lattice_initial_{key}"].values
    if initial:
        meta["initial_state"] = initial
    record = "lattice_record_strain" in ds
    return LatticeRun(t=ds["t"].values, n=ds["n"].values.astype(np.int64),
                      strain=ds["lattice_strain"].values,
                      velocity=ds["lattice_velocity"].values,
                      energy=ds["lattice_energy"].values, stats=RunStats(**stats), meta=meta,
                      record_t=ds["t_record"].values if record else None,
                      record_strain=ds["lattice_record_strain"].values if record else None)


def _continuum_from(ds, eps: float) -> dict:
    from continuum.field import ContinuumField, FieldStats

    fields = {}
    for method in ds.attrs.get("continuum_methods", "").split():
        var = f"continuum_{method}"
        da = ds[var]
        attrs = dict(da.attrs)
        stats = unflatten(attrs, "stats")
        velocity = ds.get(f"{var}_velocity")
        fields[method] = ContinuumField(
            t=ds[f"continuum_time_{method}"].values, x=ds[da.dims[1]].values, strain=da.values,
            stats=FieldStats(**stats), meta=unflatten(attrs, "meta"),
            velocity=None if velocity is None else velocity.values)
    return fields


def _aligned_from(ds, lattice_run, fields: dict, eps: float) -> dict:
    from .align import Aligned

    scored = ds.attrs.get("scored_methods", "").split()
    out = {}
    for method in scored:
        view = ds["continuum"].sel({"method": method}).values
        rows = np.isclose(ds["t"].values[:, None] * eps, fields[method].t[None, :],
                          rtol=1e-12, atol=1e-300).any(axis=1)
        t = lattice_run.t[rows]
        out[method] = Aligned(
            t=t, T=eps * t, n=lattice_run.n, X=eps * lattice_run.n.astype(float),
            lattice=lattice_run.strain[rows], continuum=view[rows], eps=eps,
            amplitude=float(ds["amplitude"].sel({"method": method})),
            meta={"continuum": {k: fields[method].meta[k] for k in ("method", "values")
                                if k in fields[method].meta}, "outside": "raise"})
    return out


def _shock_from(ds):
    from .detect import ShockTimes

    if "shock__degenerate" not in ds.attrs:
        return None
    head = unflatten(ds.attrs, "shock")
    numerical = {}
    if "numerical_shock_time" in ds:
        numerical = {str(k): float(v) for k, v in zip(ds["detector"].values,
                                                      ds["numerical_shock_time"].values,
                                                      strict=True)}
    detectors: dict = {}
    for row in read_table(ds, "detector_parameter"):
        detectors.setdefault(row["detector"], {})[row["parameter"]] = row.get("value")
    return ShockTimes(predicted=head.get("predicted"), degenerate=head["degenerate"],
                      reason=head.get("reason"), numerical=numerical, detectors=detectors,
                      resolution=head.get("resolution"),
                      sensitivity=read_table(ds, "sensitivity"))


def result_parts(ds) -> dict:
    """What :func:`fields_dataset` wrote, as the keyword arguments of a
    :class:`~compare.result.SceneResult` (without ``scene`` and ``plan``): ``lattice``,
    ``continuum``, ``aligned``, ``shock``, ``scores``, ``timings``, ``versions``.

    Parameters
    ----------
    ds : xarray.Dataset
        An opened ``fields.nc`` (loaded into memory).
    """
    eps = float(ds.attrs["eps"])
    run = _lattice_from(ds)
    fields = _continuum_from(ds, eps)
    return {"lattice": run, "continuum": fields,
            "aligned": _aligned_from(ds, run, fields, eps) if run is not None else {},
            "shock": _shock_from(ds), "scores": read_table(ds, "scores"),
            "timings": {r["stage"]: r["seconds"] for r in read_table(ds, "timings")},
            "versions": {r["package"]: r.get("version") for r in read_table(ds, "versions")}}
