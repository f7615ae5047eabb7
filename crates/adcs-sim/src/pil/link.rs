//! [`PilFsw`]: a flight software on the far side of a [`Transport`] (QEMU or a board), flown through
//! the [`FlightSoftware`] seam in lockstep: one `Input` frame out, one `Output` frame back per cycle,
//! no wall-clock coupling beyond the receive timeout. Every frame is checked (COBS, CRC, decoding,
//! sequence number); a bad or missing frame ends the run with the last frames in the error.

use super::transport::{RecvError, Transport};
use crate::fsw::{FlightIn, FlightOut, FlightSoftware, FswError, TargetCost};
use crate::run::RunError;
use crate::scenario::{InitialMode, Scenario};
use adcs_core::estimation::css::CSS_MAX_SENSORS;
use adcs_core::estimation::gyro_monitor::GyroFault;
use adcs_core::estimation::mag_monitor::MagFault;
use adcs_core::modes::Mode;
use adcs_core::params::crc32;
use adcs_link::{Body, Boot, Input, MAX_FRAME, MAX_RAW, Output, PROTOCOL_VERSION, Status};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::time::Duration;

/// Default wait for a firmware answer (`ADCS_PIL_TIMEOUT_S` overrides it): a cycle takes well under a
/// millisecond of QEMU's time, so this only ever expires on a hung or crashed firmware.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(10);

/// Largest `ADCS_PIL_TIMEOUT_S`, s (a day: longer is a hang, not a wait).
pub const MAX_TIMEOUT_S: f64 = 86_400.0;

/// The receive timeout: `ADCS_PIL_TIMEOUT_S` (seconds, in (0, [`MAX_TIMEOUT_S`]]) or, unset,
/// [`DEFAULT_TIMEOUT`]; any other value is an error naming the variable and the allowed range.
pub fn timeout_from_env() -> Result<Duration, String> {
    match std::env::var("ADCS_PIL_TIMEOUT_S") {
        Err(std::env::VarError::NotPresent) => Ok(DEFAULT_TIMEOUT),
        Err(std::env::VarError::NotUnicode(v)) => Err(format!(
            "ADCS_PIL_TIMEOUT_S = {v:?} is not a number; allowed: seconds in (0, {MAX_TIMEOUT_S}]"
        )),
        Ok(s) => parse_timeout(&s),
    }
}

/// [`timeout_from_env`] of the text `s`.
fn parse_timeout(s: &str) -> Result<Duration, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t > 0.0 && t <= MAX_TIMEOUT_S => Ok(Duration::from_secs_f64(t)),
        _ => Err(format!(
            "ADCS_PIL_TIMEOUT_S = {s:?}; allowed: seconds in (0, {MAX_TIMEOUT_S}]"
        )),
    }
}

fn hex(b: &[u8]) -> String {
    const SHOWN: usize = 48;
    let mut s: String = b.iter().take(SHOWN).map(|x| format!("{x:02x}")).collect();
    if b.len() > SHOWN {
        s.push_str(&format!("… ({} bytes)", b.len()));
    }
    if s.is_empty() { "(none)".to_owned() } else { s }
}

/// The firmware's cycle through a transport.
pub struct PilFsw {
    name: String,
    link: Box<dyn Transport>,
    timeout: Duration,
    tx_seq: u32,
    rx_seq: u32,
    last_sent: Vec<u8>,
    last_received: Vec<u8>,
    last_cost: Option<TargetCost>,
}

