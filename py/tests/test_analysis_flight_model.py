"""``adcs.analysis.update_flight_model`` and ``replan_fourier``: seed A's adaptive loop (DIGEST A.13 with
A.12; Rust ``adcs_sim::analysis::flight_model``) on the shipped ``reorientation-3u-fourier`` scenario
given a wrong on-board model, and their argument errors. (The identification from a log is
``adcs.analysis.identify``; the whole loop with it is ``scripts/seed_a_identification.sh --loop``.)"""

from __future__ import annotations

import numpy as np
import pytest

import adcs
from adcs import analysis

SCENARIO = "reorientation-3u-fourier"
TRUTH_J = [0.005, 0.025, 0.025]
TRUTH_RD = [-0.01, 0.002, 0.003]


def wrong_model() -> dict:
    sc = adcs.scenario(SCENARIO)
    sc["spacecraft"]["truth_inertia_kgm2"] = TRUTH_J
    sc["spacecraft"]["inertia_kgm2"] = [0.005, 0.020, 0.017]
    sc["fsw"]["spin_axis"] = "y"
    sc["fsw"]["model_cop_offset_b_m"] = [-0.03, 0.0, 0.0]
    sc["fsw"]["knowledge"] = "perfect"
    return sc


def truth_estimate() -> np.ndarray:
    # b of the truth: P = J_y/J_x, J_z/J_x; K = c0 S_x r_d / J_x (c0 = 2.2, S_x = 0.01 m^2).
    b = np.zeros(11)
    b[6:8] = [TRUTH_J[1] / TRUTH_J[0], TRUTH_J[2] / TRUTH_J[0]]
    b[8:11] = 2.2 * 0.01 * np.array(TRUTH_RD) / TRUTH_J[0]
    return b


def test_identified_model_goes_into_the_flight_configuration_and_the_replan_flies_better() -> None:
    wrong = wrong_model()
    updated = analysis.update_flight_model(wrong, {"estimate": truth_estimate()})
    assert np.allclose(updated["spacecraft"]["inertia_kgm2"], TRUTH_J, rtol=1e-12)
    assert updated["spacecraft"]["truth_inertia_kgm2"] == TRUTH_J
    assert np.allclose(updated["fsw"]["model_cop_offset_b_m"], TRUTH_RD, rtol=1e-12)
    assert updated["fsw"]["spin_axis"] == "y"  # still a major axis (J_y = J_z): kept
    assert wrong["spacecraft"]["inertia_kgm2"] == [0.005, 0.020, 0.017]  # a new dict
    # Both re-plans meet (10b) in their own model (Newton tolerance 1e-3 deg).
    a = analysis.replan_fourier(wrong)
    b = analysis.replan_fourier(updated)
    assert a["phi_deg"] < 1e-3 and b["phi_deg"] < 1e-3, (a["phi_deg"], b["phi_deg"])
    assert a["coefficients_nm"].shape == (39,)
    # Flown with perfect knowledge: the wrong model's program ends 0.016 deg off (10b) at 330 s, the
    # identified model's 0.0014 deg (tests/tests/seed_a_identification_loop.rs has the same loop with
    # the identification from a log): asserted a factor 3 apart.
    x = adcs.simulate(a["scenario"], series=False).summary["reorientation_error_deg"]
    y = adcs.simulate(b["scenario"], series=False).summary["reorientation_error_deg"]
    assert y < x / 3.0, (x, y)


def test_bad_arguments_name_themselves() -> None:
    with pytest.raises(adcs.InputError, match="estimate has 3 values"):
        analysis.update_flight_model(SCENARIO, [1.0, 2.0, 3.0])
    with pytest.raises(adcs.InputError, match="inertia ratios"):
        analysis.update_flight_model(SCENARIO, np.zeros(11))
    with pytest.raises(adcs.InputError, match="max_iterations"):
        analysis.replan_fourier(SCENARIO, max_iterations=0)
    with pytest.raises(adcs.InputError, match="shipped scenario's name or a scenario dict"):
        analysis.replan_fourier("scenarios/reorientation-3u-fourier.toml")
