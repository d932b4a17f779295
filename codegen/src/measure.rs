//! Measuring the generated arithmetic against the core's f64 evaluation.
//!
//! * eval: on a dense grid over the input ranges (about 20,000 points, ≥ 2 per input,
//!   both ends included), |emulated f32 output − core f64 output at the same inputs|.
//!   The emulation is the shipped Rust runtime for Rust and the same code over libm for C.
//! * lut: on points strictly inside the cells (fractions (k + ½)/q of every cell, q chosen
//!   for about 200,000 points; seeded uniform points when the grid has more cells than
//!   that), the largest interpolation error, reported with a 10 % margin.

use crate::rt;
use crate::spec::Reference;
use crate::tables::{EvalTables, LutTable};
use crate::Lang;

const EVAL_PROBES: f64 = 20_000.0;
const LUT_PROBES: usize = 200_000;

fn axis(lo: f32, hi: f32, k: usize, count: usize) -> f32 {
    if count == 1 {
        return 0.5 * (lo + hi);
    }
    let v = lo as f64 + (hi as f64 - lo as f64) * k as f64 / (count - 1) as f64;
    (v as f32).clamp(lo, hi)
}

/// (max |error|, probe count) of the eval variant with input ranges [lo, hi].
pub fn eval_error(
    reference: Reference,
    t: &EvalTables,
    lo: &[f32],
    hi: &[f32],
    lang: Lang,
) -> (f64, usize) {
    let n = lo.len();
    let per = (EVAL_PROBES.powf(1.0 / n as f64).floor() as usize).clamp(2, 201);
    let total = per.pow(n as u32);
    let (mut x, mut mu) = (vec![0.0f32; n], vec![0.0f32; t.mf_kind.len()]);
    let mut inp = vec![0.0f32; n];
    let mut inp64 = vec![0.0f64; n];
    let approx = rt::approx::fis_tables(t, lo, hi);
    let libm = rt::libm::fis_tables(t, lo, hi);
    let mut worst = 0.0f64;
    for idx in 0..total {
        let mut rest = idx;
        for i in (0..n).rev() {
            inp[i] = axis(lo[i], hi[i], rest % per, per);
            inp64[i] = inp[i] as f64;
            rest /= per;
        }
        let got = match lang {
            Lang::Rust => rt::approx::eval_fis(&approx, &inp, &mut x, &mut mu),
            Lang::C => rt::libm::eval_fis(&libm, &inp, &mut x, &mut mu),
        };
        worst = worst.max((got as f64 - reference(&inp64)).abs());
    }
    (worst, total)
}

/// (bound, probe count) of a table against the core.
pub fn lut_error_of(reference: Reference, t: &LutTable, lo: &[f32], hi: &[f32]) -> (f64, usize) {
    let n = lo.len();
    let cells: Vec<usize> = t.size.iter().map(|&s| s as usize - 1).collect();
    let n_cells = cells
        .iter()
        .try_fold(1usize, |a, &c| a.checked_mul(c))
        .unwrap_or(usize::MAX);
    let view = rt::approx::lut_tables(t, lo, hi);
    let (mut cell, mut frac) = (vec![0usize; n], vec![0.0f32; n]);
    let mut inp = vec![0.0f32; n];
    let mut inp64 = vec![0.0f64; n];
    let mut worst = 0.0f64;
    let mut probe = |inp: &[f32], inp64: &mut [f64]| {
        for i in 0..n {
            inp64[i] = inp[i] as f64;
        }
        let got = rt::approx::eval_lut(&view, inp, &mut cell, &mut frac) as f64;
        worst = worst.max((got - reference(inp64)).abs());
    };
    let count;
    if n_cells <= LUT_PROBES {
        let q = ((LUT_PROBES as f64 / n_cells as f64)
            .powf(1.0 / n as f64)
            .floor() as usize)
            .max(1);
        let per: Vec<usize> = cells.iter().map(|c| c * q).collect();
        count = per.iter().product::<usize>();
        for idx in 0..count {
            let mut rest = idx;
            for i in (0..n).rev() {
                let k = rest % per[i];
                rest /= per[i];
                let f = (k as f64 + 0.5) / per[i] as f64;
                inp[i] =
                    ((lo[i] as f64 + (hi[i] as f64 - lo[i] as f64) * f) as f32).clamp(lo[i], hi[i]);
            }
            probe(&inp, &mut inp64);
        }
    } else {
        // A fixed-seed 64-bit LCG (Knuth's MMIX constants): deterministic probes.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        count = LUT_PROBES;
        for _ in 0..count {
            for i in 0..n {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                let f = (state >> 11) as f64 / (1u64 << 53) as f64;
                inp[i] =
                    ((lo[i] as f64 + (hi[i] as f64 - lo[i] as f64) * f) as f32).clamp(lo[i], hi[i]);
            }
            probe(&inp, &mut inp64);
        }
    }
    (worst * 1.1, count)
}
