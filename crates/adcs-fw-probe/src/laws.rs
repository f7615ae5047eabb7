//! The timed flight-law steps (control, actuation, modes, guidance, estimation, models), in the form of
//! [`crate::steps`]: configurations and base states are built before [`time`] (not timed); the closure
//! rebuilds any per-call state from its input row, so every call of a batch starts from the same state.
//! That rebuild (a few stores; for the MEKF the 6×6 covariance, 36 stores) is counted with the step: the
//! figures are slight over-estimates.
//!
//! Configurations are a 3U CubeSat (J = diag(0.005, 0.025, 0.025) kg·m², 0.2 A·m² rods, 10 Hz) except the
//! seed B sun-pointing law, which uses seed B's spacecraft (§B.3, I1 = 2 600 kg·m²).

use crate::law_inputs as li;
use crate::steps::Scalar;
use crate::timing::{Stats, time};
use adcs_core::Real;
use adcs_core::actuation::{MagSample, dipole, rod_drive, rod_monitor};
use adcs_core::control::quaternion_feedback::{
    self as qf, PdGains, TrackingConfig, TrackingInput, TrackingState,
};
use adcs_core::control::{
    bcross, bdot, bdot_bang_bang, momentum_management, safe_sun_spin, sun_pointing_seed_b,
    time_sharing,
};
use adcs_core::estimation::observation::VectorObservation;
use adcs_core::estimation::{
    css, gyro_monitor, gyroless_rate, mag_calibration, mag_monitor, mekf, quest, triad,
};
use adcs_core::guidance::inverse_dynamics::{GgAeroModel, GgAeroParams, InverseDynamicsConfig};
use adcs_core::guidance::quintic::{BoundaryState, ProgramPoint, Quintic};
use adcs_core::guidance::{fourier, inverse_dynamics, replan};
use adcs_core::math::lin3;
use adcs_core::models::orbit_source::Tle;
use adcs_core::models::time::Epoch;
use adcs_core::models::{eclipse, frames, igrf, sun};
use adcs_core::modes::{self, Mode, ModeCommand, ModeConfig, ModeInput, ModeParams, ModeState};
use nalgebra::{Matrix3, Matrix6, Quaternion, UnitQuaternion, Vector3, Vector6};

fn v3<T: Real>(x: T, y: T, z: T) -> Vector3<T> {
    Vector3::new(x, y, z)
}

fn lit3<T: Real>(x: f64, y: f64, z: f64) -> Vector3<T> {
    Vector3::new(T::lit(x), T::lit(y), T::lit(z))
}

/// Unit quaternion from scalar-first components taken as they are (a non-unit input stays non-unit, so
/// the laws' validity checks see it).
fn unit<T: Real>(w: T, x: T, y: T, z: T) -> UnitQuaternion<T> {
    UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
}

fn mag<T: Real>(x: T, y: T, z: T) -> MagSample<T> {
    MagSample {
        b_field_b_t: v3(x, y, z),
        valid: true,
    }
}

/// The CubeSat's principal inertia, kg·m².
fn inertia<T: Real>() -> Vector3<T> {
    lit3(0.005, 0.025, 0.025)
}

/// 0.2 A·m² per rod, 1 µT field guard.
fn rods<T: Real>() -> Option<dipole::DipoleConfig<T>> {
    dipole::DipoleConfig::new(Vector3::repeat(T::lit(0.2)), T::lit(1e-6)).ok()
}

/// 10 Hz magnetometer differentiator, 0.5 s filter, gaps of up to 3 samples bridged.
fn differentiator<T: Real>() -> Option<bdot::DifferentiatorConfig<T>> {
    bdot::DifferentiatorConfig::new(T::lit(0.1), T::lit(0.5), 3).ok()
}

/// B-dot state rebuilt from a [`li::BDOT`] row (NaN previous field: no previous sample).
fn diff_state<T: Real>(bp: [T; 3], dp: [T; 3], missed: T) -> bdot::DifferentiatorState<T> {
    let have = bp[0].is_finite();
    bdot::DifferentiatorState {
        b_prev_b_t: v3(bp[0], bp[1], bp[2]),
        bdot_b_t_s: v3(dp[0], dp[1], dp[2]),
        have_prev: have,
        have_rate: have,
        missed: if missed > T::one() { 2 } else { 0 },
    }
}

/// Quaternion PD tracking of the CubeSat (ω_n 0.1 rad/s, ζ 0.9, 0.2 mN·m), with integral action.
fn tracking<T: Real>() -> Option<TrackingConfig<T>> {
    let j = inertia::<T>();
    let g = PdGains::design(
        &j,
        &Vector3::repeat(T::lit(0.1)),
        &Vector3::repeat(T::lit(0.9)),
    )
    .ok()?;
    TrackingConfig::new(
        Matrix3::from_diagonal(&j),
        g,
        Vector3::repeat(T::lit(2e-4)),
        T::lit(0.1),
    )
    .ok()?
    .with_integral(Vector3::repeat(T::lit(1e-6)), Vector3::repeat(T::lit(10.0)))
    .ok()
}

// ---- control --------------------------------------------------------------------------------------

/// `control::quaternion_feedback::step` (PID, gyroscopic and feedforward terms).
pub fn quat_pd<T: Scalar>() -> Stats {
    let Some(cfg) = tracking::<T>() else {
        return Stats::default();
    };
    time(T::pick(&li::QUAT_PD), |r: &[T; 17]| {
        let &[
            w,
            x,
            y,
            z,
            wx,
            wy,
            wz,
            rw,
            rx,
            ry,
            rz,
            ox,
            oy,
            oz,
            ax,
            ay,
            az,
        ] = r;
        let mut s = TrackingState::default();
        let input = TrackingInput {
            q_ib: unit(w, x, y, z),
            omega_ib_b: v3(wx, wy, wz),
            q_ir: unit(rw, rx, ry, rz),
            omega_ir_r: v3(ox, oy, oz),
            omega_dot_ir_r: v3(ax, ay, az),
            attitude_valid: true,
            rate_valid: true,
            reference_valid: true,
        };
        qf::step(&cfg, &mut s, &input)
    })
}

/// `control::bdot::step` (differentiator, perpendicular B-dot, allocation limit).
pub fn bdot<T: Scalar>() -> Stats {
    let gain = bdot::avanzini_giulietti_gain(T::lit(1.13e-3), T::lit(1.7), T::lit(0.005));
    let (Ok(gain), Some(alloc), Some(diff)) = (gain, rods::<T>(), differentiator::<T>()) else {
        return Stats::default();
    };
    let Ok(cfg) = bdot::BdotConfig::new(gain, alloc, diff) else {
        return Stats::default();
    };
    time(T::pick(&li::BDOT), |r: &[T; 10]| {
        let &[bpx, bpy, bpz, dpx, dpy, dpz, bx, by, bz, missed] = r;
        let mut s = bdot::BdotState {
            diff: diff_state([bpx, bpy, bpz], [dpx, dpy, dpz], missed),
        };
        bdot::step(&cfg, &mut s, &mag(bx, by, bz))
    })
}

