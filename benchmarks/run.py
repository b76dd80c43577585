#!/usr/bin/env python
"""All of hertzshock's performance targets in one run, compared with a committed baseline.

``hertzshock bench all [--quick] [--update-baseline] [--out FILE]`` (``make bench``) runs
the four bench modules (``benchmarks.lattice_bench``, ``continuum_bench``, ``fv_bench``,
``sweep_bench``) in this one process, reduces their JSON records to named
*ratios* (dimensionless numbers measured side by side in this run, never a lone absolute
time; the continuum kernels' times appear only divided by their fixed targets), checks
each against its target and against ``benchmarks/baseline.json``, prints a table and
writes JSON (``out/bench.json``, with each module's raw records beside it as
``bench-lattice.jsonl``, ``bench-continuum.jsonl``, ``bench-fv.jsonl``,
``bench-sweep.jsonl``).

A ratio *regresses* when it moves in its bad direction by more than its tolerance
relative to the baseline value (:data:`TOLERANCE`, 25 %, or its family's: 15 % to 60 %,
measured on these shared, noisy 2-core machines). Benchmarks inform, they do not gate: the
exit code is 0 whether targets are met or not; the last line says how many were.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as _dt
import io
import json
import math
import os
import platform
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "benchmarks" / "baseline.json"
#: default relative tolerance before a worsening counts as a regression
TOLERANCE = 0.25
#: the modules run, in order: (key, module whose ``main(argv)`` prints JSON lines, argv)
MODULES = (
    ("lattice", "benchmarks.lattice_bench", ["--json"]),
    ("continuum", "benchmarks.continuum_bench", []),
    ("fv", "benchmarks.fv_bench", []),
    ("sweep", "benchmarks.sweep_bench", []),
    ("power", "benchmarks.power", []),
)


# --------------------------------------------------------------------------- targets


@dataclass(frozen=True, kw_only=True)
class Target:
    """Where a ratio should lie: ``>= low``, ``<= high``, or inside ``[low, high]``."""

    low: float | None = None
    high: float | None = None

    def __post_init__(self):
        if self.low is None and self.high is None:
            raise ValueError("`Target` needs `low`, `high` or both; got neither")
        if self.low is not None and self.high is not None and self.low > self.high:
            raise ValueError(f"`low` = {self.low} must not exceed `high` = {self.high}")

    def met(self, value: float) -> bool:
        """Whether ``value`` satisfies the target (NaN never does)."""
        if not math.isfinite(value):
            return False
        return ((self.low is None or value >= self.low)
                and (self.high is None or value <= self.high))

    @property
    def better(self) -> str:
        """The good direction: ``"higher"``, ``"lower"`` or ``"centre"`` (a band)."""
        if self.high is None:
            return "higher"
        return "lower" if self.low is None else "centre"

    def text(self) -> str:
        """``">= 0.6"``, ``"<= 1"`` or ``"0.9..1.1"``."""
        if self.high is None:
            return f">= {self.low:g}"
        if self.low is None:
            return f"<= {self.high:g}"
        return f"{self.low:g}..{self.high:g}"


@dataclass(frozen=True, kw_only=True)
class Ratio:
    """One named, dimensionless measurement of this run, with its target if it has one.

    ``better`` is the good direction (``"higher"``, ``"lower"``, ``"centre"``); it comes
    from the target when there is one and must be given when there is none.
    """

    name: str
    value: float
    target: Target | None = None
    better: str | None = None
    tolerance: float = TOLERANCE
    note: str = ""

    def __post_init__(self):
        if self.better is None:
            if self.target is None:
                raise ValueError(f"ratio `{self.name}` has no target: give `better`")
            object.__setattr__(self, "better", self.target.better)
        if self.better not in ("higher", "lower", "centre"):
            raise ValueError(f"`better` = {self.better!r}; allowed: higher, lower, centre")
        if self.better == "centre" and self.target is None:
            raise ValueError(f"ratio `{self.name}`: `better` = 'centre' needs a band target")
        if not self.tolerance > 0:
            raise ValueError(f"`tolerance` = {self.tolerance}; must be > 0")


# Targets the bench records do not carry themselves.
#: the target is stated for p = 2.3 (general p) at N = 4096; the bar applies to every p there
VERLET_VS_NP_POWER = Target(low=0.6)
VERLET_TARGET_SIZE = 4096
SPEEDUP_VS_DOP853 = {(0.5, 0.001): Target(low=100.0)}  # the non-smooth case
# Tolerances by family, from three full runs of the same code on this shared 2-core
# machine within 20 minutes (max / min - 1 of each ratio, see benchmarks/README.md).
#: Verlet / np.power up to N = 1e5: spread up to 30 %
#: (the default, :data:`TOLERANCE`, applies to these)
#: at N = 1e6 one step per sample meets the neighbours' memory traffic: spread up to 116 %
LARGE_N, LARGE_N_TOLERANCE = 1_000_000, 0.6
#: both timings move (spread up to 56 %: dop853 7.4 .. 9.6 s), and the dt search moves in
#: steps of 1.5x (one step down costs a third of the speed-up): flag only a halving
SPEEDUP_TOLERANCE = 0.5
#: exponents are pulled by the N = 1e6 point: 1.03 -> 1.15 between runs
EXPONENT_TOLERANCE = 0.15
#: time to equal error: spread up to 49 % (muscl against Fortran, 0.15 .. 0.22)
FV_TOLERANCE = 0.4
#: absolute times over fixed targets, not side by side: spread up to 33 %
CONTINUUM_TOLERANCE = 0.4
#: our schemes whose finite-volume targets are known not to be met (docs/solvers.md)
KNOWN_MISSES = {
    "muscl": "known miss: slope limiting flattens the extremum",
    "godunov": "known miss: first order",
}


# --------------------------------------------------------------------------- reduction


def _num(x) -> float:
    """A record's number as float (``None`` and NaN become NaN)."""
    return float("nan") if x is None else float(x)


