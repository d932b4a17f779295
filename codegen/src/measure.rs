//! Measuring the generated arithmetic against the core's f64 evaluation.
//!
//! * eval: on a dense grid over the input ranges (about 20,000 points, ≥ 2 per input,
//!   both ends included) and at each MF parameter inside its range (± a few ulps and
//!   fractions of a grid step, against a coarser grid of the other inputs),
//!   |emulated f32 output − core f64 output at the same inputs| (seeded uniform points
//!   instead of grids where a grid would exceed its budget, from 15 inputs).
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

/// Coordinates on input `i` where f32 arithmetic errs most: each MF parameter inside the
/// range (centres, breakpoints, the edges of steep flanks), a few ulps and small fractions
/// of a grid step either side. A uniform grid alone steps over a flank narrower than its
/// spacing, where the f32 rounding of the parameter itself moves the output most.
fn feature_points(t: &EvalTables, i: usize, lo: f32, hi: f32, step: f32) -> Vec<f32> {
    let mut v = Vec::new();
    for (k, p) in t.mf_params.iter().enumerate() {
        if t.mf_input[k] as usize != i {
            continue;
        }
        for &f in p {
            if !(f > lo && f < hi) {
                continue;
            }
            v.push(f);
            for d in [1u32, 4, 16, 64] {
                v.push(f32::from_bits(f.to_bits().wrapping_add(d)));
                v.push(f32::from_bits(f.to_bits().wrapping_sub(d)));
            }
            for frac in [0.01f32, 0.1, 0.3] {
                v.push(f + frac * step);
                v.push(f - frac * step);
            }
        }
    }
    v.retain(|x| x.is_finite() && *x >= lo && *x <= hi);
    v.sort_by(f32::total_cmp);
    v.dedup();
    // At most 256 per input, evenly thinned.
    if v.len() > 256 {
        let stride = v.len().div_ceil(256);
        v = v.into_iter().step_by(stride).collect();
    }
    v
}

/// (max |error| per output, probe count) of the eval variant with input ranges
/// [lo, hi]: a uniform grid of about 20,000 points, then each input's feature points
/// against a coarser grid of the others.
pub fn eval_error(
    reference: Reference,
    t: &EvalTables,
    lo: &[f32],
    hi: &[f32],
    lang: Lang,
) -> (Vec<f64>, usize) {
    let n = lo.len();
    let m = t.n_outputs;
    let per = (EVAL_PROBES.powf(1.0 / n as f64).floor() as usize).clamp(2, 201);
    let mut scratch = rt::Scratch::new(t, n);
    let mut inp64 = vec![0.0f64; n];
    let mut want = vec![0.0f64; m];
    let approx = rt::approx::fis_tables(t, lo, hi);
    let libm = rt::libm::fis_tables(t, lo, hi);
    let mut worst = vec![0.0f64; m];
    let mut count = 0usize;
    let mut probe = |inp: &[f32]| {
        for i in 0..n {
            inp64[i] = inp[i] as f64;
        }
        match lang {
            Lang::Rust => rt::approx::eval_fis(&approx, inp, &mut scratch),
            Lang::C => rt::libm::eval_fis(&libm, inp, &mut scratch),
        };
        reference(&inp64, &mut want);
        for o in 0..m {
            worst[o] = worst[o].max((scratch.out[o] as f64 - want[o]).abs());
        }
        count += 1;
    };
    let grid = |per: usize| -> Vec<Vec<f32>> {
        (0..n)
            .map(|i| (0..per).map(|k| axis(lo[i], hi[i], k, per)).collect())
            .collect()
    };
    let mut rng = Lcg::new();
    let mut inp = vec![0.0f32; n];
    // Grids while they stay near their budget; seeded points beyond (2¹⁵ corners of a
    // 15-input grid already exceed it).
    let fits = |per: usize, dims: usize, budget: f64| (per as f64).powi(dims as i32) <= budget;
    if fits(per, n, 2.0 * EVAL_PROBES) {
        for_each_point(&grid(per), &mut inp, &mut probe);
    } else {
        for _ in 0..EVAL_PROBES as usize {
            rng.point(lo, hi, &mut inp);
            probe(&inp);
        }
    }
    // Feature points against a grid of about 2,000 points of the others, or 16 seeded
    // points of the others each when that grid would be too large.
    let coarse = if n > 1 {
        (2000f64.powf(1.0 / (n - 1) as f64).floor() as usize).clamp(2, 33)
    } else {
        1
    };
    for i in 0..n {
        let step = (hi[i] - lo[i]) / (per.max(2) - 1) as f32;
        let features = feature_points(t, i, lo[i], hi[i], step);
        if features.is_empty() {
            continue;
        }
        if fits(coarse, n - 1, 4000.0) {
            let mut axes = grid(coarse);
            axes[i] = features;
            for_each_point(&axes, &mut inp, &mut probe);
        } else {
            for &f in &features {
                for _ in 0..16 {
                    rng.point(lo, hi, &mut inp);
                    inp[i] = f;
                    probe(&inp);
                }
            }
        }
    }
    (worst, count)
}

