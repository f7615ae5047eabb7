//! Seed A resonances (DIGEST A.8): the resonance relations `λ = k_res ω̃` of Table 5 with the asymmetries
//! that cause them, the relations active for a given set of asymmetries and satellite class, and the
//! critical longitudinal spin rate (A-u10).
//!
//! `ω̃` is the angle-of-attack oscillation frequency and `λ` the mean proper-rotation rate. Table 5's
//! parenthesised causes apply to the 6U class only (three different dimensions); the 6U shape-only list
//! is read with the DIGEST's fix `3/5 → 3/4` (Part D item 21). Counting conventions (DIGEST A.8, claim 12):
//! direct precession admits every relation of the table, `±k` counted as two; reverse precession admits the
//! right-hand column only.
//!
//! (A-u10): `ω_x,cr = d √(ω_a² / (1 − J_x/J_n + ¼(1 − d²)(J_x/J_n)²))`, `d = 2k_res + 1` (direct) or
//! `2k_res − 1` (reverse), `ω_a = √(c₀ S_x q Δx m_nk / J_n)`, `m_nk = 4/(3π) + 24/π²`. It is the spin at
//! which the linear symmetric top with restoring stiffness `J_n ω_a²` meets `λ = k_res ω̃`: with
//! `j = J_x/J_n`, the free precession rates are `ν± = (j p ± ω̃)/2`, `ω̃ = √(j²p² + 4ω_a²)`, and
//! `λ = p − ν∓ = k ω̃` squares to (A-u10). For `d = 1` it is the classical roll resonance
//! `p = ω_a / √(1 − J_x/J_n)`. A negative radicand means the relation has no critical spin (`None`).

use adcs_core::ConfigError;

/// `m_nk = 4/(3π) + 24/π²` of (A-u10) (DIGEST: 2.856122).
///
/// ```
/// assert!((adcs_sim::analysis::resonance::M_NK - 2.856122).abs() < 1e-6);
/// ```
pub const M_NK: f64 =
    4.0 / (3.0 * core::f64::consts::PI) + 24.0 / (core::f64::consts::PI * core::f64::consts::PI);

/// An asymmetry that causes resonances (Table 5's "caused by" column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Cause {
    /// The parallelepiped shape alone ("форма").
    Shape,
    /// Product of inertia `J_xy`.
    Jxy,
    /// Product of inertia `J_xz`.
    Jxz,
    /// Product of inertia `J_yz`.
    Jyz,
    /// Transverse inertia difference `Δ_i = (J_z − J_y)/J_n`.
    DeltaI,
    /// Lateral centre-of-mass offset `y_d`.
    Yd,
    /// Lateral centre-of-mass offset `z_d`.
    Zd,
}

impl Cause {
    /// Every cause, in Table 5's order.
    pub const ALL: [Cause; 7] = [
        Cause::Shape,
        Cause::Jxy,
        Cause::Jxz,
        Cause::Jyz,
        Cause::DeltaI,
        Cause::Yd,
        Cause::Zd,
    ];

    /// Name as used by the Python API (`"shape"`, `"jxy"`, `"jxz"`, `"jyz"`, `"delta_i"`, `"yd"`, `"zd"`).
    pub fn name(self) -> &'static str {
        match self {
            Cause::Shape => "shape",
            Cause::Jxy => "jxy",
            Cause::Jxz => "jxz",
            Cause::Jyz => "jyz",
            Cause::DeltaI => "delta_i",
            Cause::Yd => "yd",
            Cause::Zd => "zd",
        }
    }

    /// Parse a [`Cause::name`].
    ///
    /// # Errors
    /// An unknown name, with the list of allowed names.
    pub fn parse(s: &str) -> Result<Self, String> {
        Cause::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                format!("unknown asymmetry {s:?}; allowed: shape, jxy, jxz, jyz, delta_i, yd, zd")
            })
    }
}

/// Satellite class of Table 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SatClass {
    /// Square cross-section (CubeSat 1U–3U, 12U): Table 5 without its parenthesised causes.
    Square,
    /// Three different dimensions (CubeSat 6U): Table 5 with its parenthesised causes.
    ThreeDifferent,
}