impl PilFsw {
    /// Boots the firmware on `link` with the scenario's flight configuration (the parameter table the
    /// host build is configured from) and waits for its acknowledgement.
    pub fn connect(
        name: String,
        link: Box<dyn Transport>,
        sc: &Scenario,
        orbit_rate_rad_s: f64,
        timeout: Duration,
    ) -> Result<Self, RunError> {
        let table = crate::fsw::param_table(sc, orbit_rate_rad_s)?.to_bytes();
        let initial_mode = match sc.fsw.initial_mode {
            InitialMode::Detumble => Mode::Detumble,
            InitialMode::SunPointing => Mode::SunPointing,
            InitialMode::TargetTracking => Mode::TargetTracking,
        } as u8;
        let mut me = Self {
            name,
            link,
            timeout,
            tx_seq: 0,
            rx_seq: 0,
            last_sent: Vec::new(),
            last_received: Vec::new(),
            last_cost: None,
        };
        let fail = |me: &mut Self, e: FswError| RunError::Fsw {
            name: me.name.clone(),
            t_s: 0.0,
            source: e,
        };
        let boot = Body::Boot(Boot {
            table: &table,
            css_noise: sc.sensors.css_noise,
            initial_mode,
        });
        if let Err(e) = me.send(&boot) {
            return Err(fail(&mut me, e));
        }
        // A Hello may come first (QEMU's reset); a board reset long before sends none.
        loop {
            let mut scratch = [0u8; MAX_RAW];
            let got = me.recv(&mut scratch, true).map(|(_, b)| match b {
                Body::Hello { version } => Some(Err(version)),
                Body::BootAck { table_crc } => Some(Ok(table_crc)),
                _ => None,
            });
            match got {
                Ok(Some(Err(version))) if version == PROTOCOL_VERSION => continue,
                Ok(Some(Err(version))) => {
                    let e = me.error(format!(
                        "firmware speaks protocol version {version}, the simulator {PROTOCOL_VERSION}"
                    ));
                    return Err(fail(&mut me, e));
                }
                Ok(Some(Ok(crc))) if crc == crc32(&table) => return Ok(me),
                Ok(Some(Ok(crc))) => {
                    let e = me.error(format!(
                        "firmware acknowledged a table with CRC {crc:#010x}, sent {:#010x}",
                        crc32(&table)
                    ));
                    return Err(fail(&mut me, e));
                }
                Ok(None) => {
                    let e = me.error("unexpected frame while booting".to_owned());
                    return Err(fail(&mut me, e));
                }
                Err(e) => return Err(fail(&mut me, e)),
            }
        }
    }

    fn error(&mut self, what: String) -> FswError {
        let diag = self.link.diagnostics();
        FswError {
            message: format!(
                "{what} ({}); last frame sent: {}; last frame received: {}{}",
                self.link.describe(),
                hex(&self.last_sent),
                hex(&self.last_received),
                if diag.is_empty() {
                    String::new()
                } else {
                    format!("; {diag}")
                }
            ),
        }
    }

    fn send(&mut self, body: &Body<'_>) -> Result<(), FswError> {
        let mut buf = [0u8; MAX_FRAME];
        let n = adcs_link::encode(self.tx_seq, body, &mut buf)
            .map_err(|e| self.error(format!("cannot encode frame: {e}")))?;
        self.last_sent = buf[..n].to_vec();
        self.tx_seq = self.tx_seq.wrapping_add(1);
        self.link
            .send(&buf[..n])
            .map_err(|e| self.error(format!("cannot send to the firmware: {e}")))
    }

    /// The next frame, checked; `sync` takes its sequence number as the start of the count.
    fn recv<'a>(
        &mut self,
        scratch: &'a mut [u8; MAX_RAW],
        sync: bool,
    ) -> Result<(u32, Body<'a>), FswError> {
        let frame = match self.link.recv(self.timeout) {
            Ok(f) => f,
            Err(RecvError::Timeout) => {
                return Err(self.error(format!(
                    "firmware did not answer within {:.1} s (hung or crashed)",
                    self.timeout.as_secs_f64()
                )));
            }
            Err(RecvError::Closed) => {
                return Err(self.error("firmware link closed (crashed or exited)".to_owned()));
            }
        };
        self.last_received = frame.clone();
        let (seq, body) = match adcs_link::decode(&frame, scratch) {
            Ok(x) => x,
            Err(e) => return Err(self.error(format!("bad frame from the firmware: {e}"))),
        };
        if !sync && seq != self.rx_seq {
            return Err(self.error(format!(
                "out-of-order frame from the firmware: sequence {seq}, expected {}",
                self.rx_seq
            )));
        }
        self.rx_seq = seq.wrapping_add(1);
        if let Body::Status(s) = body {
            return Err(self.refused(s));
        }
        Ok((seq, body))
    }

    fn refused(&mut self, s: Status) -> FswError {
        self.error(format!(
            "firmware refused frame {}: {:?} (detail {})",
            s.refused_seq, s.code, s.detail
        ))
    }

    /// The cycle's samples rounded to `f32` (`as f32`: what `BuiltinFsw`'s `f32` cycle does with them).
    fn input(i: &FlightIn<'_>) -> Input {
        let a = |v: &Vector3<f64>| [v.x as f32, v.y as f32, v.z as f32];
        let mut css = [0.0f32; CSS_MAX_SENSORS];
        for (slot, x) in css.iter_mut().zip(i.css_currents) {
            *slot = *x as f32;
        }
        Input {
            epoch_ns: i.epoch.ns_since_j2000_utc(),
            mag_b_t: a(&i.mag_b_t),
            gyro_b_rad_s: a(&i.gyro_b),
            css_currents: css,
            css_count: i.css_currents.len().min(CSS_MAX_SENSORS) as u8,
            r_i_m: a(&i.r_i),
            v_i_m_s: a(&i.v_i),
            truth: i
                .truth
                .map(|(q, w)| ([q.w as f32, q.i as f32, q.j as f32, q.k as f32], a(&w))),
            rods_failed: i.rods_failed,
            rod_current_a: i.rod_current_a.as_ref().map(a),
            sun_true_b: i.sun_true_b.as_ref().map(a),
        }
    }

    fn output(o: &Output) -> FlightOut {
        let v = |a: [f32; 3]| Vector3::new(f64::from(a[0]), f64::from(a[1]), f64::from(a[2]));
        let [w, x, y, z] = o.q_ib.map(f64::from);
        FlightOut {
            dipole_b_am2: v(o.dipole_b_am2),
            torque_b_nm: v(o.torque_b_nm),
            mode: Mode::from_u8(o.mode).unwrap_or(Mode::Safe),
            mode_word: o.mode_word,
            law_status: o.law_status,
            rods_failed: o.rods_failed,
            mag_fault: match o.mag_fault {
                0 => MagFault::None,
                1 => MagFault::Magnitude,
                _ => MagFault::Frozen,
            },
            gyro_fault: gyro_fault(o.gyro_fault),
            q_est: UnitQuaternion::new_normalize(Quaternion::new(w, x, y, z)),
            omega_est: v(o.omega_b_rad_s),
            bias_est: v(o.bias_b_rad_s),
            sigma_att: v(o.sigma_att_rad),
            attitude_valid: o.attitude_valid,
            sun_b_meas: o.sun_b.map(v),
        }
    }
}

