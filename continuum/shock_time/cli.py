"""Command line for the predicted shock time of the paper's sech pulse.

``python -m continuum.shock_time --p P --delta0 D [--a A --b B --eps E --theta T
--direction {1,-1}] [--json]`` prints ``T_s`` (continuum units), ``t_s = T_s / eps``
(lattice time), the breaking characteristic's ``X0``, the breaking position and any
degeneracy. Bad input gives one line on stderr and exit code 2. Thin by design: it
parses, builds the objects and calls :func:`shock_time`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

from .._checks import positive
from ..errors import ContinuumError
from ..flux import Flux
from ..profiles import Sech
from .prediction import shock_time

__all__ = ["build_parser", "main"]

PROG = "python -m continuum.shock_time"


class _UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, no usage dump
        raise _UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (reusable by a parent CLI as a template)."""
    ap = _Parser(prog=PROG, description="Predicted shock time of Y0 = a sech(b X).")
    ap.add_argument("--p", type=float, required=True, help="contact exponent p > 0")
    ap.add_argument("--delta0", type=float, required=True, help="precompression >= 0")
    ap.add_argument("--a", type=float, default=0.01, help="pulse amplitude (default 0.01)")
    ap.add_argument("--b", type=float, default=0.3, help="pulse inverse width (default 0.3)")
    ap.add_argument("--eps", type=float, default=1.0, help="long-wave scale, t = T / eps")
    ap.add_argument("--theta", type=float, default=None,
                    help="amplitude restriction 0 < theta < 1 (min over Y0 >= theta a)")
    ap.add_argument("--direction", type=int, default=1, help="+1 right-moving, -1 left")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    return ap


def _num(v: float | None) -> float | None:
    return v if v is None or math.isfinite(v) else None


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 success, 2 bad input or failure)."""
    try:
        args = build_parser().parse_args(argv)
        flux = Flux(p=args.p, delta0=args.delta0, direction=args.direction)
        pred = shock_time(flux, Sech(a=args.a, b=args.b), theta=args.theta)
        eps = positive("eps", args.eps)
    except SystemExit as stop:  # --help
        return int(stop.code or 0)
    except (_UsageError, ValueError, TypeError, ContinuumError) as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    t_s = pred.lattice_time(eps)
    if args.json:
        record = {
            "p": flux.p, "delta0": flux.delta0, "direction": flux.direction,
            "a": args.a, "b": args.b, "eps": eps, "theta": args.theta,
            "T_s": _num(pred.time), "t_s": _num(t_s), "x0": pred.x0,
            "position": pred.position, "degenerate": pred.degenerate, "reason": pred.reason,
        }
        print(json.dumps(record, allow_nan=False))
        return 0
    print(f"T_s = {pred.time:.10g} (continuum)   "
          f"t_s = T_s / eps = {t_s:.10g} (lattice, eps = {eps:g})")
    if pred.x0 is not None:
        print(f"X0 = {pred.x0:.10g}   breaking position = {pred.position:.10g}")
    print(f"degenerate: {'yes' if pred.degenerate else 'no'}")
    if pred.reason:
        print(f"note: {pred.reason}")
    return 0
