"""Results of small fixed runs against the stored ``data/*.npz``.

``benchmarks/regression_cases.py`` defines the runs and rebuilds the files.

Relative tolerance 1e-9 of the largest value: far below any method's error, far above
the last-bit differences a numpy or numba upgrade may bring.
"""

import numpy as np
import pytest

from benchmarks import regression_cases as cases

RTOL = 1e-9


@pytest.mark.parametrize("name", sorted(cases.CASES))
def test_regression_matches_stored_result(name):
    stored = np.load(cases.DATA / f"{name}.npz")
    now = cases.compute(name)
    assert set(stored.files) == set(now)
    for key in stored.files:
        ref = stored[key]
        assert now[key].shape == ref.shape, key
        scale = np.max(np.abs(ref))
        assert np.max(np.abs(now[key] - ref)) <= RTOL * scale, key
