"""Scoring reports of a scene (:func:`write_report`) and of ``hertzshock reproduce``
(:func:`write_reproduce_report`), in Markdown and self-contained HTML.

A report is first built as a short list of blocks (:mod:`compare.document`: headings,
text, tables, figures), rendered twice: ``report.md`` links ``figures/*.png``,
``report.html`` embeds the same PNGs as base64 and loads nothing from outside. Sections
without data are left out.

Atomicity (:func:`compare._io.write_folder`): the whole folder is built in a hidden
staging folder beside ``out``, then swapped with ``out`` in one atomic exchange of names.
A failure, an interrupt or a SIGKILL at any point leaves ``out`` as it was, complete;
after the swap ``out`` holds exactly the new report (files of an earlier report that
the new one does not write are gone).
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from . import figures
from ._io import plain as _plain
from ._io import versions, write_folder
from .citation import paper_reference
from .document import (
    Code,
    Heading,
    Image,
    Items,
    Table,
    Text,
    render_html,
    render_markdown,
    sensitivity_caveat,
)

__all__ = ["fields_dataset", "write_report", "write_reproduce_report"]

#: Columns of the per-time scores table at most (evenly chosen among the times).
MAX_TIME_COLUMNS = 8
#: The last lines of every report: the paper the comparison reproduces.
FOOTER = (f"The chain, its quasi-continuum and the shock-time prediction follow "
          f"{paper_reference()}.")
#: Files moved into place last, in this order: their presence means a complete report.
LAST = ("report.html", "report.md")
# --- numbers and records ---------------------------------------------------------------

def _fmt(value) -> str:
    """A table cell: floats with 4 significant digits, None as an em dash."""
    if value is None:
        return "—"
    return f"{value:.4g}" if isinstance(value, float | np.floating) else str(value)


def _params(d: dict) -> str:
    return ", ".join(f"{k}={_fmt(v)}" for k, v in d.items()) or "—"



def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", str(name)).strip("_.") or "scene"


# --- sections ----------------------------------------------------------------------------

def _scene_blocks(result, toml_link: str, level: int = 2) -> list:
    s = result.scene
    return [Heading("Scene", level),
            Items((f"name: {s.name}", f"p = {_fmt(s.p)}", f"delta0 = {_fmt(s.delta0)}",
                   f"eps = {_fmt(s.eps)}", f"resolved scene: {toml_link}")),
            Code(s.to_toml(), "resolved scene (TOML)")]


def _shock_blocks(shock, eps: float, level: int = 2) -> list:
    if shock is None:
        return []
    pred = shock.predicted
    note = "characteristics, T_s = -1 / min phi(Y0)'"
    if shock.degenerate:
        note += f"; degenerate: {shock.reason}"
    rows = [("predicted", _fmt(pred), _fmt(None if pred is None else eps * pred), note, "—")]
    for name, t in shock.numerical.items():
        found = math.isfinite(figures.as_float(t))
        rel = "—"
        if found and pred is not None and math.isfinite(pred) and pred != 0:
            rel = f"{100 * (t - pred) / pred:+.1f} %"
        rows.append((f"numerical ({name})", _fmt(t) if found else "not reached",
                     _fmt(eps * t) if found else "—", _params(shock.detectors.get(name, {})),
                     rel))
    blocks = [Heading("Shock time", level),
              Table(("", "t (lattice)", "T = eps t", "method / parameters", "vs predicted"),
                    tuple(rows))]
    if shock.resolution is not None:
        blocks.append(Text(f"Numerical times are resolved to {_fmt(shock.resolution)} "
                           "in lattice time."))
    if shock.sensitivity:
        blocks += [Heading("Sensitivity of the numerical shock time", level + 1),
                   _sensitivity_table(shock.sensitivity)]
    return blocks


def _dsw_blocks(result, level: int = 2) -> list:
    """A front scene's dispersive shock: KdV against the lattice and each model."""
    from .dispersive import dsw_table

    rows = dsw_table(result)
    if not rows:
        return []
    keys = ("source", "lead_speed", "lead_speed_vs_kdv", "lead_amplitude_over_D",
            "wavelength")
    s = result.scene
    return [Heading("Dispersive shock", level),
            Text(f"The leading oscillation (the foremost maximum above D/2, D = a = "
                 f"{_fmt(s.initial['a'])}, D/d0 = {_fmt(s.initial['a'] / s.delta0)}): its "
                 "speed fitted over the last 70 % of the snapshots (contacts per unit "
                 "time), against the weakly nonlinear prediction c0 [1 + (p - 1) D / (3 "
                 "d0)], its last amplitude over D (KdV: 2) and the distance to the next "
                 "maximum (contacts). A model without dispersion has no oscillation (nan): "
                 "there the Burgers reduction stops agreeing with the chain."),
            Table(keys, tuple(tuple(_fmt(r[k]) for k in keys) for r in rows))]


