// Direct evaluation of a Sugeno system from tables, in single precision, with MATLAB
// evalfis semantics (see anfis::fis). Inputs are clamped to their ranges; a NaN input is
// replaced by the midpoint of its range. No allocation, no recursion, fixed loop bounds.

pub(crate) struct Fis<'a> {
    lo: &'a [f32],
    hi: &'a [f32],
    // Per input MF (flattened over inputs): family code, input index, parameters.
    mf_kind: &'a [u8],
    mf_input: &'a [u8],
    mf_params: &'a [[f32; 4]],
    // Per rule: signed 1-based flat MF index per input (0: don't care, < 0: NOT).
    rule_ante: &'a [i16],
    // Per rule: 1-based consequent (0: none), weight, 1 when the rule is an OR rule.
    rule_cons: &'a [u16],
    rule_weight: &'a [f32],
    rule_or: &'a [u8],
    // Consequents, n_inputs + 1 coefficients each (constants: zeros then the constant).
    cons: &'a [f32],
    and_min: bool,
    or_max: bool,
    wtsum: bool,
    default_output: f32,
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

// Evaluates the system at `inputs`; `x` and `mu` are scratch of the input and MF counts.
fn rt_eval_fis(f: &Fis, inputs: &[f32], x: &mut [f32], mu: &mut [f32]) -> f32 {
    let n = x.len();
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
    for m in 0..mu.len() {
        mu[m] = rt_mf(f.mf_kind[m], &f.mf_params[m], x[f.mf_input[m] as usize]);
    }
    let mut num = 0.0f32;
    let mut den = 0.0f32;
    for r in 0..f.rule_cons.len() {
        let or = f.rule_or[r] != 0;
        let mut w: f32 = if or { 0.0 } else { 1.0 };
        for i in 0..n {
            let a = f.rule_ante[r * n + i];
            if a == 0 {
                continue;
            }
            let k = if a > 0 { a as usize - 1 } else { (-a) as usize - 1 };
            let m = if a > 0 { mu[k] } else { 1.0 - mu[k] };
            w = if or {
                if f.or_max {
                    if m > w {
                        m
                    } else {
                        w
                    }
                } else {
                    w + m - w * m
                }
            } else if f.and_min {
                if m < w {
                    m
                } else {
                    w
                }
            } else {
                w * m
            };
        }
        w *= f.rule_weight[r];
        let c = f.rule_cons[r] as usize;
        if c == 0 {
            continue;
        }
        let coef = &f.cons[(c - 1) * (n + 1)..c * (n + 1)];
        let mut z = coef[n];
        for i in 0..n {
            z += coef[i] * x[i];
        }
        num += w * z;
        den += w;
    }
    if den <= 0.0 {
        return f.default_output;
    }
    if f.wtsum {
        num
    } else {
        num / den
    }
}
