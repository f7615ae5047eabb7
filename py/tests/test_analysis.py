"""``adcs.analysis``: seed B's periodic solutions of (2') and their families (Rust ``adcs_sim::analysis``)."""

from __future__ import annotations

import numpy as np
import pytest

import adcs
from adcs import analysis


def test_periodic_orbit_is_stable_and_law10_more_than_law9() -> None:
    # docs/seed-b-periodic.md, first revolution: rho 0.87395 (law 9) and 0.83323 (law 10).
    a = analysis.periodic_orbit("seed_b_9")
    b = analysis.periodic_orbit("seed_b_10")
    for d in (a, b):
        assert d["monodromy"].shape == (6, 6)
        m = np.sort(np.abs(np.linalg.eigvals(d["monodromy"])))[::-1]
        # The returned multipliers are the monodromy's eigenvalues (numpy's own, to rounding).
        assert np.allclose(m, np.abs(d["multipliers"]), rtol=1e-9, atol=1e-12)
        assert d["rho"] < 1.0 and d["sigma_per_s"] > 0.0
        assert abs(d["sigma_per_s"] + np.log(d["rho"]) / d["period_s"]) < 1e-15
    assert b["sigma_per_s"] > a["sigma_per_s"]
    assert abs(a["rho"] - 0.87395) < 1e-4 and abs(b["rho"] - 0.83323) < 1e-4


def test_families_arrays() -> None:
    f = analysis.families("seed_b_10", longitudes_deg=[0.0, 10.0])
    assert f["gamma_delta_beta_deg"].shape == (2, 3)
    assert f["multipliers"].shape == (2, 6)
    assert f["converged"].all() and (f["sigma_per_s"] > 0).all()


def test_bad_law_names_the_field() -> None:
    with pytest.raises(adcs.InputError, match="law"):
        analysis.periodic_orbit("seed_b_11")
