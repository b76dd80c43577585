"""hertzshock's measurement tools: benchmarks, hard-case matrices, doc and data generators.

They live outside the three library packages (``lattice``, ``continuum``, ``compare``)
and are not in the installed wheel: they run from a source checkout, through
``hertzshock bench TOOL`` (``make bench`` runs ``hertzshock bench all``), and the tests
import them as this package (``pythonpath = ["."]`` in the pytest configuration).

Every tool is a module with ``main(argv) -> int`` whose parser comes from
:func:`parser`; :data:`TOOLS` names them for the command line.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TOOLS", "Tool", "parser"]


@dataclass(frozen=True, kw_only=True)
class Tool:
    """One tool: the module whose ``main(argv)`` runs it, and one line about it."""

    module: str
    summary: str


#: name -> tool, in the order ``hertzshock bench --help`` lists them.
TOOLS = {
    "all": Tool(module="benchmarks.run",
                summary="every performance ratio against benchmarks/baseline.json (make bench)"),
    "lattice": Tool(module="benchmarks.lattice_bench",
                    summary="lattice throughput, cost scaling in N, time to equal error"),
    "continuum": Tool(module="benchmarks.continuum_bench",
                      summary="shock time, characteristics and Lax-Oleinik kernels"),
    "fv": Tool(module="benchmarks.fv_bench",
               summary="finite volumes: throughput and time to equal error against PyClaw"),
    "sweep": Tool(module="benchmarks.sweep_bench",
                  summary="sweep executors: one and two pool workers, a Dask LocalCluster"),
    "hard-lattice": Tool(module="benchmarks.hard_lattice_matrix",
                         summary="the lattice hard-case matrix (docs/hard-lattice.md)"),
    "sensitive-lattice": Tool(module="benchmarks.hard_lattice",
                              summary="the sensitive regime p = 0.5, small d0 "
                                      "(docs/hard-lattice.md)"),
    "hard-continuum": Tool(module="benchmarks.hard_continuum_matrix",
                           summary="the continuum hard-case matrix (writes "
                                   "docs/hard-continuum.md)"),
    "power": Tool(module="benchmarks.power",
                  summary="the general-p power kernel against the special exponents"),
    "power-accuracy": Tool(module="benchmarks.power_accuracy",
                           summary="the power kernel's largest error against an "
                                   "extended-precision reference (docs/kernels.md)"),
    "auto-rule": Tool(module="benchmarks.auto_rule",
                      summary="auto's integrator choice over the hard matrix grid "
                              "(docs/lattice.md)"),
    "atlas-study": Tool(module="benchmarks.atlas_study",
                        summary="the atlas's fitted amplitudes: their approach, the bead "
                                "on the step, the gaps to KdV and Toda (docs/atlas.md)"),
    "refusals": Tool(module="benchmarks.refusals",
                     summary="every refused input from the command line: exit code, "
                             "message, wall time, peak RSS (docs/robustness.md)"),
    "cost-bound": Tool(module="benchmarks.cost_bound",
                       summary="the cost estimate against the measured peak RSS and wall "
                               "time of every built-in scene, sweep and reproduce --quick "
                               "(docs/robustness.md)"),
    "regression-data": Tool(module="benchmarks.regression_cases",
                            summary="rebuild the stored results of tests/regression"),
}


def parser(name: str, description: str | None):
    """The argument parser of tool ``name``: ``hertzshock bench NAME``, one-line errors."""
    from compare.cli import Parser

    return Parser(prog=f"hertzshock bench {name}", description=description)
