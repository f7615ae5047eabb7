"""Seed A's equilibria and dominance map from Python (adcs.analysis, DIGEST A.5-A.6)."""

import numpy as np
import pytest

import adcs
from adcs import analysis

MU = 3.986004418e14
R_E = 6378136.3


def table4_spacecraft(theta1_m: float, theta2_m: float, rho: float, altitude_m: float):
    # J = diag(J_x, J_x + theta1 / per, J_x + theta2 / per), per = w^2 / (c0 q S_x) (A-u9).
    r = R_E + altitude_m
    w2, v2 = MU / r**3, MU / r
    per = w2 / (2.2 * 0.5 * rho * v2 * 0.01)
    sc = analysis.box_spacecraft("3U", cp_offset_b_m=(-0.03, 0.0, 0.0))
    sc["inertia_kgm2"] = np.array([0.01, 0.01 + theta1_m / per, 0.01 + theta2_m / per])
    return sc


def test_equilibria_reproduce_the_digest_table4_sample():
    pytest.importorskip("pandas")
    # DIGEST Part E item 4: x_d = -0.03, k_s = 3, theta1 = 0.05, theta2 = 0.06 -> 24 equilibria with
    # alpha3..alpha6 = 59.036, 161.565, 53.130, 167.471 deg (printed to 3 decimals: 5e-4 deg).
    sc = table4_spacecraft(0.05, 0.06, 1e-13, 400e3)
    df = analysis.equilibria(sc, 400e3, density_kg_m3=1e-13, starts=2048)
    assert len(df) == 24
    for want in (59.036, 161.565, 53.130, 167.471):
        assert np.min(np.abs(df["alpha_deg"].to_numpy() - want)) < 5e-4
    q = df[["q_w", "q_x", "q_y", "q_z"]].to_numpy()
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert set(df["stability"]) <= {"stable", "marginal", "unstable"}
    assert all(len(e) == 6 for e in df["eigenvalues"])
    assert (df["residual_rel"] < 1e-10).all()


def test_pure_gravity_gradient_lagrange_attitudes_are_the_stable_ones():
    pytest.importorskip("pandas")
    sc = analysis.box_spacecraft("3U", cp_offset_b_m=(0.0, 0.0, 0.0))
    sc["inertia_kgm2"] = np.array([0.02, 0.03, 0.01])  # Lagrange: J_normal > J_velocity > J_radial
    df = analysis.equilibria(sc, 500e3, density_kg_m3=0.0, starts=1024)
    assert len(df) == 24
    stable = df[df["stable"]]
    assert len(stable) == 4
    # All four have the body x along the velocity: alpha = 0 or 180 deg.
    assert np.all(np.minimum(stable["alpha_deg"], 180.0 - stable["alpha_deg"]) < 1e-6)


def test_equilibria_bad_input_names_the_argument():
    sc = analysis.box_spacecraft("3U")
    with pytest.raises(adcs.InputError, match="altitude_m"):
        analysis.equilibria(sc, 50.0)
    sc["inertia_kgm2"] = np.array([1.0, 2.0])
    with pytest.raises(adcs.InputError, match="inertia_kgm2"):
        analysis.equilibria(sc, 400e3)


def test_dominance_map_regions_and_boundaries():
    d = analysis.dominance_map("3U", altitudes_m=[250e3, 700e3], margins=[0.1], atmosphere="us1976")
    assert d["region"].shape == (2, 1)
    assert d["region"][0, 0] == 1 and d["region"][1, 0] == 3
    # 3U: m = (3 sqrt 2 + sqrt 19) / 2 (area moment factor of the module doc).
    assert abs(d["area_moment_factor"] - (3 * np.sqrt(2) + np.sqrt(19)) / 2) < 1e-12
    b = d["boundary_margins"]
    assert b.shape == (2, 3) and np.all(b[:, 0] > b[:, 1]) and np.all(b[:, 1] > b[:, 2])
    hi = analysis.dominance_map("3U", altitudes_m=[400e3], margins=[0.05], atmosphere="msis-high")
    lo = analysis.dominance_map("3U", altitudes_m=[400e3], margins=[0.05], atmosphere="msis-low")
    assert hi["ratio"][0, 0] > 3 * lo["ratio"][0, 0]
    with pytest.raises(adcs.InputError, match="atmosphere"):
        analysis.dominance_map("3U", atmosphere="gost")


def test_dominance_plot_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    from adcs import plot

    m = analysis.dominance_map("3U", altitudes_m=np.linspace(200e3, 700e3, 11), margins=np.geomspace(1e-3, 0.5, 9))
    out = tmp_path / "fig2.png"
    plot.dominance_map({"3U": m}, out)
    assert out.stat().st_size > 1000