def _edges_blocks(result, level: int = 2) -> list:
    """A step scene's Riemann-problem edges (``[outputs] edges``): the chain's measured
    edges against every prediction, with the relative errors."""
    from .atlas import scene_edges

    rows = scene_edges(result)
    if not rows:
        return []
    wave = rows[0]["wave"]
    what = ("dispersive shock" if wave == "dsw" else "fan (rarefaction)")
    keys = ("quantity", "method", "lattice", "stderr", "spread", "predicted",
            "rel_error_pct", "in_range")
    body = tuple((r["quantity"] + ("" if r["reliable"] else " (unreliable fit)"),
                  r["method"], _fmt(r["measured"]), _fmt(r["stderr"]), _fmt(r["spread"]),
                  _fmt(r["predicted"]),
                  _fmt(100 * r["rel_error"]) if math.isfinite(r["rel_error"]) else "-",
                  "yes" if r["valid"] else "no") for r in rows)
    return [Heading(f"Riemann problem: the {what}'s edges", level),
            Text("Measured on the chain's space-time record (docs/atlas.md: the leading "
                 "edge is the foremost oscillation maximum above half the jump, the "
                 "trailing edge the oscillation envelope extrapolated to zero, each "
                 "speed a least-squares slope over the last half of the run, `stderr` "
                 "its standard error and `spread` its range over the fit windows; a fan's "
                 "edges are the crossings of 10 % and 90 % of the jump, against the "
                 "exact fan's at the same levels), against every prediction of "
                 "continuum.whitham.PREDICTIONS; `rel_error_pct` is 100 (measured / "
                 "predicted - 1), `in_range` whether the theory is inside its stated "
                 "range. Speeds in contacts per unit time."),
            Table(keys, body)]


def _sensitivity_table(records: list) -> Table:
    """``T_S`` of each detector setting (rows) against the noise tolerance ``tol``."""
    keys = [k for k in dict.fromkeys(k for r in records for k in r) if k not in ("tol", "time")]
    tols = sorted({r.get("tol") for r in records}, key=lambda t: (t is None, t or 0.0))
    grid: dict[tuple, dict] = {}
    for r in records:
        grid.setdefault(tuple(r.get(k) for k in keys), {})[r.get("tol")] = r.get("time")
    return Table((*keys, *(f"tol = {_fmt(t)}" for t in tols)),
                 tuple((*map(_fmt, row), *(_fmt(cells.get(t)) for t in tols))
                       for row, cells in grid.items()))


def _mean_note(records: list) -> list:
    """What the averaged scores are, when the records hold any (``[Text]`` or ``[]``)."""
    from .scores import MEAN_NORMS

    windows = sorted({r["window"] for r in records if r.get("score") in MEAN_NORMS
                      and r.get("window") is not None})
    if not windows:
        return []
    return [Text(f"{', '.join(MEAN_NORMS)}: the l1, l2 and linf norms of the locally "
                 "averaged residual, both strains averaged over a triangular window of "
                 f"half-width {' or '.join(map(str, windows))} contacts (the chain's local, "
                 "Whitham, mean against the continuum at scales above the window; "
                 "docs/scores.md). Past breaking they are the comparison to read: the "
                 "pointwise norms reward a method that smears the jump over the chain's "
                 "dispersive wave train.")]


