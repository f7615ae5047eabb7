//! Seed A example quaternions (DIGEST Part E item 5): (10a) reproduced exactly in the X–Y′–X″ convention,
//! (10b) only through its α = 179° reading.

use adcs_core::math::angles_seed_a::SeedAAngles;
use adcs_core::math::quat;
use adcs_validation::deg;

#[test]
fn example_10a_reproduced() {
    let q = SeedAAngles {
        psi: deg(30.0),
        alpha_n: deg(60.0),
        phi: deg(70.0),
    }
    .to_quat();
    // Printed to 3 decimals: tolerance half a unit of the last digit.
    let printed = [0.557, 0.663, 0.470, -0.171];
    for (g, w) in quat::to_wxyz(&q).iter().zip(printed) {
        assert!((g - w).abs() < 5e-4, "{g} vs {w}");
    }
}

#[test]
fn manoeuvre_10a_to_10b_is_120_degrees() {
    // DIGEST A.11: 119.2° between the printed quaternions, 120.0° when (10b) is rebuilt from its angles.
    let qa = quat::from_wxyz(0.557_f64, 0.663, 0.470, -0.171).unwrap();
    let qb = quat::from_wxyz(0.008, 0.003, 0.927, -0.375).unwrap();
    assert!((quat::phi(&qa, &qb).to_degrees() - 119.2).abs() < 0.1);
    let qa = SeedAAngles {
        psi: deg(30.0),
        alpha_n: deg(60.0),
        phi: deg(70.0),
    }
    .to_quat();
    let qb = SeedAAngles {
        psi: 0.0,
        alpha_n: deg(180.0),
        phi: deg(45.0),
    }
    .to_quat();
    assert!((quat::phi(&qa, &qb).to_degrees() - 120.0).abs() < 0.1);
}
