//! Tests of the parameter table (in a file of their own: the table's tests outgrow its module).

use super::*;
use crate::app::{self, FswInput, FswState};
use crate::control::bdot;
use crate::models::{igrf, sun, time::Epoch};
use nalgebra::{UnitQuaternion, Vector3};

#[test]
fn ids_are_positions_and_names_are_unique() {
    for (i, p) in INFO.iter().enumerate() {
        assert_eq!(usize::from(p.id), i, "{}", p.name);
        assert!(p.min <= p.default && p.default <= p.max, "{}", p.name);
        assert!(
            p.name.is_ascii() && p.name == p.name.to_lowercase(),
            "{}",
            p.name
        );
        assert_eq!(
            INFO.iter().filter(|q| q.name == p.name).count(),
            1,
            "{}",
            p.name
        );
    }
    assert_eq!(
        INFO[P::GyroMonitorFrozenS as usize].name,
        "gyro_monitor_frozen_s"
    );
    assert_eq!(COUNT, INFO.len());
}

/// The default B-dot gain is Avanzini and Giulietti's for the stated orbit and inertia (its `sin` is the
/// crate's fast one: 1e-6 relative).
#[test]
fn default_bdot_gain_is_avanzini_giulietti() {
    let k = bdot::avanzini_giulietti_gain(1.1e-3_f64, 1.0, 0.005).unwrap();
    let d = ParamTable::DEFAULT.get_p(P::BdotGainNms);
    assert!((d - k).abs() < 1e-6 * k, "{d} vs {k}");
}

/// Every parameter at its smallest and at its largest value, the others at their defaults, is accepted
/// by the table's range check; where the cycle then refuses the table, it is for a named reason, never
/// a panic. Both ends of every range being reachable is what makes the range a real one.
#[test]
fn every_range_end_is_checked_and_configures_or_names_the_part() {
    for p in INFO.iter() {
        for v in [p.min, p.max] {
            let mut t = ParamTable::DEFAULT;
            t.set(p.id, v).unwrap();
            match t.fsw_config::<f32>() {
                Ok(_) => {}
                Err(TableError::Config { .. }) => {}
                Err(e) => panic!("{} = {v}: {e}", p.name),
            }
        }
    }
}

#[test]
fn out_of_range_values_are_refused_with_id_value_and_range() {
    let mut t = ParamTable::DEFAULT;
    let id = P::MekfGateNis as u16;
    let r = t.set(id, 2e6).unwrap_err();
    assert_eq!(
        r,
        Refusal {
            id,
            value: 2e6,
            min: 1e-3,
            max: 1e6,
            reason: RefusalReason::OutOfRange
        }
    );
    assert_eq!(
        r.to_string(),
        "parameter 30 `mekf_gate_nis` = 2000000 is not in [0.001, 1000000]"
    );
    assert_eq!(t, ParamTable::DEFAULT);
    assert_eq!(
        t.set(id, f64::NAN).unwrap_err().reason,
        RefusalReason::NonFinite
    );
    assert_eq!(
        t.set(P::IgrfDegree as u16, 8.5).unwrap_err().reason,
        RefusalReason::NotWhole
    );
    assert_eq!(
        t.set(P::ReplanEnabled as u16, 2.0).unwrap_err().reason,
        RefusalReason::OutOfRange
    );
    assert_eq!(
        t.set(COUNT as u16, 0.0).unwrap_err().reason,
        RefusalReason::UnknownId
    );
    assert!(t.set(P::IgrfDegree as u16, 8.0).is_ok());
    assert_eq!(t.get_p(P::IgrfDegree), 8.0);
    assert_eq!(t.get(COUNT as u16), None);
}

/// A patch that the whole cycle refuses leaves the table unchanged; one it accepts returns the new
/// configuration.
#[test]
fn patch_is_all_or_nothing() {
    let mut t = ParamTable::DEFAULT;
    // max_cov_trace must exceed 3 (p0_att² + p0_bias²) = 0.7503.
    let e = t.patch::<f64>(P::MekfMaxCovTrace as u16, 0.5).unwrap_err();
    assert!(
        matches!(
            e,
            TableError::Config {
                part: P::MekfArwRadSqrtS,
                source: crate::ConfigError::Inconsistent(_)
            }
        ),
        "{e:?}"
    );
    assert_eq!(t, ParamTable::DEFAULT);
    let cfg = t.patch::<f64>(P::IgrfPeriodS as u16, 2.0).unwrap();
    assert_eq!(cfg.params().igrf_period_steps, 20);
    assert_eq!(t.get_p(P::IgrfPeriodS), 2.0);
}