/// Per output, the share of a uniform grid of about 20,000 points over the input box
/// (both ends of each range included) where `reference` leaves the output's range.
pub fn out_of_range_share(fis: &crate::spec::SystemSpec, reference: Reference) -> Vec<f64> {
    let n = fis.n_inputs();
    let m = fis.n_outputs();
    let per = (EVAL_PROBES.powf(1.0 / n as f64).floor() as usize).clamp(2, 201);
    let total = per
        .checked_pow(n as u32)
        .filter(|t| *t as f64 <= 2.0 * EVAL_PROBES);
    let mut out = vec![0usize; m];
    let mut x = vec![0.0f64; n];
    let mut y = vec![0.0f64; m];
    let mut probe = |x: &[f64], y: &mut [f64], out: &mut [usize]| {
        reference(x, y);
        for (j, o) in fis.outputs.iter().enumerate() {
            if !(y[j] >= o.range[0] && y[j] <= o.range[1]) {
                out[j] += 1;
            }
        }
    };
    let count = match total {
        Some(total) => {
            for idx in 0..total {
                let mut rest = idx;
                for i in (0..n).rev() {
                    let r = fis.inputs[i].range;
                    x[i] = crate::tables::grid_point(r[0], r[1], per, rest % per);
                    rest /= per;
                }
                probe(&x, &mut y, &mut out);
            }
            total
        }
        None => {
            let mut rng = Lcg::new();
            for _ in 0..EVAL_PROBES as usize {
                for (i, v) in x.iter_mut().enumerate() {
                    let r = fis.inputs[i].range;
                    *v = r[0] + (r[1] - r[0]) * rng.unit();
                }
                probe(&x, &mut y, &mut out);
            }
            EVAL_PROBES as usize
        }
    };
    out.into_iter().map(|c| c as f64 / count as f64).collect()
}

/// A fixed-seed 64-bit LCG (Knuth's MMIX constants): deterministic probe points.
pub(crate) struct Lcg(u64);

impl Lcg {
    fn new() -> Lcg {
        Lcg::with_seed(0x2545_f491_4f6c_dd1d)
    }

    /// A stream from `seed`.
    pub(crate) fn with_seed(seed: u64) -> Lcg {
        Lcg(seed)
    }

    /// A uniform number in [0, 1).
    pub(crate) fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform point of the box [lo, hi] into `inp`.
    fn point(&mut self, lo: &[f32], hi: &[f32], inp: &mut [f32]) {
        for i in 0..inp.len() {
            let f = self.unit();
            inp[i] =
                ((lo[i] as f64 + (hi[i] as f64 - lo[i] as f64) * f) as f32).clamp(lo[i], hi[i]);
        }
    }
}

/// Calls `f` on every point of the product of `axes`.
fn for_each_point(axes: &[Vec<f32>], inp: &mut [f32], f: &mut impl FnMut(&[f32])) {
    let total: usize = axes.iter().map(Vec::len).product();
    for idx in 0..total {
        let mut rest = idx;
        for i in (0..axes.len()).rev() {
            inp[i] = axes[i][rest % axes[i].len()];
            rest /= axes[i].len();
        }
        f(inp);
    }
}

/// (bound per output, probe count) of a table against the core.
pub fn lut_error_of(
    reference: Reference,
    t: &LutTable,
    lo: &[f32],
    hi: &[f32],
) -> (Vec<f64>, usize) {
    let n = lo.len();
    let m = t.n_outputs;
    let cells: Vec<usize> = t.size.iter().map(|&s| s as usize - 1).collect();
    let n_cells = cells
        .iter()
        .try_fold(1usize, |a, &c| a.checked_mul(c))
        .unwrap_or(usize::MAX);
    let view = rt::approx::lut_tables(t, lo, hi);
    let (mut cell, mut frac) = (vec![0usize; n], vec![0.0f32; n]);
    let mut inp = vec![0.0f32; n];
    let mut inp64 = vec![0.0f64; n];
    let (mut got, mut want) = (vec![0.0f32; m], vec![0.0f64; m]);
    let mut worst = vec![0.0f64; m];
    let mut probe = |inp: &[f32], inp64: &mut [f64]| {
        for i in 0..n {
            inp64[i] = inp[i] as f64;
        }
        rt::approx::eval_lut(&view, inp, &mut cell, &mut frac, &mut got);
        reference(inp64, &mut want);
        for o in 0..m {
            worst[o] = worst[o].max((got[o] as f64 - want[o]).abs());
        }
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
        let mut rng = Lcg::new();
        count = LUT_PROBES;
        for _ in 0..count {
            rng.point(lo, hi, &mut inp);
            probe(&inp, &mut inp64);
        }
    }
    (worst.into_iter().map(|w| w * 1.1).collect(), count)
}