def _lattice_ratios(records: Sequence[dict]) -> list[Ratio]:
    """Verlet against ``np.power``, scaling exponents, speed-ups over dop853."""
    out = []
    for r in records:
        kind, p = r["bench"], r["p"]
        if kind == "lattice.throughput" and r["integrator"] == "verlet":
            n = int(r["N"])
            out.append(Ratio(
                name=f"lattice.verlet_vs_np_power.p{p:g}.N{n}",
                value=_num(r["ratio_to_np_power"]),
                target=VERLET_VS_NP_POWER if n == VERLET_TARGET_SIZE else None,
                better="higher",
                tolerance=LARGE_N_TOLERANCE if n >= LARGE_N else TOLERANCE))
        elif kind == "lattice.scaling":
            low, high = r["target"]
            out.append(Ratio(
                name=f"lattice.scaling_exponent.{r['integrator']}.p{p:g}",
                value=_num(r["exponent"]), target=Target(low=low, high=high),
                tolerance=EXPONENT_TOLERANCE,
                note=f"N = {r['N'][0]}..{r['N'][-1]}"))
    out.extend(_speedups(records))
    return out


def _speedups(records: Iterable[dict]) -> list[Ratio]:
    """Per case, the best fixed-step integrator's speed-up over dop853, then each one's."""
    cases: dict[tuple, dict[str, float]] = {}
    for r in records:
        if r["bench"] == "lattice.matching_error" and "speedup_vs_dop853" in r:
            cases.setdefault((r["p"], r["delta0"]), {})[r["integrator"]] = _num(
                r["speedup_vs_dop853"])
    out = []
    for (p, d0), by_name in cases.items():
        case = f"p{p:g}_d{d0:g}"
        best = max(by_name, key=lambda k: by_name[k] if math.isfinite(by_name[k]) else -1)
        out.append(Ratio(
            name=f"lattice.speedup_vs_dop853.{case}", value=by_name[best],
            target=SPEEDUP_VS_DOP853.get((p, d0)), better="higher",
            tolerance=SPEEDUP_TOLERANCE,
            note=f"best: {best}"))
        for name, value in by_name.items():
            out.append(Ratio(name=f"lattice.speedup_vs_dop853.{name}.{case}", value=value,
                             better="higher", tolerance=SPEEDUP_TOLERANCE))
    return out