/// One cycle period: every law's own period is the table's, at 5 Hz as at 10 Hz.
#[test]
fn one_cycle_period_for_every_law() {
    let mut t = ParamTable::DEFAULT;
    t.set(P::CycleDtS as u16, 0.2).unwrap();
    t.set(P::ReplanEnabled as u16, 1.0).unwrap();
    let cfg = t.fsw_config::<f64>().unwrap();
    let p = cfg.params();
    assert_eq!(p.dt_s, 0.2);
    assert_eq!(p.mekf.params().dt_s, 0.2);
    assert_eq!(p.bdot.dt_s(), 0.2);
    assert_eq!(p.tracking.dt_s(), 0.2);
    assert_eq!(p.replan.unwrap().params().dt_s, 0.2);
    assert_eq!(p.gyro_monitor.unwrap().dt_s(), 0.2);
    // 1 s of IGRF period is 5 cycles at 5 Hz.
    assert_eq!(p.igrf_period_steps, 5);
}

/// Seconds become cycles rounded up, a whole number of cycles up to rounding staying that number:
/// 5 s at 10 Hz is 50 cycles (5/0.1 is 49.999… in binary), 0.25 s is 3, and the IGRF period at least 1.
#[test]
fn seconds_round_up_to_whole_cycles() {
    assert_eq!(super::build::cycles(5.0, 0.1, 1), 50);
    assert_eq!(super::build::cycles(0.25, 0.1, 1), 3);
    assert_eq!(super::build::cycles(3.0 * (1.0 / 3.0), 1.0 / 3.0, 1), 3);
    assert_eq!(super::build::cycles(0.001, 0.1, 2), 2);
    assert_eq!(super::build::cycles(1e4, 1e-3, 1), 10_000);
    let mut t = ParamTable::DEFAULT;
    t.set(P::IgrfPeriodS as u16, 0.01).unwrap();
    assert_eq!(t.fsw_params::<f32>().unwrap().igrf_period_steps, 1);
}

#[test]
fn image_round_trips_and_refuses_damage_with_its_reason() {
    let mut t = ParamTable::DEFAULT;
    t.set(P::DetumbleCalmS as u16, 90.0).unwrap();
    let bytes = t.to_bytes();
    assert_eq!(bytes.len(), IMAGE_LEN);
    assert_eq!(&bytes[..4], b"ADPT");
    assert_eq!(ParamTable::from_bytes(&bytes), Ok(t));
    // The CRC covers every byte before it.
    let stored = u32::from_le_bytes(bytes[IMAGE_LEN - 4..].try_into().unwrap());
    assert_eq!(stored, crc32(&bytes[..IMAGE_LEN - 4]));
    for at in [0, 5, 8, 100, IMAGE_LEN - 5, IMAGE_LEN - 1] {
        let mut b = bytes;
        b[at] ^= 0x10;
        assert!(ParamTable::from_bytes(&b).is_err(), "byte {at}");
    }
    let mut b = bytes;
    b[200] ^= 1;
    assert!(matches!(
        ParamTable::from_bytes(&b),
        Err(ImageError::Crc { .. })
    ));
    assert_eq!(
        ParamTable::from_bytes(&bytes[..IMAGE_LEN - 1]),
        Err(ImageError::Length { got: IMAGE_LEN - 1 })
    );
    // Another version, with a CRC that matches: refused for its version.
    let mut b = bytes;
    b[4..6].copy_from_slice(&(IMAGE_VERSION + 1).to_le_bytes());
    let crc = crc32(&b[..IMAGE_LEN - 4]);
    b[IMAGE_LEN - 4..].copy_from_slice(&crc.to_le_bytes());
    assert_eq!(
        ParamTable::from_bytes(&b),
        Err(ImageError::Version {
            found: IMAGE_VERSION + 1
        })
    );
    // A value out of range with a matching CRC (written by a faulty ground tool): refused by name.
    let mut b = bytes;
    let at = 8 + 8 * P::IgrfDegree as usize;
    b[at..at + 8].copy_from_slice(&20.0_f64.to_le_bytes());
    let crc = crc32(&b[..IMAGE_LEN - 4]);
    b[IMAGE_LEN - 4..].copy_from_slice(&crc.to_le_bytes());
    let e = ParamTable::from_bytes(&b).unwrap_err();
    assert!(
        matches!(e, ImageError::Param(r) if r.id == P::IgrfDegree as u16 && r.value == 20.0),
        "{e}"
    );
}

