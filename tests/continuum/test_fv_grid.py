"""Grid: validation, geometry, exact initial averages."""

import numpy as np
import pytest

from continuum import Grid, Sech, Step


def test_grid_geometry_is_exact_at_the_ends():
    g = Grid(x_min=-3.0, x_max=5.0, cells=16)
    assert g.dx == 0.5 and g.length == 8.0
    assert g.edges.shape == (17,) and g.edges[0] == -3.0 and g.edges[-1] == 5.0
    np.testing.assert_allclose(g.centers, 0.5 * (g.edges[1:] + g.edges[:-1]), rtol=0, atol=1e-15)
    assert g.to_dict() == {"x_min": -3.0, "x_max": 5.0, "cells": 16}


def test_grid_averages_are_the_profiles_exact_cell_averages():
    g = Grid(x_min=-200.0, x_max=200.0, cells=400)
    prof = Sech(a=0.01, b=0.3)
    avg = g.averages(prof)
    np.testing.assert_array_equal(avg, prof.cell_averages(g.edges))
    assert avg.sum() * g.dx == pytest.approx(prof.mass(), rel=1e-13)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"x_min": 1.0, "x_max": 1.0, "cells": 4}, "`x_max`"),
        ({"x_min": 0.0, "x_max": np.inf, "cells": 4}, "`x_max`"),
        ({"x_min": np.nan, "x_max": 1.0, "cells": 4}, "`x_min`"),
        ({"x_min": 0.0, "x_max": 1.0, "cells": 0}, "`cells`"),
        ({"x_min": 0.0, "x_max": 1.0, "cells": 2.5}, "`cells`"),
        ({"x_min": 0.0, "x_max": 1.0, "cells": True}, "`cells`"),
    ],
)
def test_grid_rejects_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Grid(**kwargs)


def test_grid_is_frozen_and_keyword_only():
    g = Grid(x_min=0.0, x_max=1.0, cells=2)
    with pytest.raises(AttributeError):
        g.cells = 3
    with pytest.raises(TypeError):
        Grid(0.0, 1.0, 2)
    with pytest.raises(TypeError, match="`profile`"):
        g.averages(Step)