def _continuum_ratios(records: Iterable[dict]) -> list[Ratio]:
    """Absolute times divided by their fixed targets: not side by side, say so."""
    out = []
    for r in records:
        if r["bench"] == "shock_time":
            name, value = "shock_time_ms_over_target", r["ms_per_call"] / r["target_ms"]
            target, note = Target(high=1.0), f"target {r['target_ms']:g} ms a call"
        elif r["bench"] == "characteristic_profile":
            name = "characteristic_points_per_s_over_target"
            value = r["points_per_s"] / r["target_points_per_s"]
            target = Target(low=1.0)
            note = f"target {r['target_points_per_s']:g} points/s on {r['points']:g}"
        elif r["bench"] == "lax_oleinik":
            name, value = "lax_oleinik_s_over_target", r["seconds"] / r["target_seconds"]
            target = Target(high=1.0)
            note = f"target {r['target_seconds']:g} s for {r['points']} points"
        else:
            continue
        out.append(Ratio(name=f"continuum.{name}", value=_num(value), target=target,
                         tolerance=CONTINUUM_TOLERANCE,
                         note=f"absolute time / fixed target; {note}"))
    return out


def _fv_ratios(records: Iterable[dict]) -> list[Ratio]:
    """Time-to-equal-error speed-ups over PyClaw (Fortran on p = 3, Python on p = 1.5)."""
    theirs_label = {"clawpack_fortran_burgers": "clawpack_fortran",
                    "clawpack": "clawpack_python"}
    out = []
    for r in records:
        if r["bench"] != "fv.equal_error_ratio":
            continue
        ours, rest = r["ratio"].split("_vs_", 1)
        theirs, p = rest.rsplit("_p", 1)
        value = _num(r["speedup"])
        target = Target(low=FV_TARGETS.get(r["ratio"], float(r["target"])))
        note = "" if math.isfinite(value) else "1e-3 not reached"
        if not target.met(value) and ours in KNOWN_MISSES:
            note = "; ".join(filter(None, [note, KNOWN_MISSES[ours]]))
        out.append(Ratio(name=f"fv.{ours}_vs_{theirs_label.get(theirs, theirs)}.p{p}",
                         value=value, target=target, tolerance=FV_TOLERANCE, note=note))
    return out


#: targets raised above what the bench records carry (the power kernel's issue)
FV_TARGETS = {"wave_propagation_vs_clawpack_fortran_burgers_p3": 2.0}

#: the power kernel: general p against the special exponents, side by side
POWER_VS_SPECIAL = Target(low=0.8)  # Verlet, N = 4096, p = 1.37 and 0.7 vs p = 1.5
POWER_VS_NP_POWER = Target(low=3.0)  # only where np.power is a scalar call (no AVX-512)
POWER_INTEGRATORS = Target(low=1 / 1.5)  # every integrator, N = 1e3 .. 1e6: within 1.5x
POWER_FV = Target(low=0.7)  # godunov, wave_propagation at 2e4 cells vs their p = 3


def _power_ratios(records: Iterable[dict]) -> list[Ratio]:
    """The power kernel's targets (``benchmarks/power.py``)."""
    out = []
    for r in records:
        kind, p = r["bench"], r["p"]
        # records of the emulated AVX2 child (benchmarks/power.py's bench_avx2)
        emulated = r.get("emulated", "")
        tag = ".avx2_emulated" if emulated else ""
        if kind == "power.verlet":
            n = int(r["N"])
            out.append(Ratio(name=f"power.verlet_vs_p{r['special_p']:g}.p{p:g}.N{n}{tag}",
                             value=_num(r["particle_steps_per_s"]) / _num(r["special_per_s"]),
                             target=POWER_VS_SPECIAL, note=emulated))
            simd = bool(r.get("avx512"))
            out.append(Ratio(
                name=f"power.verlet_vs_np_power.p{p:g}.N{n}{tag}",
                value=_num(r["particle_steps_per_s"]) / _num(r["np_power_per_s"]),
                target=None if simd else POWER_VS_NP_POWER, better="higher",
                note="AVX-512: numpy's power is vectorized, the 3x target is for machines "
                     "without it" if simd else emulated))
        elif kind == "power.kernel":
            for ref, label in (("np_power", "np.power"), ("x_sqrt_x", "x sqrt(x)")):
                out.append(Ratio(
                    name=f"power.kernel_vs_{ref}.p{p:g}{tag}",
                    value=_num(r["kernel_per_s"]) / _num(r[f"{ref}_per_s"]),
                    target=None, better="higher",
                    note="; ".join(filter(None, [
                        emulated, f"the kernel alone / {label}, {r['n']} values"]))))
        elif kind == "power.integrators":
            out.append(Ratio(
                name=f"power.{r['integrator']}_vs_p1.5.p{p:g}.N{int(r['N'])}",
                value=_num(r["per_s"]) / _num(r["special_per_s"]), target=POWER_INTEGRATORS,
                tolerance=LARGE_N_TOLERANCE if int(r["N"]) >= LARGE_N else TOLERANCE))
        elif kind == "power.fv":
            out.append(Ratio(
                name=f"power.fv.{r['method']}.p{p:g}_vs_p{r['reference_p']:g}",
                value=_num(r["cell_updates_per_s"]) / _num(r["reference_per_s"]),
                target=POWER_FV, note=f"{r['cells']} cells"))
    return out


