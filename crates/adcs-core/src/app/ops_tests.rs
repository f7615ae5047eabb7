//! Tests of the operations interfaces through the whole cycle: each telecommand's effect on the next
//! cycles, telemetry of a real cycle, and a warm restart from a checkpoint resuming bit for bit.

use super::checkpoint::{self, CHECKPOINT_LEN, RestoreStatus};
use super::telecommand::{AckCode, Sensor, TC_MAX_FRAME, TcInput, Telecommand};
use super::telemetry::{TM_LEN, TmRecord};
use super::*;
use crate::models::igrf;

fn epoch() -> Epoch {
    Epoch::from_seconds_since_j2000_utc(7.5e8).unwrap()
}

/// A tumble at `w` (rad/s) seen by a magnetometer in the model's field (±1 nT alternating so that no
/// sample repeats); the gyro reads `w` until cycle `gyro_dies_at`, then noise only.
struct Tumble {
    w: Vector3<f64>,
    b_i: Vector3<f64>,
    q: UnitQuaternion<f64>,
    gyro_dies_at: u32,
    k: u32,
}

impl Tumble {
    fn new(w: Vector3<f64>, gyro_dies_at: u32) -> Self {
        let r = Vector3::new(6.8e6, 0.0, 0.0);
        Self {
            w,
            b_i: igrf::field_eci(epoch(), &r, 10).0,
            q: UnitQuaternion::identity(),
            gyro_dies_at,
            k: 0,
        }
    }

    fn next(&mut self) -> FswInput<f64> {
        self.q *= crate::math::propagate::exp_rotation(&(self.w * 0.1));
        let s = if self.k.is_multiple_of(2) { 1.0 } else { -1.0 };
        let gyro = if self.k < self.gyro_dies_at {
            self.w
        } else {
            Vector3::zeros()
        } + Vector3::repeat(1e-5 * s);
        self.k += 1;
        FswInput {
            mag_b_t: Some(self.q.inverse() * self.b_i + Vector3::repeat(1e-9 * s)),
            gyro_b_rad_s: Some(gyro),
            r_i_m: Some(Vector3::new(6.8e6, 0.0, 0.0)),
            v_i_m_s: Some(Vector3::new(0.0, 7.6e3, 0.0)),
            ..FswInput::empty(epoch())
        }
    }
}

fn cfg() -> FswConfig<f64> {
    FswConfig::new(example_params::<f64>().unwrap()).unwrap()
}

fn with(tc: Telecommand, inp: FswInput<f64>) -> FswInput<f64> {
    FswInput {
        telecommand: TcInput::Command(tc),
        ..inp
    }
}

/// With no telecommand, and with commands that change nothing (enable an enabled sensor, allow an
/// allowed mode), the cycle's outputs are bit-identical to a run without them; only the
/// acknowledgement counts them.
#[test]
fn no_command_and_no_op_commands_change_nothing() {
    let cfg = cfg();
    let (mut a, mut b) = (FswState::default(), FswState::default());
    let (mut ta, mut tb) = (
        Tumble::new(Vector3::new(0.05, 0.02, -0.03), 10_000),
        Tumble::new(Vector3::new(0.05, 0.02, -0.03), 10_000),
    );
    for k in 0..300 {
        let ia = ta.next();
        let mut ib = tb.next();
        if k % 7 == 0 {
            ib.telecommand = TcInput::Command(Telecommand::EnableSensor {
                sensor: Sensor::SunSensor,
                enabled: true,
            });
        } else if k % 7 == 3 {
            ib.telecommand = TcInput::Command(Telecommand::InhibitMode {
                mode: Mode::TargetTracking,
                inhibit: false,
            });
        }
        let (oa, ob) = (step(&cfg, &mut a, &ia), step(&cfg, &mut b, &ib));
        assert_eq!(oa.dipole_b_am2, ob.dipole_b_am2, "cycle {k}");
        assert_eq!(oa.mode, ob.mode);
        assert_eq!(oa.knowledge, ob.knowledge);
    }
    assert_eq!((a.ground.ack.accepted, b.ground.ack.accepted), (0, 86));
}

