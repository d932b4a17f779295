// Direct evaluation of a fuzzy system (Sugeno or Mamdani, any number of outputs) from
// tables, in single precision, with MATLAB evalfis semantics (see anfis::fis). Inputs are
// clamped to their ranges; a NaN input is replaced by the midpoint of its range. No
// allocation, no recursion, fixed loop bounds.

pub(crate) struct Fis<'a> {
    lo: &'a [f32],
    hi: &'a [f32],
    // Per input MF (flattened over inputs): family code, input index, parameters.
    mf_kind: &'a [u8],
    mf_input: &'a [u8],
    mf_params: &'a [[f32; 4]],
    // Per rule: signed 1-based flat MF index per input (0: don't care, < 0: NOT).
    rule_ante: &'a [i16],
    // Per rule and output: signed 1-based index into the output terms flattened over the
    // outputs (0: none, < 0: NOT); weight; 1 when the rule is an OR rule.
    rule_cons: &'a [i16],
    rule_weight: &'a [f32],
    rule_or: &'a [u8],
    // Sugeno consequents, n_inputs + 1 coefficients each (constants: zeros then the
    // constant).
    cons: &'a [f32],
    // Mamdani output sets sampled at `points` points of their output's range, each.
    samples: &'a [f32],
    and_min: bool,
    or_max: bool,
    wtsum: bool,
    // Mamdani: implication is prod (else min); aggregation 0 max, 1 sum, 2 probor;
    // defuzzification 0 centroid, 1 bisector, 2 mom, 3 som, 4 lom; 0 points: Sugeno.
    imp_prod: bool,
    agg: u8,
    defuzz: u8,
    points: usize,
    // Per output: no-rule-fires value (range midpoint), range.
    default_output: &'a [f32],
    out_lo: &'a [f32],
    out_hi: &'a [f32],
}

fn rt_sig(a: f32, c: f32, x: f32) -> f32 {
    1.0 / (1.0 + rt_exp(-a * (x - c)))
}

fn rt_gauss(s: f32, c: f32, x: f32) -> f32 {
    let t = (x - c) / s;
    rt_exp(-t * t * 0.5)
}