#: the sweep executors: medians of whole sweeps, each from an empty folder;
#: both ratios divide two sweeps run back to back, so load drift between them shows up
SWEEP_TOLERANCE = 0.25
#: pool2_vs_pool1_over_capacity reads the 1.7x target against what two processes can get
#: done together on the machine (``capacity``, 2 on two free cores): 1.7 / 2 = 0.85
SWEEP_TARGETS = {"pool2_vs_pool1": Target(low=1.7),
                 "pool2_vs_pool1_over_capacity": Target(low=0.85),
                 "dask_over_pool": Target(high=1.15)}


def _sweep_ratios(records: Iterable[dict]) -> list[Ratio]:
    """Two pool workers against one, and Dask's LocalCluster against the pool."""
    out = []
    for r in records:
        if r["bench"] != "sweep.executors":
            continue
        note = (f"{r['points']} points, median of {r['repeats']}; machine capacity "
                f"{_num(r.get('capacity')):.2f} of 2")
        for key, target in SWEEP_TARGETS.items():
            out.append(Ratio(name=f"sweep.{key}", value=_num(r.get(key)), target=target,
                             tolerance=SWEEP_TOLERANCE, note=note))
        out.append(Ratio(name="sweep.capacity", value=_num(r.get("capacity")),
                         better="higher", tolerance=SWEEP_TOLERANCE,
                         note="processes' worth of CPU work two processes do together"))
    return out


REDUCERS: dict[str, Callable[[list[dict]], list[Ratio]]] = {
    "lattice": _lattice_ratios,
    "continuum": _continuum_ratios,
    "fv": _fv_ratios,
    "sweep": _sweep_ratios,
    "power": _power_ratios,
}


def reduce_records(records: dict[str, list[dict]]) -> list[Ratio]:
    """The named ratios of one run from each module's records (``{"lattice": [...], ...}``)."""
    unknown = set(records) - set(REDUCERS)
    if unknown:
        raise ValueError(f"unknown module(s) {sorted(unknown)}; known: {sorted(REDUCERS)}")
    return [ratio for module, recs in records.items() for ratio in REDUCERS[module](recs)]


# --------------------------------------------------------------------------- comparison


def compare(ratio: Ratio, baseline: float | None) -> dict:
    """One output row: the ratio, its target, and its change against ``baseline``.

    ``change`` is ``(value - baseline) / |baseline|``. ``regression`` is true when the
    ratio worsened by more than its tolerance: fell (``better = "higher"``), rose
    (``"lower"``), or moved away from the band's centre by more than ``tolerance *
    |baseline|`` (``"centre"``); a ratio that is no longer reached (NaN) against a finite
    baseline also regresses.
    """
    value = ratio.value
    base = None if baseline is None or not math.isfinite(baseline) else float(baseline)
    change, regression = None, False
    if base is not None:
        if not math.isfinite(value):
            regression = True
        elif base != 0.0:
            change = (value - base) / abs(base)
            if ratio.better == "higher":
                regression = change < -ratio.tolerance
            elif ratio.better == "lower":
                regression = change > ratio.tolerance
            else:
                centre = 0.5 * (ratio.target.low + ratio.target.high)
                worse = (abs(value - centre) - abs(base - centre)) / abs(base)
                regression = worse > ratio.tolerance
    return {
        "name": ratio.name,
        "value": value if math.isfinite(value) else None,
        "target": ratio.target.text() if ratio.target else None,
        "better": ratio.better,
        "ok": ratio.target.met(value) if ratio.target else None,
        "baseline": baseline if baseline is None or math.isfinite(baseline) else None,
        "change": change,
        "tolerance": ratio.tolerance,
        "regression": regression,
        "note": ratio.note,
    }