/// A forced SAFE takes effect in the cycle it arrives (mode SAFE, reason Commanded, acknowledged);
/// an inhibited mode cannot be forced.
#[test]
fn forced_safe_and_inhibited_force() {
    let cfg = cfg();
    let mut st = FswState::default();
    let mut t = Tumble::new(Vector3::new(0.2, 0.1, -0.1), 10_000);
    for _ in 0..20 {
        step(&cfg, &mut st, &t.next());
    }
    let out = step(
        &cfg,
        &mut st,
        &with(Telecommand::ForceMode(Mode::Safe), t.next()),
    );
    assert_eq!(
        (out.mode.mode, out.mode.reason),
        (Mode::Safe, crate::modes::Reason::Commanded)
    );
    assert_eq!(
        (st.ground.ack.id, st.ground.ack.code),
        (0x01, AckCode::Accepted)
    );
    for _ in 0..50 {
        assert_eq!(step(&cfg, &mut st, &t.next()).mode.mode, Mode::Safe);
    }
    let inhibit = Telecommand::InhibitMode {
        mode: Mode::Detumble,
        inhibit: true,
    };
    step(&cfg, &mut st, &with(inhibit, t.next()));
    assert_eq!(st.ground.ack.code, AckCode::Accepted);
    let out = step(
        &cfg,
        &mut st,
        &with(Telecommand::ForceMode(Mode::Detumble), t.next()),
    );
    assert_eq!(out.mode.mode, Mode::Safe);
    assert_eq!(st.ground.ack.code, AckCode::ModeInhibited);
    let safe = Telecommand::InhibitMode {
        mode: Mode::Safe,
        inhibit: true,
    };
    step(&cfg, &mut st, &with(safe, t.next()));
    assert_eq!(st.ground.ack.code, AckCode::SafeNotInhibitable);
    assert_eq!(st.ground.ack.refused, 2);
}

/// DETUMBLE with SUN_ACQUISITION inhibited stays in DETUMBLE past the 60 s calm time of
/// `example_params`; allowed again, it leaves on the next cycle (the calm condition has held).
#[test]
fn inhibited_mode_is_not_entered_until_allowed() {
    let cfg = cfg();
    let mut st = FswState::default();
    let mut t = Tumble::new(Vector3::new(0.001, -0.001, 0.0005), 10_000);
    let inhibit = |on| Telecommand::InhibitMode {
        mode: Mode::SunAcquisition,
        inhibit: on,
    };
    step(&cfg, &mut st, &with(inhibit(true), t.next()));
    for k in 0..900 {
        let out = step(&cfg, &mut st, &t.next());
        assert_eq!(out.mode.mode, Mode::Detumble, "cycle {k}");
    }
    let out = step(&cfg, &mut st, &with(inhibit(false), t.next()));
    assert_eq!(out.mode.mode, Mode::SunAcquisition);
    assert_eq!(out.mode.reason, crate::modes::Reason::RateLow);
}

/// A magnetometer declared failed is not used and is a sensor fault at once; after the mode manager's
/// 5 s fault time the cycle is in SAFE. Declared healthy, the fault is gone in the next cycle.
#[test]
fn declared_failed_magnetometer() {
    let cfg = cfg();
    let mut st = FswState::default();
    let mut t = Tumble::new(Vector3::new(0.2, 0.1, -0.1), 10_000);
    for _ in 0..20 {
        step(&cfg, &mut st, &t.next());
    }
    let fail = |failed| Telecommand::DeclareSensor {
        sensor: Sensor::Magnetometer,
        failed,
    };
    let out = step(&cfg, &mut st, &with(fail(true), t.next()));
    assert_ne!(out.mode.faults & ModeStatus::FAULT_SENSOR, 0);
    let mut safe_at = None;
    for k in 0..100 {
        let out = step(&cfg, &mut st, &t.next());
        assert_ne!(out.mode.faults & ModeStatus::FAULT_SENSOR, 0);
        if out.mode.mode == Mode::Safe && safe_at.is_none() {
            safe_at = Some(k);
        }
    }
    // 5 s of the 10 Hz cycle: SAFE on the 51st faulty cycle (the declaring one counted).
    assert_eq!(safe_at, Some(49));
    let out = step(&cfg, &mut st, &with(fail(false), t.next()));
    assert_eq!(out.mode.faults & ModeStatus::FAULT_SENSOR, 0);
    assert_eq!(TmRecord::from_cycle(&out, &st).ground_failed, 0);
}