/// Precession type (Platus): direct when the momentum's projection on the velocity exceeds that on the
/// longitudinal axis, reverse otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precession {
    /// Direct precession, `d = 2k_res + 1`.
    Direct,
    /// Reverse precession, `d = 2k_res − 1`.
    Reverse,
}

/// One row entry of Table 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relation {
    /// `|k_res|` in `λ = k_res ω̃`.
    pub k_abs: f64,
    /// `±k` (two relations for direct precession) or `+k` only.
    pub plus_minus: bool,
    /// Right-hand column: admitted by direct and reverse precession; left-hand: direct only.
    pub reverse_too: bool,
    /// Causes for every class.
    pub causes: &'static [Cause],
    /// Additional causes for the 6U class only (Table 5's parentheses).
    pub causes_6u: &'static [Cause],
}

impl Relation {
    /// The causes for a class.
    pub fn causes_for(&self, class: SatClass) -> Vec<Cause> {
        let mut c = self.causes.to_vec();
        if class == SatClass::ThreeDifferent {
            c.extend_from_slice(self.causes_6u);
        }
        c
    }

    /// Whether any of `present` causes this relation for `class`.
    pub fn is_active(&self, present: &[Cause], class: SatClass) -> bool {
        self.causes_for(class).iter().any(|c| present.contains(c))
    }
}

use Cause::{DeltaI, Jxy, Jxz, Jyz, Shape, Yd, Zd};

/// Table 5 (DIGEST A.8), left column then right column.
pub const TABLE_5: [Relation; 14] = [
    Relation {
        k_abs: 0.0,
        plus_minus: false,
        reverse_too: false,
        causes: &[Shape, Jxy, Jxz, Jyz, DeltaI, Yd, Zd],
        causes_6u: &[],
    },
    Relation {
        k_abs: 1.0 / 6.0,
        plus_minus: true,
        reverse_too: false,
        causes: &[Jyz, DeltaI],
        causes_6u: &[],
    },
    Relation {
        k_abs: 1.0 / 5.0,
        plus_minus: true,
        reverse_too: false,
        causes: &[Yd, Zd],
        causes_6u: &[],
    },
    Relation {
        k_abs: 1.0 / 4.0,
        plus_minus: true,
        reverse_too: false,
        causes: &[Shape],
        causes_6u: &[Jyz, DeltaI],
    },
    Relation {
        k_abs: 1.0 / 3.0,
        plus_minus: true,
        reverse_too: false,
        causes: &[Jyz, DeltaI, Yd, Zd],
        causes_6u: &[],
    },
    Relation {
        k_abs: 2.0 / 5.0,
        plus_minus: true,
        reverse_too: false,
        causes: &[Yd, Zd],
        causes_6u: &[],
    },
    Relation {
        k_abs: 0.5,
        plus_minus: false,
        reverse_too: false,
        causes: &[Shape, Jyz, DeltaI],
        causes_6u: &[],
    },
    Relation {
        k_abs: 3.0 / 5.0,
        plus_minus: false,
        reverse_too: true,
        causes: &[Yd, Zd],
        causes_6u: &[],
    },
    Relation {
        k_abs: 2.0 / 3.0,
        plus_minus: false,
        reverse_too: true,
        causes: &[Yd, Zd],
        causes_6u: &[],
    },
    Relation {
        k_abs: 3.0 / 4.0,
        plus_minus: false,
        reverse_too: true,
        causes: &[Shape],
        causes_6u: &[Jyz, DeltaI],
    },
    Relation {
        k_abs: 1.0,
        plus_minus: false,
        reverse_too: true,
        causes: &[Jxy, Jxz, Jyz, DeltaI, Yd, Zd],
        causes_6u: &[Shape],
    },
    Relation {
        k_abs: 1.5,
        plus_minus: false,
        reverse_too: true,
        causes: &[Jyz, DeltaI],
        causes_6u: &[Shape],
    },
    Relation {
        k_abs: 2.0,
        plus_minus: false,
        reverse_too: true,
        causes: &[Jxy, Jxz, Yd, Zd],
        causes_6u: &[Jyz, DeltaI],
    },
    Relation {
        k_abs: 3.0,
        plus_minus: false,
        reverse_too: true,
        causes: &[Jxy, Jxz, Yd, Zd],
        causes_6u: &[Jyz, DeltaI],
    },
];