def _scores_blocks(records: list, image: Image | None) -> list:
    """The latest record of each score and method, the values over time, the figure."""
    if not records:
        return []
    latest = {}
    for r in sorted(records, key=lambda r: np.nan_to_num(figures.as_float(r.get("t")),
                                                          nan=-np.inf)):
        latest[(r["score"], r["method"])] = r  # the last in time wins
    base = ("score", "method", "t", "value", "min", "max", "phases")
    phases = max((r.get("phases", 1) for r in records), default=1)
    head = (f"value: median [min, max] over {phases} sub-bead phases" if phases > 1
            else "value (one phase: it depends on the sub-bead phase of the pulse)")
    blocks = [Heading("Scores"), Text(head), *_mean_note(records),
              Heading("At the latest time", 3),
              Table(("score", "method", "t", "value", "parameters"),
                    tuple((*key, _fmt(r.get("t")), _value(r),
                           _params({k: v for k, v in r.items() if k not in base}))
                          for key, r in latest.items()))]
    series = figures.score_series(records)
    times = sorted({t for methods in series.values() for tv in methods.values() for t, _ in tv})
    if len(times) > 1:
        picks = np.linspace(0, len(times) - 1, min(MAX_TIME_COLUMNS, len(times)))
        cols = [times[i] for i in sorted({round(i) for i in picks})]
        blocks += [Heading("Over time", 3),
                   Table(("score", "method", *(f"t = {t:.4g}" for t in cols)),
                         tuple((score, method, *(_fmt(dict(tv).get(t)) for t in cols))
                               for score, methods in series.items()
                               for method, tv in methods.items()))]
    return blocks + ([image] if image is not None else [])


#: Scores relative to the amplitude: their onset tolerance reads as a percentage.
RELATIVE = ("l1", "l2", "linf", "mean_l1", "mean_l2", "mean_linf")


def onset_sentences(records: Sequence[dict], predicted: float | None) -> list[str]:
    """One sentence per ``onset`` record: when each method parts from the lattice.

    ``"lattice and wave_propagation differ by more than 5 % (linf) after t = 41.75 +-
    0.25 (0.77 T_s)"``: the middle of the bracket ``(t_before, t]`` and its half-width
    (half the record interval when found on the space-time record), in units of the
    predicted shock time when there is one; or that they stay within it up to the last
    time searched. A record aggregated over sub-bead phases (``phases`` > 1, ``value``
    their median onset, ``min`` and ``max`` their range) is stated at the median, with
    the range."""
    out = []
    for r in records:
        if r.get("score") != "onset":
            continue
        tol, base = figures.as_float(r.get("tolerance")), r.get("base", "linf")
        by = (f"{100 * tol:.3g} % ({base})" if base in RELATIVE else f"{tol:.3g} in {base}")
        t, before = figures.as_float(r.get("t")), figures.as_float(r.get("t_before"))
        where = " on the space-time record" if r.get("on") == "record" else ""
        phases = r.get("phases") or 1
        spread = ""
        if phases > 1 and math.isfinite(figures.as_float(r.get("value"))):
            t = figures.as_float(r["value"])  # the median first time beyond
            spread = (f"; over {phases} sub-bead phases t = {figures.as_float(r['min']):.4g}"
                      f" .. {figures.as_float(r['max']):.4g}")
        if math.isfinite(t):
            half = (figures.as_float(r.get("t")) - before) / 2 if math.isfinite(before) else 0.0
            mid = t - half
            ts = figures.as_float(predicted)
            units = f" ({mid / ts:.2f} T_s)" if math.isfinite(ts) and ts > 0 else ""
            out.append(f"lattice and {r['method']} differ by more than {by} after "
                       f"t = {mid:.4g} +- {half:.2g}{units}{where}{spread}.")
        else:
            until = figures.as_float(r.get("until"))
            upto = f" up to t = {until:.4g}" if math.isfinite(until) else ""
            out.append(f"lattice and {r['method']} stay within {by}{upto}{where}.")
    return out


def _onset_blocks(result) -> list:
    shock = result.shock
    lines = onset_sentences(result.scores, None if shock is None else shock.predicted)
    return [Heading("When they part"), Items(tuple(lines))] if lines else []


def _caveat_blocks(result) -> list:
    """The run's caveats (physics the continuum does not model, phase dependence)."""
    caveats = getattr(result, "caveats", None) or []
    return [Text("Caveat: " + c + ".") for c in caveats]


def _computed_blocks(result, level: int = 2) -> list:
    """How this was computed: the values the plan resolved (sites, centre, integrator
    and dt, cells, CFL, limiter, phases)."""
    computed = getattr(result.plan, "computed", None)
    rows = computed() if computed is not None else []
    if not rows:
        return []
    return [Heading("How this was computed", level), Table(("", "value"), tuple(rows))]