/// `control::bcross::step`.
pub fn bcross<T: Scalar>() -> Stats {
    let Some(alloc) = rods::<T>() else {
        return Stats::default();
    };
    let Ok(cfg) = bcross::BcrossConfig::new(T::lit(2.25e-5), alloc) else {
        return Stats::default();
    };
    time(
        T::pick(&li::BCROSS),
        |&[wx, wy, wz, bx, by, bz]: &[T; 6]| {
            let input = bcross::BcrossInput {
                omega_ib_b: v3(wx, wy, wz),
                rate_valid: true,
                mag: mag(bx, by, bz),
            };
            bcross::step(&cfg, &input)
        },
    )
}

/// `control::bdot_bang_bang::step` (thresholds 1 µT/s on, 0.5 µT/s off).
pub fn bdot_bang_bang<T: Scalar>() -> Stats {
    let (Some(alloc), Some(diff)) = (rods::<T>(), differentiator::<T>()) else {
        return Stats::default();
    };
    let Ok(cfg) = bdot_bang_bang::BangBangConfig::new(alloc, T::lit(1e-6), T::lit(5e-7), diff)
    else {
        return Stats::default();
    };
    time(T::pick(&li::BDOT), |r: &[T; 10]| {
        let &[bpx, bpy, bpz, dpx, dpy, dpz, bx, by, bz, missed] = r;
        let mut s = bdot_bang_bang::BangBangState {
            diff: diff_state([bpx, bpy, bpz], [dpx, dpy, dpz], missed),
            switch: [1, 0, -1],
        };
        bdot_bang_bang::step(&cfg, &mut s, &mag(bx, by, bz))
    })
}

/// `control::time_sharing::step` then `gate` on a dipole command (period 10 steps, 2 off).
pub fn time_sharing<T: Scalar>() -> Stats {
    let Ok(cfg) = time_sharing::TimeSharingConfig::new(10, 2, T::lit(0.1)) else {
        return Stats::default();
    };
    let [[dx, dy, dz]] = *T::pick(&li::TIME_SHARING);
    let cmd = adcs_core::actuation::DipoleCommand {
        dipole_b_am2: v3(dx, dy, dz),
        status: adcs_core::control::Status::OK,
    };
    time(&li::TIME_SHARING_META, |&k: &u32| {
        let mut s = time_sharing::TimeSharingState { step_in_cycle: k };
        let phase = time_sharing::step(&cfg, &mut s);
        (time_sharing::gate(&phase, &cmd), s)
    })
}

/// `control::sun_pointing_seed_b::step`, law (10), seed B's spacecraft and gains (λ 0.25, μ 0.1,
/// ξ 1e-3 s⁻¹, 200 A·m² rods).
pub fn sun_pointing<T: Scalar>() -> Stats {
    let Ok(alloc) = dipole::DipoleConfig::new(Vector3::repeat(T::lit(200.0)), T::lit(1e-7)) else {
        return Stats::default();
    };
    let Ok(cfg) =
        sun_pointing_seed_b::SunPointingConfig::new(sun_pointing_seed_b::SunPointingParams {
            lambda: T::lit(0.25),
            mu: T::lit(0.1),
            xi_per_s: T::lit(1e-3),
            i1_kgm2: T::lit(2600.0),
            law: sun_pointing_seed_b::SeedBLaw::Law10,
            alloc,
        })
    else {
        return Stats::default();
    };
    time(T::pick(&li::SUN_POINTING), |r: &[T; 12]| {
        let &[sx, sy, sz, px, py, pz, wx, wy, wz, bx, by, bz] = r;
        let input = sun_pointing_seed_b::SunPointingInput {
            sun_b: v3(sx, sy, sz),
            sun_valid: true,
            sun_perp_b: v3(px, py, pz),
            sun_perp_valid: true,
            omega_ib_b: v3(wx, wy, wz),
            rate_valid: true,
            mag: mag(bx, by, bz),
        };
        sun_pointing_seed_b::step(&cfg, &input)
    })
}

/// `control::safe_sun_spin::step` (major axis z, 0.1 rad/s).
pub fn safe_sun_spin<T: Scalar>() -> Stats {
    let Some(alloc) = rods::<T>() else {
        return Stats::default();
    };
    let Ok(cfg) = safe_sun_spin::SafeSunSpinConfig::new(safe_sun_spin::SafeSunSpinParams {
        inertia_diag_kgm2: lit3(0.005, 0.025, 0.03),
        spin_axis: safe_sun_spin::Axis::Z,
        spin_rate_rad_s: T::lit(0.1),
        k_n_per_s: T::lit(0.01),
        k_p_per_s: T::lit(0.001),
        alloc,
    }) else {
        return Stats::default();
    };
    time(T::pick(&li::SAFE_SUN_SPIN), |r: &[T; 9]| {
        let &[wx, wy, wz, sx, sy, sz, bx, by, bz] = r;
        let input = safe_sun_spin::SafeSunSpinInput {
            omega_ib_b: v3(wx, wy, wz),
            rate_valid: true,
            sun_b: v3(sx, sy, sz),
            sun_valid: true,
            mag: mag(bx, by, bz),
        };
        safe_sun_spin::step(&cfg, &input)
    })
}

/// `control::momentum_management::step` (gain 0.01 s⁻¹, zero reference).
pub fn momentum<T: Scalar>() -> Stats {
    let Some(alloc) = rods::<T>() else {
        return Stats::default();
    };
    let Ok(cfg) = momentum_management::MomentumConfig::new(T::lit(0.01), Vector3::zeros(), alloc)
    else {
        return Stats::default();
    };
    time(
        T::pick(&li::MOMENTUM),
        |&[hx, hy, hz, bx, by, bz]: &[T; 6]| {
            let input = momentum_management::MomentumInput {
                h_wheels_b_nms: v3(hx, hy, hz),
                momentum_valid: true,
                mag: mag(bx, by, bz),
            };
            momentum_management::step(&cfg, &input)
        },
    )
}

// ---- actuation ------------------------------------------------------------------------------------

/// `actuation::dipole::allocate`.
pub fn dipole_allocate<T: Scalar>() -> Stats {
    let Some(cfg) = rods::<T>() else {
        return Stats::default();
    };
    time(
        T::pick(&li::DIPOLE),
        |&[tx, ty, tz, bx, by, bz]: &[T; 6]| {
            dipole::allocate(&cfg, &v3(tx, ty, tz), &mag(bx, by, bz))
        },
    )
}