/// A gyro declared failed is replaced by the magnetometer-derived rate (the monitor's substitute),
/// flagged `SENSOR_FAILED`, while its monitor's own verdict stays `None`; a rod declared failed gets no
/// dipole; a disabled gyro gives no rate and, unlike a silent one, no fault.
#[test]
fn declared_gyro_and_rod_and_disabled_gyro() {
    let cfg = cfg();
    let mut st = FswState::default();
    let mut t = Tumble::new(Vector3::new(0.5, 0.55, -0.4), 10_000);
    for _ in 0..100 {
        step(&cfg, &mut st, &t.next());
    }
    let gyro = Telecommand::DeclareSensor {
        sensor: Sensor::Gyro,
        failed: true,
    };
    let out = step(&cfg, &mut st, &with(gyro, t.next()));
    assert_eq!(out.knowledge.rate_source, RateSource::Substitute);
    assert!(out.law_status.contains(Status::SENSOR_FAILED));
    assert_eq!(out.gyro_fault, GyroFault::None);
    let rod = Telecommand::DeclareRod {
        axis: 1,
        failed: true,
    };
    let out = step(&cfg, &mut st, &with(rod, t.next()));
    assert_eq!(out.rods_failed, [false, true, false]);
    for _ in 0..20 {
        let out = step(&cfg, &mut st, &t.next());
        assert_eq!(out.dipole_b_am2.y, 0.0);
        assert!(out.dipole_b_am2.x != 0.0 || out.dipole_b_am2.z != 0.0);
    }
    let mut st = FswState::default();
    let off = Telecommand::EnableSensor {
        sensor: Sensor::Gyro,
        enabled: false,
    };
    step(&cfg, &mut st, &with(off, t.next()));
    for _ in 0..200 {
        let out = step(&cfg, &mut st, &t.next());
        assert_eq!(out.knowledge.rate_source, RateSource::Unavailable);
        assert_eq!(out.gyro_fault, GyroFault::None);
    }
}

/// Frames through the cycle: a good one applied, a corrupted one refused and acknowledged with its
/// reason, both in the telemetry record.
#[test]
fn frames_are_acknowledged_in_telemetry() {
    let cfg = cfg();
    let mut st = FswState::default();
    let mut t = Tumble::new(Vector3::new(0.2, 0.1, -0.1), 10_000);
    let mut frame = [0_u8; TC_MAX_FRAME];
    let n = Telecommand::ClearMonitors { mask: 7 }.encode(&mut frame);
    let inp = FswInput {
        telecommand: TcInput::from_frame(&frame[..n]),
        ..t.next()
    };
    let out = step(&cfg, &mut st, &inp);
    let tm = TmRecord::from_cycle(&out, &st);
    assert_eq!(
        (tm.tc_id, tm.ack_code(), tm.tc_accepted),
        (5, Some(AckCode::Accepted), 1)
    );
    frame[1] ^= 0x40;
    let inp = FswInput {
        telecommand: TcInput::from_frame(&frame[..n]),
        ..t.next()
    };
    let out = step(&cfg, &mut st, &inp);
    let mut buf = [0_u8; TM_LEN];
    TmRecord::from_cycle(&out, &st).encode(&mut buf);
    let tm = TmRecord::decode(&buf).unwrap();
    assert_eq!(
        (tm.tc_id, tm.ack_code(), tm.tc_refused),
        (5, Some(AckCode::BadCrc), 1)
    );
    assert_eq!(tm.cycle, 2);
    assert_eq!(tm.mode_word, out.mode.word());
    assert_eq!(tm.dipole_b[0], out.dipole_b_am2.x as f32);
    assert_eq!(tm.restore_status(), Some(RestoreStatus::Cold));
}

