//! SysTick time base and the batch measurement (method and error in the crate docs).

use core::hint::black_box;
use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::exception;

/// Calls per timed batch. The SysTick granularity (one tick, 40 instructions) at both ends of a batch
/// and of its empty-loop twin gives at most ±80 instructions per batch pair, i.e. ±0.08 per call.
pub const CALLS: u32 = 1000;

/// Instructions a batch of an expensive step should take at least (see [`calls_for`]): 10 million, so
/// a batch of `n` calls has a granularity error of ±80 / n instructions per call, i.e. at most
/// ±8e-6 of the step's own cost.
const BATCH_INSNS: u64 = 10_000_000;

/// Fewest calls per batch of an expensive step.
const MIN_CALLS: u32 = 10;

/// Instructions per SysTick tick under `-icount shift=0` (1 ns per instruction) with the 25 MHz core
/// clock of QEMU's MPS2 AN386 model (40 ns per tick); checked at start-up by [`calibrate`].
pub const INSNS_PER_TICK: u64 = 40;

/// Largest input set a step may have.
pub const MAX_INPUTS: usize = 16;

/// SysTick reload: the full 24-bit range, so a period is 2^24 ticks (about 0.67 s of virtual time).
const RELOAD: u32 = 0x00FF_FFFF;
const PERIOD: u64 = RELOAD as u64 + 1;

/// SysTick periods completed since [`start`]; incremented by the SysTick exception.
static WRAPS: AtomicU32 = AtomicU32::new(0);

#[exception]
fn SysTick() {
    WRAPS.fetch_add(1, Ordering::Relaxed);
}

/// Starts SysTick on the core clock, free-running with a wrap interrupt.
pub fn start(mut syst: SYST) {
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(RELOAD);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
}

/// Ticks since [`start`].
///
/// The wrap exception is raised on the 1 → 0 transition of the down-counter, so while the counter reads 0
/// the wrap count is already one ahead; that tick is skipped (waited out). A wrap between the two reads
/// of the count is detected and the read repeated; it cannot happen twice within one period.
#[inline(never)]
pub fn now() -> u64 {
    let mut ticks = 0;
    for _ in 0..4 {
        let before = WRAPS.load(Ordering::Acquire);
        let value = SYST::get_current();
        let after = WRAPS.load(Ordering::Acquire);
        if before == after && value != 0 {
            return u64::from(before) * PERIOD + u64::from(RELOAD - value);
        }
        ticks = u64::from(after) * PERIOD;
    }
    ticks
}

/// Ticks taken by [`CALLS`] calls of `f(input)`, each through the vtable (so the call cannot be inlined
/// or hoisted out of the loop).
#[inline(never)]
fn batch(f: &dyn Fn(usize), input: usize, calls: u32) -> u64 {
    let f = black_box(f);
    let t0 = now();
    for _ in 0..calls {
        f(black_box(input));
    }
    now().wrapping_sub(t0)
}

/// Per-step statistics over an input set, in instructions per call.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    /// Number of inputs measured.
    pub inputs: u32,
    /// Cheapest input.
    pub min: u32,
    /// Median over the inputs (mean of the two middle values for an even count, rounded down).
    pub median: u32,
    /// Most expensive input.
    pub max: u32,
    /// Per-input counts, in input-set order (the first `inputs` entries are used).
    pub each: [u32; MAX_INPUTS],
}

/// Calls per batch for a step that costs about `insns_per_call` (from one untimed-quality call):
/// [`CALLS`] for ordinary steps, fewer for steps above 10 000 instructions so that a batch stays near
/// [`BATCH_INSNS`] (a double-precision IGRF evaluation costs millions of instructions, and QEMU's run
/// time is bounded), never fewer than [`MIN_CALLS`]. The error bound per call is then ±80 / calls.
fn calls_for(insns_per_call: u64) -> u32 {
    if insns_per_call <= BATCH_INSNS / u64::from(CALLS) {
        return CALLS;
    }
    let n = BATCH_INSNS / insns_per_call.max(1);
    u32::try_from(n).unwrap_or(CALLS).clamp(MIN_CALLS, CALLS)
}

