//! Processor in the loop against software in the loop, cycle by cycle: [`Recorder`] keeps every
//! [`FlightOut`] a flight software returns (and its target cost), [`first_divergence`] finds the first
//! cycle and field where two runs' outputs differ in a single bit.

use crate::fsw::{FlightIn, FlightOut, FlightSoftware, FswError, TargetCost};

/// A flight software that records what it returns.
pub struct Recorder<'a> {
    inner: &'a mut dyn FlightSoftware,
    /// Every cycle's output, in order.
    pub outputs: Vec<FlightOut>,
    /// Every cycle's cost on the target, when the inner flight software reports one.
    pub costs: Vec<TargetCost>,
}

impl<'a> Recorder<'a> {
    /// Records `inner`.
    pub fn new(inner: &'a mut dyn FlightSoftware) -> Self {
        Self {
            inner,
            outputs: Vec::new(),
            costs: Vec::new(),
        }
    }
}

impl FlightSoftware for Recorder<'_> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn step(&mut self, input: &FlightIn<'_>) -> Result<FlightOut, FswError> {
        let out = self.inner.step(input)?;
        self.outputs.push(out);
        if let Some(c) = self.inner.target_cost() {
            self.costs.push(c);
        }
        Ok(out)
    }

    fn target_cost(&self) -> Option<TargetCost> {
        self.inner.target_cost()
    }

    fn torque_is_demand(&self) -> bool {
        self.inner.torque_is_demand()
    }
}

/// Every field of an output as bit patterns, with its name (the `f64`s hold exact `f32` values).
fn fields(o: &FlightOut) -> Vec<(&'static str, u64)> {
    let mut v = Vec::with_capacity(40);
    let mut v3 = |name: &'static str, x: &nalgebra::Vector3<f64>| {
        for c in x.iter() {
            v.push((name, c.to_bits()));
        }
    };
    v3("dipole_b_am2", &o.dipole_b_am2);
    v3("torque_b_nm", &o.torque_b_nm);
    v3("omega_est", &o.omega_est);
    v3("bias_est", &o.bias_est);
    v3("sigma_att", &o.sigma_att);
    if let Some(s) = &o.sun_b_meas {
        v3("sun_b_meas", s);
    }
    for c in o.q_est.coords.iter() {
        v.push(("q_est", c.to_bits()));
    }
    v.push(("sun_b_meas present", u64::from(o.sun_b_meas.is_some())));
    v.push(("mode", o.mode as u64));
    v.push(("mode_word", u64::from(o.mode_word)));
    v.push(("law_status", u64::from(o.law_status)));
    v.push(("mag_fault", o.mag_fault as u64));
    v.push(("gyro_fault", o.gyro_fault as u64));
    v.push(("attitude_valid", u64::from(o.attitude_valid)));
    for r in o.rods_failed {
        v.push(("rods_failed", u64::from(r)));
    }
    v
}

/// The first cycle (from 0) and field where `a` and `b` differ bit for bit, or where one run has a
/// cycle the other lacks (field `"cycle count"`); `None` when they are identical.
pub fn first_divergence(a: &[FlightOut], b: &[FlightOut]) -> Option<(usize, &'static str)> {
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let (fx, fy) = (fields(x), fields(y));
        if fx.len() != fy.len() {
            return Some((k, "sun_b_meas present"));
        }
        if let Some(((name, _), _)) = fx.iter().zip(&fy).find(|(p, q)| p.1 != q.1) {
            return Some((k, name));
        }
    }
    (a.len() != b.len()).then_some((a.len().min(b.len()), "cycle count"))
}

/// Median and maximum of `x` (`(0, 0)` when empty).
pub fn median_max(x: impl Iterator<Item = u32>) -> (u32, u32) {
    let mut v: Vec<u32> = x.collect();
    v.sort_unstable();
    (
        v.get(v.len() / 2).copied().unwrap_or(0),
        v.last().copied().unwrap_or(0),
    )
}

/// One scenario flown twice, on the host's `f32` cycle and on the firmware, with the outcome of each.
pub struct Equivalence {
    /// Cycles flown by each.
    pub cycles: (usize, usize),
    /// [`first_divergence`] of the two runs.
    pub divergence: Option<(usize, &'static str)>,
    /// The host run's summary.
    pub sil: crate::summary::Summary,
    /// The firmware run's summary.
    pub pil: crate::summary::Summary,
    /// Median and maximum instructions per cycle on the target.
    pub instructions_median_max: (u32, u32),
    /// Largest stack high-water mark reported, bytes.
    pub stack_hwm_bytes: u32,
}

/// Flies `sc` (validated, `fsw.scalar = "f32"`) for `duration_s` on the host build and on `target`
/// (QEMU or a serial port), recording every flight output.
pub fn equivalence(
    sc: &crate::scenario::Scenario,
    duration_s: f64,
    target: &super::FswChoice,
) -> Result<Equivalence, crate::run::RunError> {
    equivalence_logged(sc, duration_s, target, None)
}

/// [`equivalence`], the firmware run logged to `pil_log` when given (its MCAP carries `/fsw/target`).
pub fn equivalence_logged(
    sc: &crate::scenario::Scenario,
    duration_s: f64,
    target: &super::FswChoice,
    pil_log: Option<std::path::PathBuf>,
) -> Result<Equivalence, crate::run::RunError> {
    let opts = crate::run::RunOptions {
        duration_s: Some(duration_s),
        ..Default::default()
    };
    let pil_opts = crate::run::RunOptions {
        out: pil_log,
        ..opts.clone()
    };
    let n_orb = crate::initial::Initial::from_scenario(sc)?.n_orb;
    let mut host = crate::fsw::BuiltinFsw::new(sc, n_orb)?;
    let mut rec_sil = Recorder::new(&mut host);
    let sil = crate::run::run_with(sc, &opts, &mut rec_sil)?.summary;
    let mut fw = super::flight_software(sc, target, n_orb)?;
    let mut rec_pil = Recorder::new(fw.as_mut());
    let pil = crate::run::run_with(sc, &pil_opts, &mut rec_pil)?.summary;
    Ok(Equivalence {
        cycles: (rec_sil.outputs.len(), rec_pil.outputs.len()),
        divergence: first_divergence(&rec_sil.outputs, &rec_pil.outputs),
        sil,
        pil,
        instructions_median_max: median_max(rec_pil.costs.iter().map(|c| c.instructions)),
        stack_hwm_bytes: rec_pil
            .costs
            .iter()
            .map(|c| c.stack_hwm_bytes)
            .max()
            .unwrap_or(0),
    })
}