/// The gyro verdict of its `u8` code (`GyroFault as u8`).
fn gyro_fault(code: u8) -> GyroFault {
    [
        GyroFault::None,
        GyroFault::Inconsistent,
        GyroFault::Frozen,
        GyroFault::Silent,
    ]
    .into_iter()
    .find(|g| *g as u8 == code)
    .unwrap_or(GyroFault::Silent)
}

impl FlightSoftware for PilFsw {
    fn name(&self) -> &str {
        &self.name
    }

    fn step(&mut self, i: &FlightIn<'_>) -> Result<FlightOut, FswError> {
        self.send(&Body::Input(Self::input(i)))?;
        let mut scratch = [0u8; MAX_RAW];
        let out = match self.recv(&mut scratch, false)? {
            (_, Body::Output(o)) => o,
            (_, other) => {
                let what = format!("unexpected frame from the firmware: {other:?}");
                return Err(self.error(what));
            }
        };
        self.last_cost = Some(TargetCost {
            instructions: out.instructions,
            stack_hwm_bytes: out.stack_hwm_bytes,
        });
        Ok(Self::output(&out))
    }

    fn target_cost(&self) -> Option<TargetCost> {
        self.last_cost
    }

    /// The firmware flies the built-in cycle, whose laws report their torque demand.
    fn torque_is_demand(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_timeout_outside_its_range_is_refused_naming_the_variable() {
        assert_eq!(parse_timeout("2.5"), Ok(Duration::from_millis(2500)));
        assert_eq!(parse_timeout("86400"), Ok(Duration::from_secs(86_400)));
        // 1e30 s would overflow `Duration` (a panic): refused like the rest.
        for bad in ["0", "-5", "abc", "", "nan", "inf", "1e30", "86400.5"] {
            let e = parse_timeout(bad).unwrap_err();
            assert!(
                e.contains("ADCS_PIL_TIMEOUT_S") && e.contains("allowed"),
                "{bad}: {e}"
            );
        }
    }
    use crate::scenario::Source;
    use std::collections::VecDeque;

    /// A transport replaying scripted answers (encoded frames, or nothing: a timeout).
    struct Scripted {
        answers: VecDeque<Option<Vec<u8>>>,
    }

    impl Transport for Scripted {
        fn describe(&self) -> String {
            "scripted".into()
        }
        fn send(&mut self, _: &[u8]) -> std::io::Result<()> {
            Ok(())
        }
        fn recv(&mut self, _: Duration) -> Result<Vec<u8>, RecvError> {
            match self.answers.pop_front() {
                Some(Some(f)) => Ok(f),
                Some(None) => Err(RecvError::Timeout),
                None => Err(RecvError::Closed),
            }
        }
    }

    fn frame(seq: u32, body: &Body<'_>) -> Vec<u8> {
        let mut b = [0u8; MAX_FRAME];
        let n = adcs_link::encode(seq, body, &mut b).unwrap();
        b[..n - 1].to_vec()
    }

    fn scenario() -> (Scenario, f64, u32) {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios/detumble-3u.toml");
        let sc = Scenario::load(&Source::from_path(&p).unwrap()).unwrap();
        let n = crate::initial::Initial::from_scenario(&sc).unwrap().n_orb;
        let crc = crc32(&crate::fsw::param_table(&sc, n).unwrap().to_bytes());
        (sc, n, crc)
    }

    fn connect(answers: Vec<Option<Vec<u8>>>) -> Result<PilFsw, String> {
        let (sc, n, _) = scenario();
        let t = Scripted {
            answers: answers.into(),
        };
        PilFsw::connect("fw".into(), Box::new(t), &sc, n, Duration::from_millis(10))
            .map_err(|e| e.to_string())
    }

    #[test]
    fn boots_on_the_matching_acknowledgement_only() {
        let (_, _, crc) = scenario();
        let hello = frame(
            0,
            &Body::Hello {
                version: PROTOCOL_VERSION,
            },
        );
        assert!(
            connect(vec![
                Some(hello.clone()),
                Some(frame(1, &Body::BootAck { table_crc: crc }))
            ])
            .is_ok()
        );
        let e = connect(vec![Some(frame(0, &Body::BootAck { table_crc: crc ^ 1 }))])
            .err()
            .unwrap();
        assert!(e.contains("acknowledged a table with CRC"), "{e}");
        let e = connect(vec![Some(frame(0, &Body::Hello { version: 99 }))])
            .err()
            .unwrap();
        assert!(e.contains("protocol version 99"), "{e}");
    }

    #[test]
    fn bad_missing_out_of_order_and_refusing_frames_end_the_run_with_the_frames() {
        let (_, _, crc) = scenario();
        let ack = frame(5, &Body::BootAck { table_crc: crc });
        let mut corrupt = frame(6, &Body::BootAck { table_crc: 1 });
        corrupt[3] ^= 0x10;
        let status = frame(
            6,
            &Body::Status(Status {
                code: adcs_link::StatusCode::Crc,
                refused_seq: 1,
                detail: 0,
            }),
        );
        let cases: [(Option<Vec<u8>>, &str); 5] = [
            (Some(corrupt), "bad frame from the firmware"),
            (Some(vec![1, 2]), "bad frame from the firmware"),
            (None, "did not answer within"),
            (
                Some(frame(9, &Body::BootAck { table_crc: crc })),
                "out-of-order frame",
            ),
            (Some(status), "firmware refused frame 1: Crc"),
        ];
        let input = FlightIn {
            t_s: 0.0,
            epoch: adcs_core::models::time::Epoch::J2000_UTC,
            mag_b_t: Vector3::zeros(),
            gyro_b: Vector3::zeros(),
            css_currents: &[0.0; 6],
            r_i: Vector3::new(7e6, 0.0, 0.0),
            v_i: Vector3::new(0.0, 7.5e3, 0.0),
            truth: None,
            rods_failed: [false; 3],
            rod_current_a: None,
            sun_true_b: None,
        };
        for (answer, expected) in cases {
            let mut fw = connect(vec![Some(ack.clone()), answer]).unwrap();
            let e = fw.step(&input).err().unwrap().message;
            assert!(e.contains(expected), "{expected}: {e}");
            assert!(
                e.contains("last frame sent: ") && !e.contains("last frame sent: (none)"),
                "{e}"
            );
        }
        // The link closing (a QEMU that exited) is its own message.
        let mut fw = connect(vec![Some(ack)]).unwrap();
        assert!(
            fw.step(&input)
                .err()
                .unwrap()
                .message
                .contains("link closed")
        );
    }

    #[test]
    fn fsw_choice_parses_and_refuses_with_the_allowed_values() {
        assert_eq!(
            "qemu".parse::<super::super::FswChoice>(),
            Ok(super::super::FswChoice::Qemu)
        );
        assert_eq!(
            "serial:/dev/pts/3".parse::<super::super::FswChoice>(),
            Ok(super::super::FswChoice::Serial("/dev/pts/3".into()))
        );
        let e = "serial:".parse::<super::super::FswChoice>().unwrap_err();
        assert!(e.contains("allowed: host, qemu or serial:PATH"), "{e}");
    }
}
