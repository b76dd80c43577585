"""Convergence studies and work-precision diagrams across every solver (docs/studies.md).

:func:`converge` and :func:`work_precision` run refinement series (ratio 2) of every
continuum method over cells and every lattice integrator over ``dt`` against exact
solutions where they exist (characteristics, Lax-Oleinik, Bessel, Toda) and a stated
fine reference otherwise; they return a :class:`StudyResult` of tidy records and
observed orders. :func:`cost_of_accuracy` turns records into seconds per error target;
:func:`shock_time_costs` measures what knowing the shock time to a given accuracy
costs each method class. Each continuum method is converged against its own model
(:mod:`compare.studies.own`); :func:`continuum_limit` measures the chain's own
convergence to the continuum as the pulse widens. Plotting and files:
:mod:`compare.study_report`.
"""

from .cases import (
    REFERENCE_FLOOR,
    ContinuumCase,
    LatticeCase,
    bessel_case,
    continuum_cases,
    exact_references,
    lattice_case,
    toda_case,
)
from .limit import LimitResult, continuum_limit, moving_average
from .series import (
    METRICS,
    TARGETS,
    Order,
    StudyResult,
    continuum_methods,
    converge,
    cost_of_accuracy,
    lattice_methods,
    observed_order,
    relative_errors,
    scene_label,
    split_methods,
    work_precision,
)
from .shock import shock_time_costs

__all__ = [
    "METRICS", "REFERENCE_FLOOR", "TARGETS", "ContinuumCase", "LatticeCase", "LimitResult",
    "Order", "continuum_limit", "moving_average",
    "StudyResult", "bessel_case", "continuum_cases", "continuum_methods", "converge",
    "cost_of_accuracy", "exact_references", "lattice_case", "lattice_methods", "observed_order",
    "relative_errors", "scene_label", "shock_time_costs", "split_methods", "toda_case",
    "work_precision",
]
