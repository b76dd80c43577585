"""The ``hertzshock`` command line: thin, it parses, calls the public API, writes files.

Subcommands so far: ``shock-time`` (the predicted breaking time), ``methods`` (the
registries), ``bench lattice|continuum|fv`` and ``demo``.  Bad input gives one clear line
on stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

BENCHES = {"lattice": "lattice.bench", "continuum": "continuum.bench",
           "fv": "continuum.fv.bench"}


def _methods(args) -> int:
    from continuum.solve import SOLVERS
    from lattice import INTEGRATORS

    rows = [{"family": "lattice integrator", "name": name,
             "order": getattr(cls, "order", None)} for name, cls in INTEGRATORS.items()]
    rows += [{"family": "continuum solver", "name": name, "order": cls.order}
             for name, cls in SOLVERS.items()]
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        for r in rows:
            print(f"{r['family']:<22} {r['name']:<14} order {r['order']}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="hertzshock", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("shock-time", add_help=False,
                   help="predicted shock time T_s (see `hertzshock shock-time --help`)")
    m = sub.add_parser("methods", help="list the registered methods")
    m.add_argument("--json", action="store_true")
    b = sub.add_parser("bench", add_help=False,
                       help=f"benchmarks: bench {'|'.join(BENCHES)} (JSON lines)")
    b.add_argument("target", choices=list(BENCHES))
    d = sub.add_parser("demo", add_help=False, help="the p = 1.5 space-time demo")
    del d
    if not argv:
        ap.print_usage(sys.stderr)
        return 2
    command, rest = argv[0], argv[1:]
    try:
        if command == "shock-time":
            from continuum.shock_time.cli import main as shock_main

            return shock_main(rest)
        if command == "bench" and rest and rest[0] in BENCHES:
            import importlib

            return importlib.import_module(BENCHES[rest[0]]).main(rest[1:])
        if command == "demo":
            from .demo import main as demo_main

            return demo_main(rest)
        args = ap.parse_args(argv)
        return _methods(args)
    except SystemExit as exc:  # argparse: 0 for --help, 2 for bad arguments
        return int(exc.code or 0)
    except (ValueError, TypeError) as exc:
        print(f"hertzshock: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