/// The gyro that dies while tumbling at 50 deg/s of `app::tests`: declared at cycle 150 in an
/// uninterrupted run. A warm restart from a checkpoint taken at cycle 120 declares it on the same
/// cycle, every output bit-identical; a restart that keeps only the estimator and the mode (the
/// monitors' counters lost) declares it later.
#[test]
fn warm_restart_from_checkpoint_resumes_bit_for_bit() {
    let cfg = cfg();
    let w = Vector3::new(0.5, 0.55, -0.4);
    let run = |restart: Option<bool>| {
        let mut st = FswState::default();
        let mut t = Tumble::new(w, 100);
        let mut declared = None;
        let mut outs = std::vec::Vec::new();
        for k in 0..300 {
            if k == 120 {
                match restart {
                    Some(true) => {
                        let mut img = [0_u8; CHECKPOINT_LEN];
                        checkpoint::save(&st, &mut img);
                        let mut fresh = FswState::default();
                        assert_eq!(
                            checkpoint::restore(&img, &mut fresh),
                            RestoreStatus::Restored
                        );
                        st = fresh;
                    }
                    Some(false) => {
                        st = FswState {
                            mekf: st.mekf,
                            modes: st.modes,
                            cycles: st.cycles,
                            ..FswState::default()
                        };
                    }
                    None => {}
                }
            }
            let out = step(&cfg, &mut st, &t.next());
            if out.gyro_fault != GyroFault::None && declared.is_none() {
                declared = Some(k);
            }
            outs.push((out.dipole_b_am2, out.knowledge, out.mode));
        }
        (declared, outs)
    };
    let (plain, plain_outs) = run(None);
    let (restored, restored_outs) = run(Some(true));
    let (lost, _) = run(Some(false));
    assert_eq!(plain, Some(150));
    assert_eq!(restored, plain);
    assert_eq!(restored_outs, plain_outs);
    assert!(lost.is_some_and(|k| k > 150), "{lost:?}");
}

/// An f32 cycle: its checkpoint round-trips bit for bit too (the reals are stored as f64), and the
/// telemetry record carries the scalar size.
#[test]
fn f32_checkpoint_and_telemetry() {
    let cfg = FswConfig::new(example_params::<f32>().unwrap()).unwrap();
    let mut st = FswState::<f32>::default();
    let mut t = Tumble::new(Vector3::new(0.1, 0.0, 0.05), 10_000);
    let mut last = None;
    for _ in 0..80 {
        let i = t.next();
        let inp = FswInput {
            mag_b_t: i.mag_b_t.map(|v| v.cast()),
            gyro_b_rad_s: i.gyro_b_rad_s.map(|v| v.cast()),
            r_i_m: i.r_i_m.map(|v| v.cast()),
            v_i_m_s: i.v_i_m_s.map(|v| v.cast()),
            ..FswInput::empty(epoch())
        };
        last = Some((step(&cfg, &mut st, &inp), inp));
    }
    let (out, inp) = last.unwrap();
    assert_eq!(TmRecord::from_cycle(&out, &st).scalar_bytes, 4);
    let mut img = [0_u8; CHECKPOINT_LEN];
    checkpoint::save(&st, &mut img);
    let mut back = FswState::<f32>::default();
    assert_eq!(
        checkpoint::restore(&img, &mut back),
        RestoreStatus::Restored
    );
    let mut img2 = [0_u8; CHECKPOINT_LEN];
    checkpoint::save(&back, &mut img2);
    assert_eq!(img, img2);
    let (a, b) = (step(&cfg, &mut st, &inp), step(&cfg, &mut back, &inp));
    assert_eq!((a.dipole_b_am2, a.knowledge), (b.dipole_b_am2, b.knowledge));
}