/// `actuation::dipole::allocate_with_failed` with one, two or three rods failed (re-allocation).
pub fn dipole_allocate_failed<T: Scalar>() -> Stats {
    let Some(cfg) = rods::<T>() else {
        return Stats::default();
    };
    let rows = T::pick(&li::DIPOLE_FAILED);
    time(
        &li::DIPOLE_FAILED_META,
        |&(i, failed): &(usize, [bool; 3])| {
            let &[tx, ty, tz, bx, by, bz] = rows.get(i)?;
            Some(dipole::allocate_with_failed(
                &cfg,
                &v3(tx, ty, tz),
                &mag(bx, by, bz),
                failed,
            ))
        },
    )
}

/// `actuation::rod_drive::drive` (2 A·m²/A, 0.1 A).
pub fn rod_drive<T: Scalar>() -> Stats {
    let Ok(cfg) =
        rod_drive::RodConfig::new(Vector3::repeat(T::lit(2.0)), Vector3::repeat(T::lit(0.1)))
    else {
        return Stats::default();
    };
    let rows = T::pick(&li::ROD_DRIVE);
    time(&li::ROD_DRIVE_META, |&(i, failed): &(usize, [bool; 3])| {
        let &[x, y, z] = rows.get(i)?;
        Some(rod_drive::drive(&cfg, &v3(x, y, z), failed))
    })
}

/// `actuation::rod_monitor::step` (2 A·m²/A rods, 5 mA, 10 %, 10 cycles).
pub fn rod_monitor<T: Scalar>() -> Stats {
    let Ok(cfg) = rod_monitor::RodMonitorConfig::new(
        Vector3::repeat(T::lit(2.0)),
        T::lit(5e-3),
        T::lit(0.1),
        10,
    ) else {
        return Stats::default();
    };
    let rows = T::pick(&li::ROD_MONITOR);
    let input = |i: usize| {
        let &[mx, my, mz, ix, iy, iz] = rows.get(i)?;
        Some(rod_monitor::RodMonitorInput {
            driven_dipole_b_am2: v3(mx, my, mz),
            sensed_current_a: Some(v3(ix, iy, iz)),
        })
    };
    // Nine inconsistent cycles on every rod (untimed): the next inconsistent one declares.
    let mut primed = rod_monitor::RodMonitorState::default();
    if let Some(open) = input(2) {
        for _ in 0..9 {
            rod_monitor::step(&cfg, &mut primed, &open);
        }
    }
    time(&li::ROD_MONITOR_META, |&(i, p): &(usize, bool)| {
        let mut st = if p {
            primed
        } else {
            rod_monitor::RodMonitorState::default()
        };
        Some(rod_monitor::step(&cfg, &mut st, &input(i)?))
    })
}

/// `estimation::mag_monitor::step` (2 µT, 10 %, 30 cycles, frozen after 50 identical samples).
pub fn mag_monitor<T: Scalar>() -> Stats {
    let Ok(cfg) = mag_monitor::MagMonitorConfig::new(T::lit(2e-6), T::lit(0.1), 30, 50) else {
        return Stats::default();
    };
    let rows = T::pick(&li::MAG_MONITOR);
    let input = |i: usize| {
        let &[x, y, z, r] = rows.get(i)?;
        Some(mag_monitor::MagMonitorInput {
            mag_b_t: Some(v3(x, y, z)),
            b_ref_norm_t: Some(r),
        })
    };
    // Primed (untimed): 29 inconsistent magnitudes of a dead sensor, then 49 repeats of the row's
    // sample, so the timed step declares by one test or the other.
    let primed = |i: usize| {
        let mut st = mag_monitor::MagMonitorState::default();
        if let (Some(dead), Some(row)) = (input(1), input(i)) {
            for k in 0..29 {
                let mut d = dead;
                d.mag_b_t = d.mag_b_t.map(|b| b * T::lit(f64::from(k + 1)));
                mag_monitor::step(&cfg, &mut st, &d);
            }
            for _ in 0..49 {
                mag_monitor::step(
                    &cfg,
                    &mut st,
                    &mag_monitor::MagMonitorInput {
                        b_ref_norm_t: None,
                        ..row
                    },
                );
            }
        }
        st
    };
    let primed = [primed(0), primed(1), primed(2), primed(3)];
    time(&li::MAG_MONITOR_META, |&(i, p): &(usize, bool)| {
        let mut st = if p {
            *primed.get(i)?
        } else {
            mag_monitor::MagMonitorState::default()
        };
        Some(mag_monitor::step(&cfg, &mut st, &input(i)?))
    })
}

/// `estimation::gyro_monitor::step` (0.1 s, 1 µT, k = 0.05, 0.06 rad/s + 25 %, 50 cycles, frozen 50).
pub fn gyro_monitor<T: Scalar>() -> Stats {
    let l = T::lit;
    let Ok(cfg) = gyro_monitor::GyroMonitorConfig::new(gyro_monitor::GyroMonitorParams {
        dt_s: l(0.1),
        min_field_t: l(1e-6),
        smoothing: l(0.05),
        abs_tol_rad_s: l(0.06),
        rel_tol: l(0.25),
        persistence_cycles: 50,
        frozen_cycles: 50,
    }) else {
        return Stats::default();
    };
    let rows = T::pick(&li::GYRO_MONITOR);
    let input = |i: usize| {
        let &[gx, gy, gz, bx, by, bz] = rows.get(i)?;
        Some(gyro_monitor::GyroMonitorInput {
            gyro_b_rad_s: Some(v3(gx, gy, gz)),
            mag_b_t: Some(v3(bx, by, bz)),
            mag_pending: false,
            over_range: false,
        })
    };
    // Primed (untimed): the field turning at 0.05 rad/s about z for 109 cycles; the gyro reads that
    // turn (with changing bits) for 60 cycles, then repeats the row's sample for 49, so that the timed
    // step runs the full consistency test with a warm witness and is the one the frozen test declares.
    let turn = |k: u32| {
        let (s, c) = (l(0.005 * f64::from(k))).sin_cos();
        let (x, y, z) = (l(2.4e-5), l(-1.6e-5), l(2.7e-5));
        v3(c * x - s * y, s * x + c * y, z)
    };
    let primed = |i: usize| {
        let mut st = gyro_monitor::GyroMonitorState::default();
        if let Some(row) = input(i) {
            for k in 0..109 {
                let turning = v3(l(0.0), l(0.0), l(-0.05 - 1e-7 * f64::from(k)));
                gyro_monitor::step(
                    &cfg,
                    &mut st,
                    &gyro_monitor::GyroMonitorInput {
                        gyro_b_rad_s: if k < 60 {
                            Some(turning)
                        } else {
                            row.gyro_b_rad_s
                        },
                        mag_b_t: Some(turn(k)),
                        mag_pending: false,
                        over_range: false,
                    },
                );
            }
        }
        st
    };
    let primed = [primed(0), primed(1), primed(2), primed(3)];
    time(&li::GYRO_MONITOR_META, |&(i, p): &(usize, bool)| {
        let mut st = if p {
            *primed.get(i)?
        } else {
            gyro_monitor::GyroMonitorState::default()
        };
        let mut inp = input(i)?;
        if p && inp.mag_b_t.is_some_and(|b| b.x.is_finite()) {
            inp.mag_b_t = Some(turn(109));
        }
        Some(gyro_monitor::step(&cfg, &mut st, &inp))
    })
}