/// One active resonance relation: signed `k_res`, its precession type and causes.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveRelation {
    /// Signed `k_res`.
    pub k_res: f64,
    /// Precession type this entry is counted under.
    pub precession: Precession,
    /// The causes for the class (all of them, not only the present ones).
    pub causes: Vec<Cause>,
}

/// The relations active for the asymmetries `present` and `class`, for both precession types: direct
/// entries first (`±k` as two), then reverse.
///
/// ```
/// use adcs_sim::analysis::resonance::{active_relations, Cause, Precession, SatClass};
/// let all = active_relations(&Cause::ALL, SatClass::Square);
/// let direct = all.iter().filter(|r| r.precession == Precession::Direct).count();
/// assert_eq!((direct, all.len() - direct), (19, 7)); // DIGEST A.8
/// ```
pub fn active_relations(present: &[Cause], class: SatClass) -> Vec<ActiveRelation> {
    let mut out = Vec::new();
    for r in TABLE_5.iter().filter(|r| r.is_active(present, class)) {
        let signs: &[f64] = if r.plus_minus { &[1.0, -1.0] } else { &[1.0] };
        for s in signs {
            out.push(ActiveRelation {
                k_res: s * r.k_abs,
                precession: Precession::Direct,
                causes: r.causes_for(class),
            });
        }
    }
    for r in TABLE_5
        .iter()
        .filter(|r| r.reverse_too && r.is_active(present, class))
    {
        out.push(ActiveRelation {
            k_res: r.k_abs,
            precession: Precession::Reverse,
            causes: r.causes_for(class),
        });
    }
    out
}

/// `d` of (A-u10): `2k_res + 1` (direct) or `2k_res − 1` (reverse).
pub fn d_factor(k_res: f64, precession: Precession) -> f64 {
    match precession {
        Precession::Direct => 2.0 * k_res + 1.0,
        Precession::Reverse => 2.0 * k_res - 1.0,
    }
}

/// `ω_a = √(c₀ S_x q Δx m_nk / J_n)` (rad/s) of (A-u10), i.e. `√(−m₁(H) Δx m_nk)` with
/// `m₁ = −c₀ S_x q / J_n`. `dx_m` is the statically stable offset (centre of pressure behind the centre of
/// mass), `> 0`.
///
/// # Errors
/// A non-positive or non-finite argument, named.
///
/// ```
/// use adcs_sim::analysis::resonance::omega_a_rad_s;
/// // c0 S q Δx m / J = 2.2 · 0.01 · 1e-3 · 0.02 · 1 / 0.025 = 1.76e-5.
/// let w = omega_a_rad_s(2.2, 0.01, 1e-3, 0.02, 0.025, 1.0).unwrap();
/// assert!((w - 1.76e-5_f64.sqrt()).abs() < 1e-15);
/// ```
pub fn omega_a_rad_s(
    c0: f64,
    s_x_m2: f64,
    q_pa: f64,
    dx_m: f64,
    j_n_kgm2: f64,
    m_nk: f64,
) -> Result<f64, ConfigError> {
    use adcs_core::error::check;
    check::positive(c0, "c0")?;
    check::positive(s_x_m2, "s_x_m2")?;
    check::positive(q_pa, "q_pa")?;
    check::positive(dx_m, "dx_m")?;
    check::positive(j_n_kgm2, "j_n_kgm2")?;
    check::positive(m_nk, "m_nk")?;
    Ok((c0 * s_x_m2 * q_pa * dx_m * m_nk / j_n_kgm2).sqrt())
}