fn rt_smf(a: f32, b: f32, x: f32) -> f32 {
    if a >= b {
        return if x >= (a + b) * 0.5 { 1.0 } else { 0.0 };
    }
    if x <= a {
        0.0
    } else if x <= (a + b) * 0.5 {
        let t = (x - a) / (b - a);
        2.0 * t * t
    } else if x <= b {
        let t = (b - x) / (b - a);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

fn rt_zmf(a: f32, b: f32, x: f32) -> f32 {
    if a >= b {
        return if x <= (a + b) * 0.5 { 1.0 } else { 0.0 };
    }
    if x <= a {
        1.0
    } else if x <= (a + b) * 0.5 {
        let t = (x - a) / (b - a);
        1.0 - 2.0 * t * t
    } else if x <= b {
        let t = (b - x) / (b - a);
        2.0 * t * t
    } else {
        0.0
    }
}

// Family codes (anfis_codegen::Family).
const MF_GBELL: u8 = 0;
const MF_GAUSS: u8 = 1;
const MF_GAUSS2: u8 = 2;
const MF_TRI: u8 = 3;
const MF_TRAP: u8 = 4;
const MF_SIG: u8 = 5;
const MF_DSIG: u8 = 6;
const MF_PSIG: u8 = 7;
const MF_PI: u8 = 8;
const MF_S: u8 = 9;
const MF_Z: u8 = 10;

fn rt_mf(kind: u8, p: &[f32; 4], x: f32) -> f32 {
    match kind {
        MF_GBELL => {
            let t = (x - p[2]) / p[0];
            let t2 = t * t;
            if t2 == 0.0 {
                if p[1] == 0.0 {
                    0.5
                } else if p[1] < 0.0 {
                    0.0
                } else {
                    1.0
                }
            } else if p[1] == 2.0 {
                1.0 / (1.0 + t2 * t2)
            } else {
                1.0 / (1.0 + rt_pow(t2, p[1]))
            }
        }
        MF_GAUSS => rt_gauss(p[0], p[1], x),
        MF_GAUSS2 => {
            let l = if x >= p[1] { 1.0 } else { rt_gauss(p[0], p[1], x) };
            let r = if x <= p[3] { 1.0 } else { rt_gauss(p[2], p[3], x) };
            l * r
        }
        MF_TRI => {
            let (a, b, c) = (p[0], p[1], p[2]);
            if a == b && b == c {
                if x == a {
                    1.0
                } else {
                    0.0
                }
            } else if a == b {
                if b <= x && x <= c {
                    (c - x) / (c - b)
                } else {
                    0.0
                }
            } else if b == c {
                if a <= x && x <= b {
                    (x - a) / (b - a)
                } else {
                    0.0
                }
            } else {
                let up = (x - a) / (b - a);
                let down = (c - x) / (c - b);
                let m = if up < down { up } else { down };
                if m > 0.0 {
                    m
                } else {
                    0.0
                }
            }
        }
        MF_TRAP => {
            let (a, b, c, d) = (p[0], p[1], p[2], p[3]);
            let y1 = if b <= x {
                1.0
            } else if x < a || a == b {
                0.0
            } else {
                (x - a) / (b - a)
            };
            let y2 = if x <= c {
                1.0
            } else if d < x || c == d {
                0.0
            } else {
                (d - x) / (d - c)
            };
            if y1 < y2 {
                y1
            } else {
                y2
            }
        }
        MF_SIG => rt_sig(p[0], p[1], x),
        MF_DSIG => {
            let v = rt_sig(p[0], p[1], x) - rt_sig(p[2], p[3], x);
            if v < 0.0 {
                -v
            } else {
                v
            }
        }
        MF_PSIG => rt_sig(p[0], p[1], x) * rt_sig(p[2], p[3], x),
        MF_PI => rt_smf(p[0], p[1], x) * rt_zmf(p[2], p[3], x),
        MF_S => rt_smf(p[0], p[1], x),
        MF_Z => rt_zmf(p[0], p[1], x),
        // No code the generator writes.
        _ => 0.0,
    }
}

// Sample point k of output o's range (exact at both ends).
fn rt_sample(f: &Fis, o: usize, k: usize) -> f32 {
    if k + 1 == f.points {
        f.out_hi[o]
    } else {
        f.out_lo[o] + (f.out_hi[o] - f.out_lo[o]) * (k as f32 / (f.points - 1) as f32)
    }
}

// Defuzzifies output o's aggregate `agg` (MATLAB's defuzz); an aggregate that is 0
// everywhere gives the range midpoint.
fn rt_defuzz(f: &Fis, o: usize, agg: &[f32]) -> f32 {
    let p = f.points;
    let mut peak = 0.0f32;
    let mut total = 0.0f32;
    for k in 0..p {
        if agg[k] > peak {
            peak = agg[k];
        }
        total += agg[k];
    }
    if peak <= 0.0 {
        return f.default_output[o];
    }
    let step = (f.out_hi[o] - f.out_lo[o]) / (p - 1) as f32;
    match f.defuzz {
        0 => {
            let mut moment = 0.0f32;
            for k in 0..p {
                moment += agg[k] * k as f32;
            }
            f.out_lo[o] + step * (moment / total)
        }
        1 => {
            let half = total * 0.5;
            let mut acc = 0.0f32;
            let mut k = 0;
            while k + 1 < p {
                acc += agg[k];
                if acc >= half {
                    break;
                }
                k += 1;
            }
            rt_sample(f, o, k)
        }
        2 => {
            let mut sum = 0.0f32;
            let mut count = 0.0f32;
            for k in 0..p {
                if agg[k] == peak {
                    sum += k as f32;
                    count += 1.0;
                }
            }
            f.out_lo[o] + step * (sum / count)
        }
        _ => {
            let mut best = 0.0f32;
            let mut found = false;
            for k in 0..p {
                if agg[k] != peak {
                    continue;
                }
                let y = rt_sample(f, o, k);
                let better = if f.defuzz == 3 {
                    y.abs() < best.abs()
                } else {
                    y.abs() > best.abs()
                };
                if !found || better {
                    best = y;
                    found = true;
                }
            }
            best
        }
    }
}

// Evaluates the system at `inputs` into `out` (one per output); `x`, `mu`, `den`, `w`
// and `agg` are scratch of the input, MF and output counts and (Mamdani only; empty for
// Sugeno) the rule and sample-point counts.
#[allow(clippy::too_many_arguments)]
fn rt_eval_fis(
    f: &Fis,
    inputs: &[f32],
    x: &mut [f32],
    mu: &mut [f32],
    den: &mut [f32],
    w: &mut [f32],
    agg: &mut [f32],
    out: &mut [f32],
) {
    let n = x.len();
    let m = out.len();
    let n_rules = f.rule_weight.len();
    for i in 0..n {
        let v = inputs[i];
        x[i] = if v.is_nan() {
            0.5 * (f.lo[i] + f.hi[i])
        } else if v < f.lo[i] {
            f.lo[i]
        } else if v > f.hi[i] {
            f.hi[i]
        } else {
            v
        };
    }
    for k in 0..mu.len() {
        mu[k] = rt_mf(f.mf_kind[k], &f.mf_params[k], x[f.mf_input[k] as usize]);
    }
    for o in 0..m {
        out[o] = 0.0;
        den[o] = 0.0;
    }
    for r in 0..n_rules {
        let or = f.rule_or[r] != 0;
        let mut s: f32 = if or { 0.0 } else { 1.0 };
        for i in 0..n {
            let a = f.rule_ante[r * n + i];
            if a == 0 {
                continue;
            }
            let k = if a > 0 { a as usize - 1 } else { (-a) as usize - 1 };
            let v = if a > 0 { mu[k] } else { 1.0 - mu[k] };
            s = if or {
                if f.or_max {
                    if v > s {
                        v
                    } else {
                        s
                    }
                } else {
                    s + v - s * v
                }
            } else if f.and_min {
                if v < s {
                    v
                } else {
                    s
                }
            } else {
                s * v
            };
        }
        let wr = s * f.rule_weight[r];
        if f.points > 0 {
            w[r] = wr;
            for o in 0..m {
                if f.rule_cons[r * m + o] != 0 {
                    den[o] += wr;
                }
            }
            continue;
        }
        // Sugeno: out holds Σ w·z and den Σ w, per output, as the strengths come.
        for o in 0..m {
            let c = f.rule_cons[r * m + o];
            if c == 0 {
                continue;
            }
            let t = c as usize - 1;
            let coef = &f.cons[t * (n + 1)..(t + 1) * (n + 1)];
            let mut z = coef[n];
            for i in 0..n {
                z += coef[i] * x[i];
            }
            out[o] += wr * z;
            den[o] += wr;
        }
    }
    for o in 0..m {
        if den[o] <= 0.0 {
            out[o] = f.default_output[o];
            continue;
        }
        if f.points == 0 {
            if !f.wtsum {
                out[o] /= den[o];
            }
            continue;
        }
        // Rule by rule over the samples: a rule that does not fire adds nothing (its
        // implied set is 0, and 0 changes no aggregate), so it is skipped.
        for k in 0..f.points {
            agg[k] = 0.0;
        }
        for r in 0..n_rules {
            let c = f.rule_cons[r * m + o];
            if c == 0 || w[r] <= 0.0 {
                continue;
            }
            let t = if c > 0 { c as usize - 1 } else { (-c) as usize - 1 };
            let set = &f.samples[t * f.points..(t + 1) * f.points];
            for k in 0..f.points {
                let s = if c > 0 { set[k] } else { 1.0 - set[k] };
                let v = if f.imp_prod {
                    w[r] * s
                } else if s < w[r] {
                    s
                } else {
                    w[r]
                };
                let a = agg[k];
                agg[k] = match f.agg {
                    0 => {
                        if v > a {
                            v
                        } else {
                            a
                        }
                    }
                    1 => a + v,
                    _ => a + v - a * v,
                };
            }
        }
        out[o] = rt_defuzz(f, o, &agg[..f.points]);
    }
}