// ---- modes ----------------------------------------------------------------------------------------

/// Commands of [`li::ModeCase::command`].
const MODE_COMMANDS: [ModeCommand; 3] = [
    ModeCommand::None,
    ModeCommand::GoSafe,
    ModeCommand::ClearSafe,
];

/// `modes::step` (10 Hz; rates 0.01/0.03 rad/s, calm 5 s, tumble 3 s, Sun 10°/30° for 4 s, faults 2 s).
pub fn modes<T: Scalar>() -> Stats {
    let Ok(cfg) = ModeConfig::new(ModeParams {
        dt_s: T::lit(0.1),
        exit_rate_rad_s: T::lit(0.01),
        enter_rate_rad_s: T::lit(0.03),
        calm_s: T::lit(5.0),
        tumble_s: T::lit(3.0),
        acquire_angle_rad: T::lit(10f64.to_radians()),
        lost_angle_rad: T::lit(30f64.to_radians()),
        acquire_s: T::lit(4.0),
        fault_s: T::lit(2.0),
        recover_s: T::zero(),
    }) else {
        return Stats::default();
    };
    let rows = T::pick(&li::MODES);
    time(&li::MODES_META, |c: &li::ModeCase| {
        let &[wx, wy, wz, sx, sy, sz] = rows.get(c.row)?;
        let mode = Mode::from_u8(c.mode)?;
        let mut st = ModeState {
            mode,
            previous: mode,
            condition_steps: c.condition_steps,
            fault_steps: c.condition_steps,
            ..ModeState::default()
        };
        let mut input = ModeInput::nominal(v3(wx, wy, wz), v3(sx, sy, sz));
        input.sensor_fault = c.faults & 1 != 0;
        input.actuator_fault = c.faults & 2 != 0;
        input.mag_valid = c.faults & 4 == 0;
        input.command = *MODE_COMMANDS.get(usize::from(c.command))?;
        Some(modes::step(&cfg, &mut st, &input))
    })
}

// ---- guidance -------------------------------------------------------------------------------------

fn boundary<T: Real>(q: [T; 4], w: [T; 3], a: [T; 3]) -> BoundaryState<T> {
    BoundaryState {
        q_ob: unit(q[0], q[1], q[2], q[3]),
        omega_rel_b: v3(w[0], w[1], w[2]),
        omega_dot_rel_b: v3(a[0], a[1], a[2]),
    }
}

/// `guidance::quintic::Quintic::plan`.
pub fn quintic_plan<T: Scalar>() -> Stats {
    time(T::pick(&li::QUINTIC_PLAN), |r: &[T; 18]| {
        let &[
            w,
            x,
            y,
            z,
            wx,
            wy,
            wz,
            ax,
            ay,
            az,
            ew,
            ex,
            ey,
            ez,
            vx,
            vy,
            vz,
            tau,
        ] = r;
        let start = boundary([w, x, y, z], [wx, wy, wz], [ax, ay, az]);
        let end = boundary([ew, ex, ey, ez], [vx, vy, vz], [T::zero(); 3]);
        Quintic::plan(&start, &end, T::zero(), tau)
    })
}

/// `guidance::quintic::Quintic::evaluate`.
pub fn quintic_eval<T: Scalar>() -> Stats {
    let Some(
        &[
            w,
            x,
            y,
            z,
            wx,
            wy,
            wz,
            ax,
            ay,
            az,
            ew,
            ex,
            ey,
            ez,
            vx,
            vy,
            vz,
            _,
        ],
    ) = T::pick(&li::QUINTIC_PLAN).get(1)
    else {
        return Stats::default();
    };
    let start = boundary([w, x, y, z], [wx, wy, wz], [ax, ay, az]);
    let end = boundary([ew, ex, ey, ez], [vx, vy, vz], [T::zero(); 3]);
    let p0 = start.q_ob.into_inner();
    let zero = Quaternion::new(T::zero(), T::zero(), T::zero(), T::zero());
    let (Some(prog), Some(degenerate)) = (
        Quintic::plan(&start, &end, T::zero(), T::lit(300.0)),
        Quintic::plan_from_derivatives(
            [p0, zero, zero],
            [-p0, zero, zero],
            T::zero(),
            T::lit(300.0),
        ),
    ) else {
        return Stats::default();
    };
    time(T::pick(&li::QUINTIC_EVAL), |&[t, sel]: &[T; 2]| {
        let p = if sel > T::zero() { &degenerate } else { &prog };
        p.evaluate(t)
    })
}

/// CubeSat dynamics for guidance: 500 km orbit rate, gravity gradient and box aerodynamics.
fn guidance_models<T: Real>() -> Option<(InverseDynamicsConfig<T>, GgAeroModel<T>)> {
    let w0 = T::lit(1.13e-3);
    let cfg = InverseDynamicsConfig::new(inertia(), w0).ok()?;
    let model = GgAeroModel::new(GgAeroParams {
        inertia_kgm2: inertia(),
        orbit_rate_rad_s: w0,
        drag_force_n: T::lit(1.9e-6),
        lx_over_ly: T::lit(3.0),
        lx_over_lz: T::lit(3.0),
        cop_offset_b_m: lit3(-0.01, 0.0, 0.0),
    })
    .ok()?;
    Some((cfg, model))
}

/// `guidance::inverse_dynamics::torque` with `GgAeroModel`.
pub fn inverse_dynamics<T: Scalar>() -> Stats {
    let Some((cfg, model)) = guidance_models::<T>() else {
        return Stats::default();
    };
    time(T::pick(&li::INVERSE_DYNAMICS), |r: &[T; 11]| {
        let &[w, x, y, z, wx, wy, wz, ax, ay, az, t] = r;
        let zero = Quaternion::new(T::zero(), T::zero(), T::zero(), T::zero());
        let p = ProgramPoint {
            q_ob: unit(w, x, y, z),
            qdot: zero,
            qddot: zero,
            omega_rel_b: v3(wx, wy, wz),
            omega_dot_rel_b: v3(ax, ay, az),
        };
        inverse_dynamics::torque(&cfg, &model, &p, t)
    })
}