/// Critical longitudinal spin (A-u10) for `k_res`, a precession type, `J_x/J_n` and `ω_a`; `None` when
/// `d ≤ 0` or the radicand is not positive (no critical spin for this relation).
///
/// # Errors
/// Non-finite `k_res`, `jx_over_jn` outside `(0, 2]`, or `ω_a` not positive.
///
/// ```
/// use adcs_sim::analysis::resonance::{critical_spin_rad_s, Precession};
/// // d = 1 (k = 1, reverse): the classical roll resonance ω_a / √(1 − J_x/J_n).
/// let p = critical_spin_rad_s(1.0, Precession::Reverse, 0.2, 0.01).unwrap().unwrap();
/// assert!((p - 0.01 / 0.8_f64.sqrt()).abs() < 1e-15);
/// // J_x/J_n = 1.9, d = 3: 1 − 1.9 + ¼(1 − 9)(3.61) < 0: no critical spin.
/// assert!(critical_spin_rad_s(1.0, Precession::Direct, 1.9, 0.01).unwrap().is_none());
/// ```
pub fn critical_spin_rad_s(
    k_res: f64,
    precession: Precession,
    jx_over_jn: f64,
    omega_a: f64,
) -> Result<Option<f64>, ConfigError> {
    use adcs_core::error::check;
    check::finite(k_res, "k_res")?;
    if !(jx_over_jn > 0.0 && jx_over_jn <= 2.0) {
        return Err(ConfigError::OutOfRange {
            field: "jx_over_jn",
            allowed: "(0, 2]",
        });
    }
    check::positive(omega_a, "omega_a")?;
    let d = d_factor(k_res, precession);
    if d <= 0.0 {
        return Ok(None);
    }
    let j = jx_over_jn;
    let den = 1.0 - j + 0.25 * (1.0 - d * d) * j * j;
    if den <= 0.0 {
        return Ok(None);
    }
    Ok(Some(d * omega_a / den.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts(present: &[Cause], class: SatClass) -> (usize, usize) {
        let a = active_relations(present, class);
        let d = a
            .iter()
            .filter(|r| r.precession == Precession::Direct)
            .count();
        (d, a.len() - d)
    }

    #[test]
    fn claim_12_counts() {
        // DIGEST A.8 / Part E 12: 19 / 7 with every asymmetry; shape only 7 / 3 (6U) and 5 / 1 (1U–3U).
        assert_eq!(counts(&Cause::ALL, SatClass::Square), (19, 7));
        assert_eq!(counts(&Cause::ALL, SatClass::ThreeDifferent), (19, 7));
        assert_eq!(counts(&[Cause::Shape], SatClass::ThreeDifferent), (7, 3));
        assert_eq!(counts(&[Cause::Shape], SatClass::Square), (5, 1));
        assert_eq!(counts(&[], SatClass::Square), (0, 0));
    }

    #[test]
    fn shape_only_lists_are_the_papers() {
        let ks = |class| {
            let mut v: Vec<f64> = active_relations(&[Cause::Shape], class)
                .into_iter()
                .filter(|r| r.precession == Precession::Direct)
                .map(|r| r.k_res)
                .collect();
            v.sort_by(f64::total_cmp);
            v
        };
        assert_eq!(ks(SatClass::Square), vec![-0.25, 0.0, 0.25, 0.5, 0.75]);
        assert_eq!(
            ks(SatClass::ThreeDifferent),
            vec![-0.25, 0.0, 0.25, 0.5, 0.75, 1.0, 1.5]
        );
    }

    #[test]
    fn critical_spin_meets_the_resonance_condition() {
        // λ = p − ν∓ with ν± = (j p ± ω̃)/2, ω̃ = √(j²p² + 4ω_a²) must equal k ω̃ at p = ω_x,cr.
        for &(k, prec) in &[
            (0.25, Precession::Direct),
            (-0.2, Precession::Direct),
            (0.75, Precession::Reverse),
            (2.0, Precession::Reverse),
        ] {
            let (j, wa) = (0.2, 0.013);
            let p = critical_spin_rad_s(k, prec, j, wa).unwrap().unwrap();
            let wt = (j * j * p * p + 4.0 * wa * wa).sqrt();
            let lambda = match prec {
                Precession::Direct => p - (j * p + wt) / 2.0,
                Precession::Reverse => p - (j * p - wt) / 2.0,
            };
            assert!((lambda - k * wt).abs() < 1e-12 * wt, "k = {k}");
        }
    }

    #[test]
    fn bad_inputs_are_named() {
        assert!(matches!(
            critical_spin_rad_s(1.0, Precession::Direct, 0.0, 1.0),
            Err(ConfigError::OutOfRange {
                field: "jx_over_jn",
                ..
            })
        ));
        assert!(omega_a_rad_s(2.2, 0.01, 1e-3, -0.01, 0.025, M_NK).is_err());
        assert!(Cause::parse("jzz").unwrap_err().contains("delta_i"));
    }
}