def _lattice_blocks(result, level: int = 2) -> list:
    """The lattice run's cost and energy bookkeeping (:meth:`SceneResult.lattice_stats`)."""
    stats = result.lattice_stats() if hasattr(result, "lattice_stats") else None
    if not stats:
        return []
    rows = [("integrator", f"{stats['integrator']}, dt = {_fmt(stats['dt'])}"),
            ("steps", f"{stats['steps']} ({stats['force_evaluations']} force evaluations)")]
    if stats.get("energy_check") == "conservative":
        rows += [("energy error", f"{_fmt(stats['energy_error'])} (largest |H(t) - H(0)| / "
                                  f"H0 over {stats['energy_samples']} samples)"),
                 ("energy drift", f"{_fmt(stats['energy_drift'])} per unit time "
                                  f"(+- {_fmt(stats['energy_drift_stderr'])})")]
    else:
        rows.append(("energy check", stats.get("energy_check", "not recorded")))
    return [Heading("Lattice run", level), Table(("", "value"), tuple(rows))]


def _value(r: dict) -> str:
    """A score cell: the value, and its [min, max] over the sub-bead phases."""
    if r.get("phases", 1) > 1 and r.get("min") is not None:
        return f"{_fmt(r.get('value'))} [{_fmt(r.get('min'))}, {_fmt(r.get('max'))}]"
    return _fmt(r.get("value"))


def _dict_table(title: str, d: dict, header: tuple) -> list:
    if not d:
        return []
    return [Heading(title), Table(header, tuple((k, _fmt(v)) for k, v in d.items()))]


_png = figures.png_bytes


# --- staging: all files complete before any is moved into place --------------------------

def _write_all(out, blocks: list, images: dict, files: dict, title: str,
               keep: Sequence[str] = (), *, kind: str) -> list[Path]:
    """Write ``files`` (relative path -> str, bytes or a writer ``f(path)``), the figures
    and the two pages into ``out``, all or nothing, the pages last (:data:`LAST`), the
    entries ``keep`` of the previous folder carried over (see
    :func:`compare._io.write_folder`; ``kind``: the output's kind, for its rule of which
    folders may be replaced). The pages end with the paper's reference."""
    blocks = [*blocks, Heading("Reference"), Text(FOOTER)]
    files = {**{f"figures/{name}": data for name, data in images.items()}, **files,
             "report.html": render_html(blocks, images, title),
             "report.md": render_markdown(blocks)}
    return write_folder(out, files, last=LAST, keep=keep, kind=kind)


# --- the reports ------------------------------------------------------------------------

def fields_dataset(result, **how):
    """The result's fields as one CF-style ``xarray.Dataset``, what ``fields.nc`` holds
    (:func:`compare.netcdf.fields_dataset`; ``how``: its ``command`` and ``history``)."""
    from .netcdf import fields_dataset as build

    return build(result, **how)


def _result_blocks(result, images: dict, level: int, prefix: str,
                   toml_link: str) -> tuple[list, Image | None]:
    """Scene, plan, shock time and figures of one result (rendered into ``images``), and
    its scores figure, which the caller places."""
    shots = {}
    for section, (fig, caption) in figures.scene_figures(result).items():
        images[f"{prefix}{section}.png"] = _png(fig)
        shots[section] = Image(f"{prefix}{section}.png", caption)
    blocks = _caveat_blocks(result) + _scene_blocks(result, toml_link, level)
    blocks += _computed_blocks(result, level)
    blocks += _lattice_blocks(result, level)
    if result.plan is not None:
        blocks += [Heading("Plan", level), Items(tuple(result.plan.describe()))]
    blocks += sensitivity_caveat(result)
    blocks += _shock_blocks(result.shock, float(result.scene.eps), level)
    blocks += _dsw_blocks(result, level)
    blocks += _edges_blocks(result, level)
    for section, title in (("profiles", "Strain profiles"), ("spacetime", "Space-time")):
        if section in shots:
            blocks += [Heading(title, level), shots[section]]
    return blocks, shots.get("scores")


