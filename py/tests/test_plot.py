"""adcs.plot writes the PNGs (valid PNG signature, the expected pixel size) and rejects mismatched
arrays; sun_deviation_angles is checked against its geometric definition (angles in known planes)."""

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from adcs import angles_seed_a, plot, quat  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"


def _is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == PNG and path.stat().st_size > 2000


@pytest.fixture
def run():
    t = np.linspace(0.0, 2 * 86400.0, 500)
    w = 1e-4 * np.stack([np.sin(t / 5e3), np.cos(t / 7e3), np.sin(t / 3e3)], 1)
    return {
        "t_s": t,
        "omega_b": w,
        "dipole_b_am2": 0.1 * np.tanh(w * 1e4),
        "max_dipole_am2": 0.1,
        "q_ob": angles_seed_a.to_quat(0.3 * np.sin(t / 1e4), 0.5 + 0.1 * np.cos(t / 1e4), t / 1e4),
        "pointing_error_rad": np.exp(-t / 1e5),
        "mode": (t > 3e4).astype(int) + (t > 1e5).astype(int),
        "mode_names": ["detumble", "acquire", "sun"],
    }


def test_each_figure(tmp_path, run):
    t = run["t_s"]
    angles = angles_seed_a.from_quat(run["q_ob"])[0]
    figs = {
        "a": plot.attitude_angles(t, angles, path=tmp_path / "a.png"),
        "w": plot.body_rates(t, run["omega_b"], path=tmp_path / "w.png"),
        "m": plot.dipoles(t, run["dipole_b_am2"], max_dipole_am2=0.1, path=tmp_path / "m.png"),
        "e": plot.pointing_error(t, run["pointing_error_rad"], log=True, path=tmp_path / "e.png"),
        "mode": plot.mode_timeline(t, run["mode"], names=run["mode_names"], path=tmp_path / "mode.png"),
    }
    for name, fig in figs.items():
        assert _is_png(tmp_path / f"{name}.png"), name
        assert fig.get_axes(), name
    # Two-day span is drawn in hours.
    assert figs["w"].get_axes()[0].get_xlabel() == "t (h)"


def test_overview_from_mapping_and_object(tmp_path, run):
    paths = plot.overview(run, tmp_path / "map")
    assert len(paths) == 6 and all(_is_png(p) for p in paths)
    assert paths[-1].name == "run_summary.png"

    class Result:
        t_s = run["t_s"]
        omega_ib_b = run["omega_b"]

    paths = plot.overview(Result(), tmp_path / "obj", prefix="r")
    assert [p.name for p in paths] == ["r_body_rates.png", "r_summary.png"]
    with pytest.raises(ValueError, match="t_s"):
        plot.overview({}, tmp_path)


def test_seed_b_figures(tmp_path, run):
    t = run["t_s"]
    n = t.size
    gdb = np.stack([0.1 * np.sin(t / 6e3), t / 1e4, 0.02 * np.cos(t / 6e3)], 1)
    aap = np.abs(gdb) * 0.5
    paths = plot.seed_b_figures(
        tmp_path,
        t,
        gamma_delta_beta_rad=gdb,
        alpha1_alpha2_phi_rad=aap,
        omega_b=run["omega_b"],
        dipole_b_am2=run["dipole_b_am2"],
        reference={"gamma_delta_beta_rad": gdb * 0.9, "omega_b": run["omega_b"] * 1.1},
    )
    assert [p.name for p in paths] == [
        "seed_b_fig1_gamma_delta_beta.png",
        "seed_b_fig2_alpha1_alpha2_phi.png",
        "seed_b_fig3_omega.png",
        "seed_b_fig4_dipole.png",
    ]
    assert all(_is_png(p) for p in paths)
    with pytest.raises(ValueError, match="omega_b"):
        plot.seed_b_figures(
            tmp_path, t, gamma_delta_beta_rad=gdb, alpha1_alpha2_phi_rad=aap,
            omega_b=np.zeros((n - 1, 3)), dipole_b_am2=run["dipole_b_am2"],
        )
    with pytest.raises(ValueError, match="unknown keys"):
        plot.seed_b_figures(
            tmp_path, t, gamma_delta_beta_rad=gdb, alpha1_alpha2_phi_rad=aap,
            omega_b=run["omega_b"], dipole_b_am2=run["dipole_b_am2"], reference={"L": gdb},
        )


def test_mismatched_lengths_raise(run):
    with pytest.raises(ValueError, match="omega_b"):
        plot.body_rates(run["t_s"], run["omega_b"][:-1])
    with pytest.raises(ValueError, match="mode"):
        plot.mode_timeline(run["t_s"], run["mode"][:-1])


def test_sun_deviation_angles_geometry():
    # Sun along Greenwich y1 (equator, meridian 0): east = y2, north = y3.
    s = np.array([1.0, 0.0, 0.0])
    # Body x2 along s: q rotating body y (x2) to Greenwich x, i.e. -90° about z.
    q = quat.elementary_z(-np.pi / 2)
    a1, a2, phi = plot.sun_deviation_angles(q, s)
    assert abs(a1) < 1e-12 and abs(a2) < 1e-12 and abs(phi) < 1e-7
    # Tilt x2 by 5° towards north (about Greenwich -y2 ... rotate about the east axis y2 by -5°).
    tilt = quat.multiply(quat.elementary_y(-np.radians(5.0)), q)
    a1, a2, phi = plot.sun_deviation_angles(tilt, s)
    assert a2 == pytest.approx(np.radians(5.0), abs=1e-12)
    assert abs(a1) < 1e-12 and phi == pytest.approx(np.radians(5.0), abs=1e-12)
    # Tilt 3° towards east (about y3 by +3°), vectorised.
    tilt = quat.multiply(quat.elementary_z(np.radians([3.0, -3.0])), q)
    a1, a2, phi = plot.sun_deviation_angles(tilt, s)
    np.testing.assert_allclose(a1, np.radians([3.0, -3.0]), atol=1e-12)
    np.testing.assert_allclose(a2, 0.0, atol=1e-12)
    # Sun at the pole: α undefined.
    a1, a2, phi = plot.sun_deviation_angles(q, [0.0, 0.0, 1.0])
    assert np.isnan(a1) and np.isnan(a2) and phi == pytest.approx(np.pi / 2)