fn epoch() -> Epoch {
    Epoch::from_seconds_since_j2000_utc(7.5e8).unwrap()
}

/// Runs 60 cycles of the default table at rest under a fixed field and Sun, the sensors mounted with
/// `q_bs` (sensor to body: they read `q_bs⁻¹ v_b`) and the table's alignments set to `table_q_bs`;
/// returns the last estimate.
fn estimate_with(
    q_bs: UnitQuaternion<f64>,
    table_q_bs: Option<UnitQuaternion<f64>>,
) -> app::Knowledge<f64> {
    let mut t = ParamTable::DEFAULT;
    if let Some(q) = table_q_bs {
        for w in [P::MagAlignQbsW, P::GyroAlignQbsW, P::SunAlignQbsW] {
            for (k, c) in (0..).zip([q.w, q.i, q.j, q.k]) {
                t.set(w as u16 + k, c).unwrap();
            }
        }
    }
    let cfg = t.fsw_config::<f64>().unwrap();
    let q_sb = q_bs.inverse();
    let mut st = FswState::default();
    let r_i = Vector3::new(6.8e6, 0.0, 0.0);
    let b_i = igrf::field_eci(epoch(), &r_i, 10).0;
    let s_i = sun::sun_j2000::<f64>(epoch()).u;
    let q_ib = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    let mut out = None;
    for k in 0..60 {
        let s = if k % 2 == 0 { 1.0 } else { -1.0 };
        let b_b = q_ib.inverse() * b_i + Vector3::repeat(1e-9 * s);
        let w_b = Vector3::new(1e-3, -2e-3, 5e-4) + Vector3::repeat(1e-6 * s);
        let input = FswInput {
            mag_b_t: Some(q_sb * b_b),
            gyro_b_rad_s: Some(q_sb * w_b),
            sun_b: Some(q_sb * (q_ib.inverse() * s_i)),
            r_i_m: Some(r_i),
            v_i_m_s: Some(Vector3::new(0.0, 7.6e3, 0.0)),
            ..FswInput::empty(epoch())
        };
        out = Some(app::step(&cfg, &mut st, &input));
    }
    out.unwrap().knowledge
}

/// Sensors mounted rotated by 40° about a skew axis, with the matching alignment parameters, give the
/// estimate of body-aligned sensors (to the rounding of one rotation per sample: 1e-9 rad and
/// 1e-12 rad/s, far below the 1e-6 rad/s and 1 nT of sample "noise"); without the alignment the
/// estimate is off by about the mounting angle.
#[test]
fn rotated_sensors_with_their_alignment_give_the_same_estimate() {
    let q_bs = UnitQuaternion::from_scaled_axis(Vector3::new(1.0, -2.0, 0.5).normalize() * 0.7);
    let aligned = estimate_with(UnitQuaternion::identity(), None);
    let rotated = estimate_with(q_bs, Some(q_bs));
    assert!(aligned.attitude_valid && rotated.attitude_valid);
    let d = aligned.q_ib.angle_to(&rotated.q_ib);
    assert!(d < 1e-9, "{d} rad");
    assert!((aligned.omega_ib_b - rotated.omega_ib_b).norm() < 1e-12);
    let unaligned = estimate_with(q_bs, None);
    let off = aligned.q_ib.angle_to(&unaligned.q_ib);
    assert!((off - 0.7).abs() < 0.05, "{off} rad");
}

