"""Predicted shock (breaking) time: :func:`shock_time` and :class:`ShockPrediction`.

The computation lives in :mod:`.prediction`; the command line is ``hertzshock
shock-time`` (:mod:`compare.cli`).
"""

from .prediction import ShockPrediction, shock_time

__all__ = ["ShockPrediction", "shock_time"]