def write_report(result, out, *, history: str | None = None) -> list[Path]:
    """Write the report of one scene's result into the folder ``out``.

    Files: ``report.md``, ``report.html`` (self-contained), ``scores.json``,
    ``fields.nc`` (:func:`fields_dataset`), ``figures/*.png`` (profiles, spacetime,
    scores: each only when the result holds its data) and ``scene.toml``. Atomic as a
    whole (see the module docstring).

    Parameters
    ----------
    result : SceneResult
    out : str or os.PathLike
        Folder, created if missing.
    history : str, optional
        Earlier ``history`` of ``fields.nc`` to keep (a redrawn folder appends to it).

    Returns
    -------
    list of pathlib.Path
        The files written, ``report.md`` last.
    """
    images: dict[str, bytes] = {}
    blocks, scores_image = _result_blocks(result, images, 2, "", "[scene.toml](scene.toml)")
    blocks.insert(0, Heading(f"hertzshock report: {result.scene.name}", 1))
    blocks += _onset_blocks(result)
    blocks += _scores_blocks(result.scores, scores_image)
    blocks += _dict_table("Timings", result.timings, ("stage", "seconds"))
    blocks += _dict_table("Versions", result.versions, ("package", "version"))
    blocks += [Heading("Files"), Text("[scene.toml](scene.toml): the resolved scene; "
                                      "[scores.json](scores.json): the score records; "
                                      "[fields.nc](fields.nc): the fields (NetCDF).")]
    scores = {"scene": result.scene.name, "caveats": list(getattr(result, "caveats", [])),
              "versions": result.versions, "shock": result.shock,
              "lattice": result.lattice_stats() if hasattr(result, "lattice_stats") else None,
              "scores": result.scores}
    files = {"scene.toml": result.scene.to_toml(),
             "scores.json": json.dumps(_plain(scores), indent=2, allow_nan=False) + "\n",
             "fields.nc": lambda path: fields_dataset(
                 result, **({"history": history} if history else {})).to_netcdf(
                 path, engine="scipy")}
    return _write_all(out, blocks, images, files, f"hertzshock report: {result.scene.name}",
                      kind="run")


def _table_detectors(table: Sequence[dict]) -> list[str]:
    """The detectors of a shock table's ``numerical_<name>`` columns, ``paper`` first."""
    names = [k.removeprefix("numerical_") for k in dict.fromkeys(k for r in table for k in r)
             if k.startswith("numerical_")]
    return sorted(names, key=lambda n: n != "paper")


def _detectors_text(names: Sequence[str]) -> Text:
    """Which detector each series of Figs 3-4 is, and what it measures."""
    from .detect import get_detector
    from .plan import SHOCK_SEARCH_FACTOR

    said = []
    for name in names:
        d = get_detector(name).describe()
        if name == "paper":
            said.append("the reproduced numerical series is the paper's criterion "
                        f"(`paper`: the first time the differences of adjacent strains "
                        f"larger than {d['tol']:g} of the largest strain change sign "
                        f"{d['min_changes']} or more times anywhere along the chain, "
                        "as the paper defines its numerical shock time)")
        elif name == "hump":
            said.append(f"`hump` is drawn beside it (the same count inside the main hump "
                        f"y > {d['theta']:g} max y only: a slope reversal of the pulse "
                        "itself, blind to the ripples ahead of and behind it)")
        else:
            said.append(f"`{name}` is drawn beside them")
    return Text(
        "In Figs 3-4 " + "; ".join(said) + "; the predicted T_s is the characteristics' "
        "first crossing, -1 / min phi(Y0)'. Every point is a shock-time-only run that "
        "stops once every detector tripped, or at "
        f"{SHOCK_SEARCH_FACTOR:g} T_s: a detector that did not trip by then is "
        "undefined there, drawn as an open triangle on the panel's top edge and counted "
        "in the caption. Times are lattice times.")


def _claims_blocks(claims: Sequence[dict], names: Sequence[str]) -> list:
    """The table of the paper's claims about Figs 3-4: each claim and its rule, then
    one row per claim and panel with each detector's measurement and verdict."""
    from .claims import CLAIMS

    if not claims:
        return []
    rules = {c["claim"]: c["criterion"] for c in claims}
    cells: dict = {}
    for c in claims:
        cells.setdefault((c["claim"], c["panel"]), {})[c["detector"]] = c
    label = {n: ("the paper's criterion" if n == "paper" else n) for n in names}
    header = ("claim", "panel", *(f"{label[n]}: {what}" for n in names
                                  for what in ("measured", "verdict")))
    body = tuple((f"({claim})", panel,
                  *(x for n in names for x in (
                      (by[n]["measured"], by[n]["verdict"]) if n in by else ("—", "—"))))
                 for (claim, panel), by in cells.items())
    return [Heading("The paper's claims about Figs 3-4", 3),
            Text("Each claim as the paper states it (in our words) and the rule it is "
                 "judged by; the verdicts are computed from the sweep data above "
                 "(compare.claims.check_claims; T_S / T_s - 1 is the relative gap, its "
                 "bracket from the detectors' time resolution; rho is Spearman's rank "
                 "correlation). The same records are in shock_times.json, key "
                 "`claims`."),
            Items(tuple(f"({k}) {CLAIMS[k]} Rule: {rules[k]}." for k in CLAIMS if k in rules)),
            Table(header, body)]