/// Re-planning of seed A variant 1 (absolute time) with the previous program's start acceleration: the
/// costlier combination (to_absolute_time and an evaluation of the old program on every re-plan). 300 s
/// manoeuvre, 10 segments, 10 Hz, terminal hold by the tracking law.
fn replan_setup<T: Scalar>() -> Option<(
    replan::ReplanConfig<T>,
    GgAeroModel<T>,
    replan::ReplanState<T>,
)> {
    let (dynamics, model) = guidance_models::<T>()?;
    let hold = tracking::<T>()?;
    let q_k = adcs_core::math::quat::from_wxyz(
        T::lit(0.008),
        T::lit(0.003),
        T::lit(0.927),
        T::lit(-0.375),
    )?;
    let params = replan::ReplanParams {
        variant: replan::ReplanVariant::AbsoluteTime,
        start_acceleration: replan::StartAcceleration::PreviousProgram,
        n_skv: 10,
        duration_s: T::lit(300.0),
        dt_s: T::lit(0.1),
        target: BoundaryState::at_rest(q_k),
        handover_remaining_s: T::zero(),
        dynamics,
        hold,
        max_torque_b_nm: Vector3::repeat(T::lit(2e-4)),
    };
    let cfg = replan::ReplanConfig::new(params).ok()?;
    // The program of the first segment, planned from row 0 (not timed).
    let &[w, x, y, z, wx, wy, wz] = T::pick(&li::REPLAN).first()?;
    let mut state = replan::ReplanState::default();
    let input = replan::ReplanInput::new(unit(w, x, y, z), v3(wx, wy, wz));
    replan::step(&cfg, &mut state, &input, &model);
    state.program?;
    Some((cfg, model, state))
}

fn replan_cases<T: Scalar>(cases: &[li::ReplanCase]) -> Stats {
    let Some((cfg, model, base)) = replan_setup::<T>() else {
        return Stats::default();
    };
    let rows = T::pick(&li::REPLAN);
    time(cases, |c: &li::ReplanCase| {
        let &[w, x, y, z, wx, wy, wz] = rows.get(c.row)?;
        let mut s = base;
        s.step = c.step;
        s.segment = c.segment;
        if !c.program {
            s.program = None;
        }
        let mut input = replan::ReplanInput::new(unit(w, x, y, z), v3(wx, wy, wz));
        input.attitude_valid = w.is_finite();
        Some(replan::step(&cfg, &mut s, &input, &model))
    })
}

/// `guidance::replan::step` on a re-plan step (plan, to absolute time, evaluate, inverse dynamics).
pub fn replan_replanning<T: Scalar>() -> Stats {
    replan_cases::<T>(&li::REPLAN_REPLANNING)
}

/// `guidance::replan::step` between re-plans (evaluate, inverse dynamics) and in the terminal hold.
pub fn replan_ordinary<T: Scalar>() -> Stats {
    replan_cases::<T>(&li::REPLAN_ORDINARY)
}

/// `guidance::fourier::step` with M = 6 harmonics over 60 s, 0.04 mN·m limit.
pub fn fourier<T: Scalar>() -> Stats {
    let mut amp = [Vector3::zeros(); 6];
    let mut ph = [Vector3::zeros(); 6];
    for (k, (a, p)) in amp.iter_mut().zip(ph.iter_mut()).enumerate() {
        let n = (k + 1) as f64;
        *a = lit3(2e-5 / n, -1e-5 / n, 1.5e-5 / n);
        *p = lit3(0.1 * n, 0.2 * n, -0.3 * n);
    }
    let Ok(cfg) = fourier::FourierConfig::new(fourier::FourierParams {
        a0_b_nm: lit3(1e-5, 0.0, -1e-5),
        amplitude_b_nm: amp,
        phase_b_rad: ph,
        duration_s: T::lit(60.0),
        dt_s: T::lit(0.1),
        max_torque_b_nm: Some(Vector3::repeat(T::lit(4e-5))),
    }) else {
        return Stats::default();
    };
    time(&li::FOURIER_META, |&k: &u32| {
        let mut s = fourier::FourierState {
            step: k,
            energy_nms: T::lit(1e-4),
        };
        fourier::step(&cfg, &mut s)
    })
}

// ---- estimation -----------------------------------------------------------------------------------

/// A vector observation from `[b (3), r (3), σ]`; `σ < 0` is a missing observation.
fn obs<T: Real>(r: &[T]) -> Option<VectorObservation<T>> {
    let &[bx, by, bz, rx, ry, rz, sigma] = r else {
        return None;
    };
    (sigma >= T::zero()).then(|| VectorObservation {
        body_b: v3(bx, by, bz),
        reference_i: v3(rx, ry, rz),
        sigma_rad: sigma,
    })
}

/// `estimation::triad::step` (minimum separation 0.01 rad).
pub fn triad<T: Scalar>() -> Stats {
    let Ok(cfg) = triad::TriadConfig::new(T::lit(0.01), T::lit(1e-6)) else {
        return Stats::default();
    };
    time(T::pick(&li::TRIAD), |r: &[T; 14]| {
        let (a, b) = r.split_at(7);
        triad::step(&cfg, &obs(a), &obs(b))
    })
}

/// `estimation::quest::step::<_, 3>` (at most 10 Newton iterations).
pub fn quest<T: Scalar>() -> Stats {
    let Ok(cfg) = quest::QuestConfig::new(10, T::lit(0.01), T::lit(1e-6)) else {
        return Stats::default();
    };
    time(T::pick(&li::QUEST), |r: &[T; 21]| {
        let (a, rest) = r.split_at(7);
        let (b, c) = rest.split_at(7);
        quest::step(&cfg, &[obs(a), obs(b), obs(c)])
    })
}

/// The MEKF tuning of the estimator tests (10 Hz; ARW 4.4e-5 rad/√s, RRW 3e-6 rad/s/√s).
fn mekf_config<T: Real>() -> Option<mekf::MekfConfig<T>> {
    mekf::MekfConfig::new(mekf::MekfParams {
        dt_s: T::lit(0.1),
        arw_rad_sqrt_s: T::lit(4.36e-5),
        rrw_rad_s_sqrt_s: T::lit(3e-6),
        p0_att_rad: T::lit(0.5),
        p0_bias_rad_s: T::lit(0.005),
        gate_nis: T::lit(13.8),
        max_cov_trace: T::lit(10.0),
        max_bias_rad_s: T::lit(0.05),
        gyro_range_rad_s: T::lit(5.0),
        max_consecutive_rejections: 5,
    })
    .ok()
}

/// An initialised MEKF state: P block-diagonal (`pa`, `pb`) with cross term `pab` on each axis.
fn mekf_state<T: Real>(q: [T; 4], bias: Vector3<T>, pa: T, pb: T, pab: T) -> mekf::MekfState<T> {
    let mut p = Matrix6::from_diagonal(&Vector6::new(pa, pa, pa, pb, pb, pb));
    p.m14 = pab;
    p.m41 = pab;
    p.m25 = pab;
    p.m52 = pab;
    p.m36 = pab;
    p.m63 = pab;
    mekf::MekfState {
        q_ib: unit(q[0], q[1], q[2], q[3]),
        bias_b: bias,
        p,
        initialized: true,
        ..mekf::MekfState::default()
    }
}