/// Scale factors 1 (the default) leave the command untouched; with every rod making twice its command
/// and an unsaturated B-dot (a 2.5e-3 rad/s tumble: about 1e-3 A·m² against 0.2), the law's dipole is
/// the same and each rod is commanded half of it. With 0.8 on x and a saturating tumble, the command
/// is commanded at the 0.2 A·m² rod limit, not beyond it.
#[test]
fn rod_scale_divides_the_command_and_keeps_the_limit() {
    let run = |scale: f64, w: Vector3<f64>| {
        let mut t = ParamTable::DEFAULT;
        for p in [P::RodScaleX, P::RodScaleY, P::RodScaleZ] {
            t.set(p as u16, scale).unwrap();
        }
        let cfg = t.fsw_config::<f64>().unwrap();
        let mut st = FswState::default();
        let r_i = Vector3::new(6.8e6, 0.0, 0.0);
        let b_i = igrf::field_eci(epoch(), &r_i, 10).0;
        let mut out = None;
        let mut q = UnitQuaternion::identity();
        for k in 0..20 {
            q *= crate::math::propagate::exp_rotation(&(w * 0.1));
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            let input = FswInput {
                mag_b_t: Some(q.inverse() * b_i + Vector3::repeat(1e-9 * s)),
                gyro_b_rad_s: Some(w + Vector3::repeat(1e-6 * s)),
                r_i_m: Some(r_i),
                v_i_m_s: Some(Vector3::new(0.0, 7.6e3, 0.0)),
                ..FswInput::empty(epoch())
            };
            out = Some(app::step(&cfg, &mut st, &input));
        }
        out.unwrap().dipole_b_am2
    };
    let slow = Vector3::new(1e-3, -2e-3, 1.5e-3);
    let nominal = run(1.0, slow);
    let strong = run(2.0, slow);
    assert!(nominal.norm() > 1e-5 && nominal.amax() < 0.1, "{nominal:?}");
    assert!(
        (strong - nominal / 2.0).norm() <= 1e-12 * nominal.norm(),
        "{strong:?}"
    );
    // A 2 rad/s tumble saturates B-dot (about 1.5 A·m² asked): the largest component is at the 0.2
    // A·m² limit, and with rods making 0.8 of their command the law stops at the 0.16 they make, which
    // is commanded as 0.2 again, never more.
    let fast = Vector3::new(1.5, -1.0, 1.2);
    let full = run(1.0, fast);
    assert!((full.amax() - 0.2).abs() < 1e-12, "{full:?}");
    let weak = run(0.8, fast);
    assert!((weak.amax() - 0.2).abs() < 1e-12, "{weak:?}");
}

/// The "Parameters" section of `crates/adcs-core/README.md`, from [`INFO`].
fn parameters_markdown() -> String {
    let mut s = String::from(
        "| id | name | unit | kind | range | default | meaning |\n|--:|---|---|---|---|--:|---|\n",
    );
    for p in INFO.iter() {
        let kind = match p.kind {
            Kind::Real => "real",
            Kind::Count => "count",
            Kind::Flag => "flag",
            Kind::Choice => "choice",
        };
        s.push_str(&format!(
            "| {} | `{}` | {} | {} | [{}, {}] | {} | {} |\n",
            p.id,
            p.name,
            p.unit,
            kind,
            fmt_g(p.min),
            fmt_g(p.max),
            fmt_g(p.default),
            p.doc
        ));
    }
    s
}

/// Shortest decimal that reads back as `x`.
fn fmt_g(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The README's parameter list is the table's (regenerate with `ADCS_WRITE_PARAMS_DOC=1 cargo test -p
/// adcs-core --lib params::tests::readme`).
#[test]
fn readme_parameters_section_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let (open, close) = (
        "<!-- generated: parameters -->\n",
        "<!-- /generated: parameters -->",
    );
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let want = parameters_markdown();
    let current = text.find(open).and_then(|a| {
        text[a + open.len()..]
            .find(close)
            .map(|b| (a + open.len(), a + open.len() + b))
    });
    if std::env::var_os("ADCS_WRITE_PARAMS_DOC").is_some() {
        let (a, b) = current.expect("README.md has the generated-parameters markers");
        std::fs::write(path, format!("{}{want}{}", &text[..a], &text[b..])).unwrap();
        return;
    }
    let (a, b) = current.expect("README.md has the generated-parameters markers");
    assert!(
        text[a..b] == want,
        "crates/adcs-core/README.md's parameter list is stale: ADCS_WRITE_PARAMS_DOC=1 cargo test -p adcs-core --lib params::tests::readme"
    );
}