def _figs34_blocks(table: Sequence[dict], images: dict) -> tuple[list, list, dict]:
    """The Figs 3-4 section (which detector each series is, the table, the figures,
    the claims) rendered into ``images``; the claims and the detectors' parameters."""
    from .claims import check_claims
    from .detect import get_detector

    names = _table_detectors(table)
    keys = list(dict.fromkeys(k for row in table for k in row))
    blocks = [Heading("Shock time against p and delta0 (Figs 3-4)")]
    if names:
        blocks.append(_detectors_text(names))
    blocks.append(Table(tuple(keys), tuple(tuple(_shock_cell(k, r.get(k)) for k in keys)
                                           for r in table)))
    for name, (fig, caption) in figures.sweep_figures(table).items():
        images[f"{name}.png"] = _png(fig)
        blocks.append(Image(f"{name}.png", caption))
    claims = check_claims(table, names) if names else []
    blocks += _claims_blocks(claims, names)
    res = {figures.as_float(r.get("resolution")) for r in table}
    every = {"interval": res.pop()} if len(res) == 1 and all(
        math.isfinite(x) and x > 0 for x in res) else {}
    return blocks, claims, {n: get_detector(n, **every).describe() for n in names}


def _shock_cell(key: str, value) -> str:
    """A cell of the Figs 3-4 table: a detector that never tripped is "not reached"."""
    if key.startswith("numerical") and not math.isfinite(figures.as_float(value)):
        return "not reached"
    return _fmt(value)


def write_reproduce_report(sections: Sequence, table: Sequence[dict], out) -> list[Path]:
    """Write the report of ``hertzshock reproduce`` into the folder ``out``.

    One section per scene (its summary, shock times and figures), then the table of
    shock times against p and delta0 with the figures of the paper's Figs 3-4
    (:func:`compare.figures.shock_time_vs`, drawn when the table varies along that axis:
    every ``numerical_<detector>`` column a series, the paper's criterion the reproduced
    one) and the table of the paper's claims about them
    (:func:`compare.claims.check_claims`, computed from the table).

    Parameters
    ----------
    sections : sequence of SceneResult
        One per scene, in report order.
    table : sequence of dict
        Records with at least ``"p"``, ``"delta0"``, ``"predicted"`` and each
        detector's ``"numerical_<detector>"`` (or one ``"numerical"``; lattice times),
        optionally ``"resolution"``, all keys shown; rows with the same ``"figure"``
        form one sweep, drawn against the parameter it varies.
    out : str or os.PathLike

    Returns
    -------
    list of pathlib.Path
        ``report.md``, ``report.html``, ``figures/*.png``, ``scenes/<name>.toml`` (the
        resolved scenes) and ``shock_times.json`` (the table, the detectors'
        parameters, the claims' records and the versions).
    """
    images: dict[str, bytes] = {}
    blocks = [Heading("hertzshock reproduce: shock and rarefaction in generalized "
                      "Hertzian chains", 1)]
    files, used = {}, set()
    for result in sections:
        slug = _slug(result.scene.name)
        while slug in used:
            slug += "_"
        used.add(slug)
        files[f"scenes/{slug}.toml"] = result.scene.to_toml()
        part, scores_image = _result_blocks(result, images, 3, f"{slug}_",
                                            f"[scenes/{slug}.toml](scenes/{slug}.toml)")
        blocks += [Heading(str(result.scene.name)), *part]
        if scores_image is not None:
            blocks += [Heading("Scores", 3), scores_image]
    claims, detectors = [], {}
    if table:
        part, claims, detectors = _figs34_blocks(table, images)
        blocks += part
    run_versions = sections[0].versions if sections else versions()
    blocks += _dict_table("Versions", run_versions, ("package", "version"))
    files["shock_times.json"] = json.dumps(_plain({"table": list(table),
                                                   "detectors": detectors,
                                                   "claims": claims,
                                                   "versions": run_versions}),
                                           indent=2, allow_nan=False) + "\n"
    return _write_all(out, blocks, images, files, "hertzshock reproduce", keep=("sweeps",),
                      kind="reproduce")