/// `estimation::mekf::propagate` (quaternion and 6×6 covariance).
pub fn mekf_propagate<T: Scalar>() -> Stats {
    let Some(cfg) = mekf_config::<T>() else {
        return Stats::default();
    };
    time(T::pick(&li::MEKF_PROPAGATE), |r: &[T; 13]| {
        let &[w, x, y, z, bx, by, bz, pa, pb, pab, gx, gy, gz] = r;
        let mut s = mekf_state([w, x, y, z], v3(bx, by, bz), pa, pb, pab);
        let status = mekf::propagate(&cfg, &mut s, Some(&v3(gx, gy, gz)));
        (status, s.q_ib, s.p)
    })
}

/// `estimation::mekf::update_vector` with one vector (two sequential scalar updates, Joseph form).
pub fn mekf_update<T: Scalar>() -> Stats {
    let Some(cfg) = mekf_config::<T>() else {
        return Stats::default();
    };
    time(T::pick(&li::MEKF_UPDATE), |r: &[T; 14]| {
        let &[w, x, y, z, pa, pb, pab, bx, by, bz, rx, ry, rz, sigma] = r;
        let mut s = mekf_state([w, x, y, z], Vector3::zeros(), pa, pb, pab);
        let o = VectorObservation {
            body_b: v3(bx, by, bz),
            reference_i: v3(rx, ry, rz),
            sigma_rad: sigma,
        };
        let out = mekf::update_vector(&cfg, &mut s, &o);
        (out, s.q_ib, s.p)
    })
}

/// `estimation::css::step`: twelve diodes (cube faces and six diagonals), thresholds of the css tests.
pub fn css<T: Scalar>() -> Stats {
    let normals: [Vector3<T>; 12] = [
        lit3(1.0, 0.0, 0.0),
        lit3(-1.0, 0.0, 0.0),
        lit3(0.0, 1.0, 0.0),
        lit3(0.0, -1.0, 0.0),
        lit3(0.0, 0.0, 1.0),
        lit3(0.0, 0.0, -1.0),
        lit3(1.0, 1.0, 1.0),
        lit3(-1.0, -1.0, 1.0),
        lit3(1.0, -1.0, -1.0),
        lit3(-1.0, 1.0, -1.0),
        lit3(1.0, 1.0, -1.0),
        lit3(-1.0, 1.0, 1.0),
    ];
    let th = css::CssThresholds {
        eclipse_threshold: T::lit(0.05),
        lit_threshold: T::lit(0.1),
        glint_max: T::lit(1.2),
        max_residual: T::lit(0.05),
        max_norm_error: T::lit(0.15),
    };
    let Ok(cfg) = css::CssConfig::new(&normals, &[T::one(); 12], th) else {
        return Stats::default();
    };
    time(T::pick(&li::CSS), |r: &[T; 12]| css::step(&cfg, r))
}

/// `estimation::gyroless_rate::step` (10 Hz, smoothing 0.3, 0.2 rad/s limit).
pub fn gyroless_rate<T: Scalar>() -> Stats {
    let Ok(cfg) =
        gyroless_rate::GyrolessConfig::new(T::lit(0.1), T::lit(1e-6), T::lit(0.3), T::lit(0.2))
    else {
        return Stats::default();
    };
    time(T::pick(&li::GYROLESS), |r: &[T; 9]| {
        let &[px, py, pz, wx, wy, wz, bx, by, bz] = r;
        let mut s = gyroless_rate::GyrolessState {
            prev_b: px.is_finite().then(|| v3(px, py, pz)),
            omega_perp_b: v3(wx, wy, wz),
        };
        gyroless_rate::step(&cfg, &mut s, &v3(bx, by, bz))
    })
}

/// `estimation::mag_calibration::apply` (bias, scale and misalignment of a typical AMR magnetometer).
pub fn mag_calibration<T: Scalar>() -> Stats {
    let Ok(cfg) = mag_calibration::MagCalConfig::from_sensor_model(
        lit3(1e-7, -2e-7, 5e-8),
        lit3(1.02, 0.98, 1.01),
        lit3(0.01, -0.005, 0.002),
        T::lit(1e-6),
        T::lit(1e-4),
    ) else {
        return Stats::default();
    };
    time(T::pick(&li::MAG_CAL), |&[x, y, z]: &[T; 3]| {
        mag_calibration::apply(&cfg, &v3(x, y, z))
    })
}

// ---- models ---------------------------------------------------------------------------------------

/// `models::igrf::IgrfCoeffs::at` (interpolation of the 104 (g, h) pairs between 5-year rows).
pub fn igrf_coeffs_at<T: Scalar>() -> Stats {
    time(&li::EPOCHS_NS, |&ns: &i64| {
        igrf::IgrfCoeffs::<T>::at(Epoch::from_ns_since_j2000_utc(ns))
    })
}

fn igrf_field<T: Scalar>(degree: usize) -> Stats {
    let Some(&ns) = li::EPOCHS_NS.first() else {
        return Stats::default();
    };
    let (coeffs, _) = igrf::IgrfCoeffs::<T>::at(Epoch::from_ns_since_j2000_utc(ns));
    time(T::pick(&li::IGRF_POS), |&[x, y, z]: &[T; 3]| {
        igrf::field_ecef_with(&coeffs, &v3(x, y, z), degree)
    })
}

/// `models::igrf::field_ecef_with` at degree 10 (coefficients interpolated beforehand).
pub fn igrf_deg10<T: Scalar>() -> Stats {
    igrf_field::<T>(10)
}

/// `models::igrf::field_ecef_with` at degree 13.
pub fn igrf_deg13<T: Scalar>() -> Stats {
    igrf_field::<T>(13)
}

/// `models::sun::sun_j2000` (low-precision Sun, nutation, precession to J2000).
pub fn sun_j2000<T: Scalar>() -> Stats {
    time(&li::EPOCHS_NS, |&ns: &i64| {
        sun::sun_j2000::<T>(Epoch::from_ns_since_j2000_utc(ns))
    })
}

/// `models::eclipse::conical`.
pub fn eclipse_conical<T: Scalar>() -> Stats {
    time(T::pick(&li::ECLIPSE), |&[x, y, z, sx, sy, sz]: &[T; 6]| {
        eclipse::conical(&v3(x, y, z), &v3(sx, sy, sz))
    })
}

/// `models::frames::rot_i_e` (precession, nutation, GAST).
pub fn rot_i_e<T: Scalar>() -> Stats {
    time(&li::EPOCHS_NS, |&ns: &i64| {
        frames::rot_i_e::<T>(Epoch::from_ns_since_j2000_utc(ns))
    })
}

/// `models::orbit_source::Tle::parse` (f64 only: the TLE fields are parsed in double precision).
pub fn tle_parse() -> Stats {
    time(&li::TLES, |&(l1, l2): &(&[u8], &[u8])| Tle::parse(l1, l2))
}

