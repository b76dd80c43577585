"""Predicted shock (breaking) time: the computation and its command-line entry point.

``shock_time`` and ``ShockPrediction`` live in :mod:`.prediction`; ``main`` (the
argument parsing behind ``python -m continuum.shock_time``) in :mod:`.cli`. This is a
package rather than a module so that ``python -m`` runs ``__main__`` without
re-importing the module that the ``continuum`` package has already imported.
"""

from .cli import main
from .prediction import ShockPrediction, shock_time

__all__ = ["ShockPrediction", "main", "shock_time"]
