"""Chain geometry (contacts, strains from displacements) and one validation test per
rule of the constructor."""

import math

import numpy as np
import pytest

from lattice import BOUNDARIES, Chain, Hertz

LAW = Hertz(p=1.5, delta0=0.1)


@pytest.mark.parametrize(("boundary", "expected"), [
    ("fixed", np.arange(0, 6)),
    ("free", np.arange(1, 5)),
    ("periodic", np.arange(0, 5)),
])
def test_chain_contacts_per_boundary(boundary, expected):
    chain = Chain(law=LAW, sites=5, boundary=boundary)
    np.testing.assert_array_equal(chain.contacts, expected)
    assert chain.n_contacts == expected.size


def test_chain_boundaries_registry():
    assert set(BOUNDARIES) == {"fixed", "free", "periodic"}


U = np.array([0.3, -0.1, 0.4, 0.0])


def test_chain_strain_fixed_includes_walls():
    chain = Chain(law=LAW, sites=4, boundary="fixed")
    y = chain.strain(U, walls=(0.5, -0.2))
    np.testing.assert_allclose(y, [0.5 - 0.3, 0.4, -0.5, 0.4, 0.2], rtol=1e-15)


def test_chain_strain_free_is_inner_differences():
    chain = Chain(law=LAW, sites=4, boundary="free")
    np.testing.assert_allclose(chain.strain(U), [0.4, -0.5, 0.4], rtol=1e-15)


def test_chain_strain_periodic_closes_with_winding():
    chain = Chain(law=LAW, sites=4, boundary="periodic")
    y = chain.strain(U, winding=0.7)
    np.testing.assert_allclose(y, [0.7 + 0.0 - 0.3, 0.4, -0.5, 0.4], rtol=1e-15)
    assert y.sum() == pytest.approx(0.7, rel=1e-15)


def test_chain_strain_broadcasts_over_leading_axes():
    chain = Chain(law=LAW, sites=4, boundary="fixed")
    u = np.stack([U, 2 * U])
    y = chain.strain(u, walls=(np.array([0.0, 0.0]), np.array([0.0, 0.0])))
    assert y.shape == (2, 5)
    np.testing.assert_allclose(y[1], 2 * y[0], rtol=1e-15)


def test_chain_sum_of_fixed_strains_is_wall_gap():
    # Telescoping sum: sum_k y_k = u_{-1} - u_N for any displacements.
    chain = Chain(law=LAW, sites=50, boundary="fixed")
    u = np.random.default_rng(1).normal(size=50)
    y = chain.strain(u, walls=(0.25, -0.5))
    assert y.sum() == pytest.approx(0.75, rel=1e-13)


def test_chain_mass_defaults_to_unit():
    chain = Chain(law=LAW, sites=4)
    assert chain.uniform_mass
    np.testing.assert_array_equal(chain.mass, np.ones(4))
    dimer = Chain(law=LAW, sites=4, masses=[1.0, 3.0, 1.0, 3.0])
    assert not dimer.uniform_mass
    np.testing.assert_array_equal(dimer.mass, [1.0, 3.0, 1.0, 3.0])


def test_chain_masses_are_a_frozen_copy():
    m = np.ones(4)
    chain = Chain(law=LAW, sites=4, masses=m)
    m[0] = 5.0
    assert chain.masses[0] == 1.0
    with pytest.raises(ValueError, match="read-only"):
        chain.masses[0] = 2.0


def test_chain_describe_is_plain_data():
    d = Chain(law=LAW, sites=4, boundary="periodic", damping=0.1).describe()
    assert d == {"law": "hertz", "law_params": {"p": 1.5, "delta0": 0.1, "contact_loss": True},
                 "sites": 4, "boundary": "periodic", "masses": None, "damping": 0.1}


# -- validation: one test per rule ------------------------------------------------------
def test_chain_rejects_non_law():
    with pytest.raises(TypeError, match=r"`law` must be a lattice force law, got str"):
        Chain(law="hertz", sites=10)


@pytest.mark.parametrize("sites", [2, 0, -5])
def test_chain_rejects_too_few_sites(sites):
    msg = rf"`sites` = {sites} is out of range; allowed: sites >= 3"
    with pytest.raises(ValueError, match=msg):
        Chain(law=LAW, sites=sites)


@pytest.mark.parametrize("sites", [10.0, True, "10"])
def test_chain_rejects_noninteger_sites(sites):
    with pytest.raises(TypeError, match=r"`sites` must be an integer"):
        Chain(law=LAW, sites=sites)


def test_chain_rejects_unknown_boundary_with_suggestion():
    with pytest.raises(ValueError, match=r"`boundary` = 'periodc' is unknown; allowed: fixed, "
                                         r"free, periodic; did you mean 'periodic'\?"):
        Chain(law=LAW, sites=10, boundary="periodc")


def test_chain_rejects_masses_of_wrong_shape():
    with pytest.raises(ValueError, match=r"`masses` has shape \(9,\); expected \(10,\)"):
        Chain(law=LAW, sites=10, masses=np.ones(9))


@pytest.mark.parametrize("bad", [0.0, -1.0])
def test_chain_rejects_nonpositive_masses(bad):
    m = np.ones(10)
    m[3] = bad
    msg = r"`masses`\[3\] = .* is out of range; allowed: masses > 0"
    with pytest.raises(ValueError, match=msg):
        Chain(law=LAW, sites=10, masses=m)


def test_chain_rejects_nonfinite_masses():
    m = np.ones(10)
    m[4] = math.inf
    with pytest.raises(ValueError, match=r"`masses` has a non-finite entry at index 4"):
        Chain(law=LAW, sites=10, masses=m)


def test_chain_rejects_negative_damping():
    msg = r"`damping` = -0.1 is out of range; allowed: damping >= 0"
    with pytest.raises(ValueError, match=msg):
        Chain(law=LAW, sites=10, damping=-0.1)