/// `models::sgp4_near_earth::Sgp4::propagate_minutes`, the flight SGP4 (f64 only: a double-precision
/// theory), for the ISS TLE of [`li::TLES`].
pub fn sgp4_propagate() -> Stats {
    use adcs_core::models::sgp4_near_earth::Sgp4;
    let Some(sgp4) = li::TLES
        .first()
        .and_then(|(l1, l2)| Tle::parse(l1, l2).ok())
        .and_then(|t| Sgp4::new(&t).ok())
    else {
        return Stats::default();
    };
    time(&li::SGP4_MINUTES, |&m: &f64| sgp4.propagate_minutes(m))
}

/// `Sgp4::new` (coefficients from the TLE; once per uplinked TLE).
pub fn sgp4_init() -> Stats {
    use adcs_core::models::sgp4_near_earth::Sgp4;
    let tles: [Tle; 1] = match li::TLES
        .first()
        .and_then(|(l1, l2)| Tle::parse(l1, l2).ok())
    {
        Some(t) => [t],
        None => return Stats::default(),
    };
    time(&tles, |t: &Tle| Sgp4::new(t))
}

// ---- the whole flight cycle -------------------------------------------------------------------------

/// Cycles per timed call of [`cycle`]: one IGRF period of `app::example_params` (IGRF at 1 Hz, 10 Hz
/// cycle), so every call contains exactly one IGRF evaluation and the per-cycle figure is amortised.
pub const CYCLES_PER_CALL: u32 = 10;

/// One case of the cycle probe: the mode held at entry, and whether the Sun sensor sees the Sun.
pub struct CycleCase {
    mode: Mode,
    sun_seen: bool,
    /// Rod health reported to the cycle (x, y, z; `true` = failed): the re-allocation path.
    rods_failed: [bool; 3],
}

/// Sun pointing (sensor lit), sun pointing in eclipse (model Sun), detumble; then Sun pointing and
/// detumble with the x rod reported failed (the law's torque re-allocated to the y and z rods).
static CYCLE_CASES: [CycleCase; 5] = [
    CycleCase {
        mode: Mode::SunPointing,
        sun_seen: true,
        rods_failed: [false; 3],
    },
    CycleCase {
        mode: Mode::SunPointing,
        sun_seen: false,
        rods_failed: [false; 3],
    },
    CycleCase {
        mode: Mode::Detumble,
        sun_seen: true,
        rods_failed: [false; 3],
    },
    CycleCase {
        mode: Mode::SunPointing,
        sun_seen: true,
        rods_failed: [true, false, false],
    },
    CycleCase {
        mode: Mode::Detumble,
        sun_seen: true,
        rods_failed: [true, false, false],
    },
];

/// `app::step`, the whole 10 Hz flight-software cycle of `app::example_params` (reference models with
/// IGRF degree 10 at 1 Hz, TRIAD fallback, MEKF with two vectors, modes, law, allocation): one call runs
/// [`CYCLES_PER_CALL`] consecutive cycles (the probe divides the count by it), from an MEKF initialised
/// (and the sensor monitors warm) by 70 untimed cycles on consistent measurements (truth attitude [`li::Q_ATT`], the same IGRF and Sun
/// models), with the mode forced at entry.
pub fn cycle<T: Scalar>() -> Stats {
    use adcs_core::app;
    let Some(setup) = cycle_setup::<T>() else {
        return Stats::default();
    };
    let (cfg, base, nominal, gyro_pointing, gyro_tumble) = setup;
    let epoch0 = nominal.epoch;
    let sun_b = nominal.sun_b;
    time(&CYCLE_CASES, |c: &CycleCase| {
        let mut s = base;
        let mut input = nominal;
        s.modes = ModeState {
            mode: c.mode,
            previous: c.mode,
            ..ModeState::default()
        };
        input.sun_b = if c.sun_seen { sun_b } else { None };
        input.rods_failed = c.rods_failed;
        input.gyro_b_rad_s = Some(if c.mode == Mode::Detumble {
            gyro_tumble
        } else {
            gyro_pointing
        });
        let mut out = None;
        for k in 0..CYCLES_PER_CALL {
            input.epoch = epoch0.add_ns(i64::from(k) * 100_000_000);
            out = Some(app::step(&cfg, &mut s, &input));
        }
        out
    })
}

/// The flight image's application (`--features flight-image`): what an f32 flight build runs, without the
/// timing harness — parse the TLE and initialise SGP4, configure, then run the 10 Hz cycle (from start-up: the first cycles
/// initialise the MEKF) on measurements the optimiser cannot see through (`black_box`). Configuration and state live in static RAM, as in a flight build (they
/// would otherwise dominate the stack figure). Returns the number of cycles run (0 if the setup failed).
#[cfg(feature = "flight-image")]
pub fn flight_main() -> u32 {
    use adcs_core::app;
    let Some((cfg, state, nominal, orbit)) = flight_init() else {
        return 0;
    };
    let mut n = 0;
    for k in 0..100_u32 {
        let mut input = core::hint::black_box(*nominal);
        input.epoch = input.epoch.add_ns(i64::from(k) * 100_000_000);
        // The orbit source: SGP4 in TEME, rotated to J2000, as the application's position input.
        if let Some((r, v)) = flight_orbit(orbit, input.epoch) {
            input.r_i_m = Some(r);
            input.v_i_m_s = Some(v);
        }
        #[cfg(feature = "ops")]
        {
            input.telecommand =
                app::telecommand::TcInput::from_frame(core::hint::black_box(&OPS_FRAME));
        }
        let out = app::step(cfg, state, &input);
        #[cfg(feature = "ops")]
        flight_ops(&out, state);
        core::hint::black_box(out);
        n += 1;
    }
    n
}

/// A telecommand frame the `ops` image decodes every cycle (ClearMonitors, all three).
#[cfg(feature = "ops")]
static OPS_FRAME: [u8; 4] = [0x05, 0x07, 0x00, 0x00];

/// The operations interfaces of the `ops` image: the telemetry record of the cycle, and a checkpoint
/// saved and restored (in this frame; a flight build keeps it in a RAM region that survives reset).
#[cfg(feature = "ops")]
#[inline(never)]
fn flight_ops(out: &adcs_core::app::FswOutput<f32>, state: &mut adcs_core::app::FswState<f32>) {
    use adcs_core::app::{checkpoint, telemetry};
    let mut tm = [0_u8; telemetry::TM_LEN];
    telemetry::TmRecord::from_cycle(out, state).encode(&mut tm);
    core::hint::black_box(&tm);
    let mut img = [0_u8; checkpoint::CHECKPOINT_LEN];
    checkpoint::save(state, &mut img);
    core::hint::black_box(checkpoint::restore(core::hint::black_box(&img[..]), state));
}

/// The flight image's orbit source (its own frame, not stacked on `app::step`'s).
#[cfg(feature = "flight-image")]
#[inline(never)]
fn flight_orbit(
    orbit: &adcs_core::models::sgp4_near_earth::Sgp4,
    epoch: Epoch,
) -> Option<(Vector3<f32>, Vector3<f32>)> {
    orbit.position_velocity_i::<f32>(epoch)
}