impl Stats {
    /// The same statistics per repetition, for a timed call that repeats a step `n` times (rounded to
    /// nearest; `n = 0` is taken as 1).
    pub fn divided(self, n: u32) -> Self {
        let n = n.max(1);
        let d = |x: u32| (x + n / 2) / n;
        Self {
            inputs: self.inputs,
            min: d(self.min),
            median: d(self.median),
            max: d(self.max),
            each: self.each.map(d),
        }
    }
}

/// Times `f` on every input: for each, a batch of [`CALLS`] calls (fewer for expensive steps, see
/// [`calls_for`]) minus the same batch of an empty closure that only fetches and black-boxes the input,
/// converted to instructions and divided by the number of calls (rounded to nearest). The result of `f` is passed through `black_box`, so the few stores that
/// write it out are counted as part of the step.
pub fn time<I, O>(inputs: &[I], f: impl Fn(&I) -> O) -> Stats {
    let step = |i: usize| {
        if let Some(x) = inputs.get(i) {
            // The result stays where the step wrote it: `black_box(&r)` makes it observable without the
            // extra copy `black_box(r)` would add (for the MEKF's 6×6 covariance ~1 200 instructions,
            // byte by byte, the copy being unaligned).
            let r = f(black_box(x));
            black_box(&r);
        }
    };
    let empty = |i: usize| {
        if let Some(x) = inputs.get(i) {
            black_box(black_box(x));
        }
    };
    let mut counts = [0_u32; MAX_INPUTS];
    let n = inputs.len().min(MAX_INPUTS);
    for (i, count) in counts.iter_mut().enumerate().take(n) {
        // One call (plus warm-up) to size the batch: ±80 instructions is ample for that.
        let calls = calls_for(batch(&step, i, 1) * INSNS_PER_TICK);
        let t_step = batch(&step, i, calls);
        let t_empty = batch(&empty, i, calls);
        *count = per_call(t_step.saturating_sub(t_empty), calls);
    }
    match counts.get(..n) {
        Some(c) if !c.is_empty() => Stats {
            each: counts,
            ..summarize(c)
        },
        _ => Stats::default(),
    }
}

/// Instructions per call for a batch of `calls` calls that took `ticks` (rounded to nearest).
fn per_call(ticks: u64, calls: u32) -> u32 {
    let calls = u64::from(calls.max(1));
    let insns = (ticks * INSNS_PER_TICK + calls / 2) / calls;
    u32::try_from(insns).unwrap_or(u32::MAX)
}

/// Instructions per call of the empty closure: the loop, the indirect call and the input fetch that
/// [`time`] subtracts (printed for reference).
pub fn empty_call_cost() -> u32 {
    let empty = |i: usize| {
        black_box(i);
    };
    per_call(batch(&empty, 0, CALLS), CALLS)
}

/// Measures an assembly loop of exactly `2 · iterations` instructions (`subs` + `bne`) and returns its
/// length in ticks, to check [`INSNS_PER_TICK`] against the model.
#[allow(unsafe_code)]
pub fn calibrate(iterations: u32) -> u64 {
    let t0 = now();
    // SAFETY: a register-only countdown loop; touches no memory and no stack, only the flags.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {n}, {n}, #1",
            "bne 2b",
            n = inout(reg) iterations => _,
            options(nomem, nostack),
        );
    }
    now().wrapping_sub(t0)
}

/// Min, median and max of a non-empty slice without sorting: the `k`-th smallest value is the one with at
/// most `k` values below it and more than `k` at or below it.
fn summarize(c: &[u32]) -> Stats {
    let kth = |k: usize| {
        c.iter()
            .copied()
            .find(|&v| {
                let below = c.iter().filter(|&&x| x < v).count();
                let at_or_below = c.iter().filter(|&&x| x <= v).count();
                below <= k && k < at_or_below
            })
            .unwrap_or(0)
    };
    let n = c.len();
    let (lo, hi) = (kth((n - 1) / 2), kth(n / 2));
    Stats {
        inputs: u32::try_from(n).unwrap_or(u32::MAX),
        min: c.iter().copied().min().unwrap_or(0),
        median: lo / 2 + hi / 2 + (lo % 2 + hi % 2) / 2,
        max: c.iter().copied().max().unwrap_or(0),
        each: [0; MAX_INPUTS],
    }
}