def compare_all(ratios: Sequence[Ratio], baseline: dict[str, float | None]) -> list[dict]:
    """Rows for every ratio against ``baseline`` (name -> value; missing names: no change)."""
    return [compare(r, baseline.get(r.name)) for r in ratios]


def summary(rows: Sequence[dict]) -> str:
    """``"N targets met, M missed, K regressions vs baseline"``."""
    met = sum(row["ok"] is True for row in rows)
    missed = sum(row["ok"] is False for row in rows)
    regressions = sum(row["regression"] for row in rows)
    return f"{met} targets met, {missed} missed, {regressions} regressions vs baseline"


def _fmt(x, spec="{:.3g}") -> str:
    return "-" if x is None else spec.format(x)


def table(rows: Sequence[dict]) -> str:
    """The rows as a Markdown table (readable in a terminal too)."""
    lines = ["| ratio | value | target | ok | baseline | change | regression | note |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for row in rows:
        ok = {True: "yes", False: "NO", None: ""}[row["ok"]]
        flag = "REGRESSION" if row["regression"] else ""
        lines.append(f"| {row['name']} | {_fmt(row['value'])} | {row['target'] or '-'} | "
                     f"{ok} | {_fmt(row['baseline'])} | {_fmt(row['change'], '{:+.0%}')} | "
                     f"{flag} | {row['note']} |")
    return "\n".join(lines)


# --------------------------------------------------------------------------- running


class _JsonLines(io.TextIOBase):
    """A stdout stand-in that collects the JSON lines a bench module prints."""

    def __init__(self, module: str):
        self.module, self.records, self._buffer = module, [], ""

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        self._buffer += text
        *lines, self._buffer = self._buffer.split("\n")
        for line in filter(str.strip, lines):
            record = json.loads(line)
            self.records.append(record)
            print(f"  {self.module}: {record['bench']}", file=sys.stderr, flush=True)
        return len(text)


def run_modules(quick: bool) -> tuple[dict[str, list[dict]], dict[str, float]]:
    """Run every bench module's ``main`` here; returns records and seconds per module."""
    import importlib

    records, seconds = {}, {}
    for key, module_name, argv in MODULES:
        main = importlib.import_module(module_name).main
        sink = _JsonLines(key)
        print(f"running {module_name}{' --quick' if quick else ''}", file=sys.stderr)
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(sink):
            status = main([*argv, *(["--quick"] if quick else [])])
        seconds[key] = time.perf_counter() - t0
        if status != 0:
            raise RuntimeError(f"{module_name} exited with status {status}")
        records[key] = sink.records
    return records, seconds


def machine() -> dict:
    """The facts that make a baseline comparable: cores, CPU model, numpy, Python."""
    import numpy

    model = "unknown"
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return {"nproc": len(os.sched_getaffinity(0)), "cpu_model": model,
            "numpy": numpy.__version__, "python": platform.python_version(),
            "platform": platform.platform()}


def _load() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


def loaded(before: Sequence[float], after: Sequence[float], nproc: int) -> bool:
    """Whether the 1-minute load average exceeded the core count at either end of the run."""
    return max(before[0], after[0]) > nproc


def load_baseline(path: Path, mode: str) -> tuple[dict[str, float | None], dict]:
    """The baseline's ratios for ``mode`` (``"full"`` or ``"quick"``) and its metadata."""
    if not path.exists():
        return {}, {}
    entry = json.loads(path.read_text()).get("modes", {}).get(mode, {})
    return dict(entry.get("ratios", {})), {k: v for k, v in entry.items() if k != "ratios"}


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` beside ``path`` and rename it into place (never a half-written file)."""
    from compare._io import atomic_path

    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def _is_report(data: bytes) -> bool:
    """Whether ``data`` is a report this tool wrote (``--out``)."""
    report = json.loads(data)
    return isinstance(report, dict) and {"rows", "summary", "machine"} <= set(report)


def _is_records(data: bytes) -> bool:
    """Whether ``data`` is a raw-records file this tool wrote (one JSON object a line)."""
    lines = data.decode("utf-8").splitlines()
    return all(isinstance(json.loads(line), dict) for line in lines[:1000])


def check_outputs(out: Path, force: bool) -> None:
    """Refuse, before anything runs, to replace files at ``--out`` (the report and the
    ``bench-*.jsonl`` beside it) that this tool did not write; ``force`` moves them aside
    (:func:`compare._io.check_file`)."""
    from compare._io import check_file

    check_file(out, _is_report, force)
    for path in sorted(out.parent.glob("bench-*.jsonl")):
        check_file(path, _is_records, force)


def update_baseline(path: Path, mode: str, entry: dict) -> None:
    """Replace ``mode``'s entry in the baseline file, keeping the other mode's."""
    data = json.loads(path.read_text()) if path.exists() else {}
    data["about"] = ("Ratios of a real run of benchmarks/run.py on the machine below; "
                     "rewrite with `hertzshock bench all --update-baseline [--quick]`.")
    data.setdefault("modes", {})[mode] = entry
    write_atomic(path, json.dumps(data, indent=1, sort_keys=False) + "\n")


def main(argv: Sequence[str] | None = None) -> int:
    """Run, reduce, compare, print, write; returns 0 (benchmarks inform, they do not gate)."""
    from benchmarks import parser

    ap = parser("all", __doc__)
    ap.add_argument("--quick", action="store_true", help="each module's --quick (~2 min)")
    ap.add_argument("--update-baseline", action="store_true",
                    help=f"write this run's ratios as the baseline of its mode ({BASELINE})")
    ap.add_argument("--out", type=Path, default=Path("out/bench.json"),
                    help="JSON output (default out/bench.json); raw records go beside it")
    ap.add_argument("--force", action="store_true",
                    help="--out (or a bench-*.jsonl beside it) exists and is not this tool's "
                         "output: move it aside instead of refusing")
    ap.add_argument("--note", default="",
                    help="stored with the run, e.g. what else loaded the machine")
    ap.add_argument("--baseline", type=Path, default=BASELINE, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    mode = "quick" if args.quick else "full"
    try:
        check_outputs(args.out, args.force)
    except ValueError as exc:
        print(f"hertzshock bench all: error: {exc}", file=sys.stderr)
        return 2

    started, load_before = _dt.datetime.now(_dt.UTC), _load()
    records, seconds = run_modules(args.quick)
    load_after = _load()
    ratios = reduce_records(records)
    base, base_meta = load_baseline(args.baseline, mode)
    rows = compare_all(ratios, base)
    here = machine()

    print(table(rows))
    if base_meta and base_meta.get("machine", {}).get("cpu_model") != here["cpu_model"]:
        print(f"note: the baseline comes from another machine "
              f"({base_meta['machine'].get('cpu_model')}); changes are indicative only")
    missing = sorted(set(base) - {row["name"] for row in rows})
    if missing:
        print(f"note: in the baseline but not measured by this run: {', '.join(missing)}")
    if not base:
        print(f"note: no {mode} baseline in {args.baseline}; nothing to compare against")
    entry = {
        "date": started.isoformat(timespec="seconds"),
        "mode": mode,
        "machine": here,
        "load_average_1_5_15_min": {"before": load_before, "after": load_after},
        "seconds": {k: round(v, 1) for k, v in seconds.items()},
        "loaded": loaded(load_before, load_after, here["nproc"]),
        "default_tolerance": TOLERANCE,
        "note": args.note,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(args.out, json.dumps({**entry, "baseline": base_meta, "rows": rows,
                                       "summary": summary(rows)}, indent=1) + "\n")
    for key, recs in records.items():
        path = args.out.parent / f"bench-{key}.jsonl"
        write_atomic(path, "".join(json.dumps(rec) + "\n" for rec in recs))
    if args.update_baseline:
        update_baseline(args.baseline, mode, {**entry, "ratios": {
            row["name"]: row["value"] for row in rows}})
        print(f"baseline ({mode}) written to {args.baseline}")
    print(f"wrote {args.out}; {sum(seconds.values()):.0f} s; load average {load_before} "
          f"-> {load_after}")
    if loaded(load_before, load_after, here["nproc"]):
        print(f"note: the machine was loaded (1-min load average above its {here['nproc']} "
              "cores): expect noise beyond the tolerances, rerun before trusting a regression")
    print(summary(rows))
    return 0