/// Builds the flight image's configuration, state and orbit source into static RAM (once; `None` on a
/// second call or a setup failure). Each piece is built in a frame of its own, as a boot sequence would.
#[cfg(feature = "flight-image")]
#[allow(clippy::type_complexity)]
fn flight_init() -> Option<(
    &'static adcs_core::app::FswConfig<f32>,
    &'static mut adcs_core::app::FswState<f32>,
    &'static adcs_core::app::FswInput<f32>,
    &'static adcs_core::models::sgp4_near_earth::Sgp4,
)> {
    let orbit = flight_init_orbit()?;
    let (cfg, input) = flight_init_config()?;
    let state = flight_init_state()?;
    Some((cfg, state, input, orbit))
}

/// Parses the TLE and initialises SGP4 into static RAM.
#[cfg(feature = "flight-image")]
#[inline(never)]
fn flight_init_orbit() -> Option<&'static adcs_core::models::sgp4_near_earth::Sgp4> {
    use adcs_core::models::sgp4_near_earth::Sgp4;
    let (l1, l2) = li::TLES.first()?;
    let tle = Tle::parse(core::hint::black_box(l1), core::hint::black_box(l2)).ok()?;
    let orbit = Sgp4::new(&tle).ok()?;
    let r: &'static mut Sgp4 = cortex_m::singleton!(: Sgp4 = orbit)?;
    Some(r)
}

/// Validates the configuration (and builds the nominal sensor input) into static RAM.
#[cfg(feature = "flight-image")]
#[inline(never)]
fn flight_init_config() -> Option<(
    &'static adcs_core::app::FswConfig<f32>,
    &'static adcs_core::app::FswInput<f32>,
)> {
    type Statics = (
        adcs_core::app::FswConfig<f32>,
        adcs_core::app::FswInput<f32>,
    );
    let (cfg, input, _, _) = cycle_inputs::<f32>()?;
    let r: &'static mut Statics = cortex_m::singleton!(: Statics = (cfg, input))?;
    let (c, i) = r;
    Some((c, i))
}

/// The flight state at start-up, in static RAM.
#[cfg(feature = "flight-image")]
#[inline(never)]
fn flight_init_state() -> Option<&'static mut adcs_core::app::FswState<f32>> {
    cortex_m::singleton!(: adcs_core::app::FswState<f32> = adcs_core::app::FswState::default())
}

/// Configuration, initialised state, nominal input and the two gyro readings of [`cycle`] (untimed): the
/// MEKF is initialised by 20 cycles on the nominal input.
#[allow(clippy::type_complexity)]
fn cycle_setup<T: Scalar>() -> Option<(
    adcs_core::app::FswConfig<T>,
    adcs_core::app::FswState<T>,
    adcs_core::app::FswInput<T>,
    Vector3<T>,
    Vector3<T>,
)> {
    let (cfg, input, gyro_pointing, gyro_tumble) = cycle_inputs::<T>()?;
    let mut st = adcs_core::app::FswState::default();
    // 70 cycles with ±1 nT and ±1 µrad/s of alternating "noise" (bit-identical samples would be frozen
    // sensors to their monitors): the MEKF initialised and the gyro monitor's witness warm (⌈3/0.05⌉ =
    // 60 samples), so that the timed cycles run every monitor's full test.
    for k in 0..70 {
        let s = T::lit(if k % 2 == 0 { 1.0 } else { -1.0 });
        let mut noisy = input;
        noisy.mag_b_t = input.mag_b_t.map(|b| b + Vector3::repeat(T::lit(1e-9) * s));
        noisy.gyro_b_rad_s = input
            .gyro_b_rad_s
            .map(|g| g + Vector3::repeat(T::lit(1e-6) * s));
        adcs_core::app::step(&cfg, &mut st, &noisy);
    }
    st.mekf.initialized.then_some(())?;
    (!st.mag_monitor.failed() && !st.gyro_monitor.failed()).then_some(())?;
    Some((cfg, st, input, gyro_pointing, gyro_tumble))
}

/// The flight parameters of the `ops` image, in flash: that image configures the cycle through the
/// validated table at boot, as a flight application does (`examples/flight_app.rs` likewise).
#[cfg(feature = "ops")]
static PARAMS: adcs_core::params::ParamTable = adcs_core::params::ParamTable::DEFAULT;

/// Configuration, nominal input (measurements consistent with the onboard models) and the gyro readings
/// while pointing and while tumbling, for [`cycle_setup`] and [`flight_init`].
#[allow(clippy::type_complexity)]
fn cycle_inputs<T: Scalar>() -> Option<(
    adcs_core::app::FswConfig<T>,
    adcs_core::app::FswInput<T>,
    Vector3<T>,
    Vector3<T>,
)> {
    use adcs_core::app;
    // The operations image boots as a flight application does, from the validated parameter table;
    // the memory-budget image and the timing probe take the same parameters built directly (the table's
    // boot code is outside the flash budget: see crates/adcs-fw-probe/README.md).
    #[cfg(feature = "ops")]
    let cfg = PARAMS.fsw_config::<T>().ok()?;
    #[cfg(not(feature = "ops"))]
    let cfg = app::FswConfig::new(app::example_params::<T>().ok()?).ok()?;
    let epoch = Epoch::from_seconds_since_j2000_utc(7.5e8).ok()?;
    let r_i: Vector3<T> = lit3(6.8e6, 0.0, 0.0);
    let [w, x, y, z] = li::Q_ATT;
    let q = adcs_core::math::quat::from_wxyz(T::lit(w), T::lit(x), T::lit(y), T::lit(z))?;
    // Measurements consistent with the onboard models at the start epoch.
    let (coeffs, _) = igrf::IgrfCoeffs::<T>::at(epoch);
    let rot_ie = frames::rot_i_e::<T>(epoch);
    let (b_e, _) = igrf::field_ecef_with(&coeffs, &lin3::mat_tr_vec(&rot_ie, &r_i), 10);
    let mag_b = q.inverse() * lin3::mat_vec(&rot_ie, &b_e);
    let sun_b = q.inverse() * sun::sun_j2000::<T>(epoch).u;
    let gyro_pointing = lit3(1e-4, -2e-4, 5e-5);
    // Coil currents not read in these cases (the rod monitor's step is timed on its own).
    let input = app::FswInput {
        mag_b_t: Some(mag_b),
        gyro_b_rad_s: Some(gyro_pointing),
        sun_b: Some(sun_b),
        r_i_m: Some(r_i),
        v_i_m_s: Some(lit3(0.0, 7.6e3, 0.0)),
        ..app::FswInput::empty(epoch)
    };
    Some((cfg, input, gyro_pointing, lit3(0.1, -0.05, 0.08)))
}
