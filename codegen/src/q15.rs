//! The Q15 fixed-point lookup table: integer-only C and `no_std` Rust for cores without an
//! FPU. The scaling is affine per input and for the output:
//!
//! * input i: x_q = round((x − lo_i)/(hi_i − lo_i)·65535) − 32768, saturated to
//!   [−32768, 32767] (so lo_i ↦ −32768 and hi_i ↦ 32767; the caller quantizes);
//! * output: y = out_lo + (y_q + 32768)/65535·(out_hi − out_lo), on the model's output
//!   range; a model value beyond that range saturates there (and the error says so).
//!
//! Rounding is half away from zero everywhere. The interpolation is
//! `runtime/q15.rs`, shipped verbatim to Rust and mirrored line for line in the C
//! template; [`error`] runs that very code on real inputs quantized as above and compares
//! the dequantized output with the reference at the unquantized inputs.

use askama::Template;

use crate::rt::Q15_SRC;
use crate::spec::{Reference, SystemSpec};
use crate::CodegenError;

/// Most inputs of a Q15 table (its interpolation keeps 2ⁿ corners on the stack).
pub const MAX_INPUTS: usize = 4;

/// A Q15 table and the scaling it was built for.
#[derive(Debug, Clone, PartialEq)]
pub struct Q15Table {
    /// Points per input.
    pub size: Vec<u16>,
    /// Q15 outputs at the nodes, first input slowest.
    pub values: Vec<i16>,
    /// Input ranges.
    pub lo: Vec<f64>,
    /// Input ranges.
    pub hi: Vec<f64>,
    /// Output range.
    pub out: [f64; 2],
}

/// `round(t·65535) − 32768` for t = (x − lo)/(hi − lo), saturated (NaN reads as the
/// midpoint, as in the float variants; the caller's quantizer decides for real firmware).
pub fn quantize(x: f64, lo: f64, hi: f64) -> i16 {
    if x.is_nan() {
        return quantize(0.5 * (lo + hi), lo, hi);
    }
    let q = ((x - lo) / (hi - lo) * 65535.0).round() - 32768.0;
    q.clamp(-32768.0, 32767.0) as i16
}

/// The real value a Q15 code stands for on [lo, hi].
pub fn dequantize(q: i16, lo: f64, hi: f64) -> f64 {
    lo + (q as f64 + 32768.0) / 65535.0 * (hi - lo)
}

/// Checks that `fis` can be written in Q15: at most [`MAX_INPUTS`] inputs and ranges of
/// non-zero width (each maps onto the whole code range).
pub fn check(fis: &SystemSpec) -> Result<(), CodegenError> {
    let opt = |m: String| CodegenError::Option {
        option: "precision".into(),
        message: m,
    };
    if fis.n_inputs() > MAX_INPUTS {
        return Err(opt(format!(
            "q15 tables take at most {MAX_INPUTS} inputs; this model has {} (use the f32 variants)",
            fis.n_inputs()
        )));
    }
    for (i, inp) in fis.inputs.iter().enumerate() {
        if inp.range[1].is_nan() || inp.range[1] <= inp.range[0] {
            return Err(opt(format!(
                "q15 maps each input range onto [-32768, 32767]; input {} has the zero-width range [{:?}, {:?}]",
                i + 1,
                inp.range[0],
                inp.range[1]
            )));
        }
    }
    if fis.n_outputs() != 1 {
        return Err(opt(format!(
            "q15 tables hold one output; this model has {} (use the f32 variants, which hold one table per output)",
            fis.n_outputs()
        )));
    }
    let [a, b] = fis.outputs[0].range;
    if b.is_nan() || b <= a {
        return Err(opt(format!(
            "q15 maps the output range onto [-32768, 32767]; it is the zero-width [{a:?}, {b:?}]"
        )));
    }
    Ok(())
}

/// The real coordinate of node k of `size` on [lo, hi]: u = k·65536/(size − 1) in code
/// units (u = x_q + 32768), the last node (u = 65536) clamped to hi.
pub fn node(lo: f64, hi: f64, size: usize, k: usize) -> f64 {
    let u = (k as f64 * 65536.0 / (size - 1) as f64).min(65535.0);
    lo + (hi - lo) * u / 65535.0
}

/// The table of `fis` at `size` points per input.
pub fn build(fis: &SystemSpec, reference: Reference, size: &[usize]) -> Q15Table {
    let n = fis.n_inputs();
    let lo: Vec<f64> = fis.inputs.iter().map(|i| i.range[0]).collect();
    let hi: Vec<f64> = fis.inputs.iter().map(|i| i.range[1]).collect();
    let [olo, ohi] = fis.outputs[0].range;
    let total: usize = size.iter().product();
    let mut x = vec![0.0; n];
    let mut y = [0.0];
    let mut values = Vec::with_capacity(total);
    for idx in 0..total {
        let mut rest = idx;
        for i in (0..n).rev() {
            x[i] = node(lo[i], hi[i], size[i], rest % size[i]);
            rest /= size[i];
        }
        reference(&x, &mut y);
        values.push(quantize(y[0], olo, ohi));
    }
    Q15Table {
        size: size.iter().map(|&s| s as u16).collect(),
        values,
        lo,
        hi,
        out: [olo, ohi],
    }
}

/// Evaluates the table as the generated code does.
pub fn eval(t: &Q15Table, inputs: &[i16]) -> i16 {
    crate::rt::q15::eval(&t.size, &t.values, inputs)
}

/// (max |dequantized output − reference|, probe count) over seeded uniform real inputs,
/// every combination of the range ends and midpoints, and inputs beyond the ranges
/// (which saturate, as the reference clamps), plus 10 %.
#[allow(clippy::needless_range_loop)] // indices over the inputs, as in the runtime
pub fn error(t: &Q15Table, reference: Reference, probes: usize) -> (f64, usize) {
    let n = t.size.len();
    let mut rng = crate::measure::Lcg::with_seed(0x9e37_79b9_7f4a_7c15);
    let mut worst = 0.0f64;
    let mut count = 0;
    let (mut x, mut xc, mut q) = (vec![0.0; n], vec![0.0; n], vec![0i16; n]);
    let mut want = [0.0];
    let mut probe = |x: &[f64]| {
        for i in 0..n {
            xc[i] = x[i].clamp(t.lo[i], t.hi[i]);
            q[i] = quantize(x[i], t.lo[i], t.hi[i]);
        }
        let y = dequantize(eval(t, &q), t.out[0], t.out[1]);
        reference(&xc, &mut want);
        worst = worst.max((y - want[0]).abs());
        count += 1;
    };
    for corner in 0..5usize.pow(n as u32) {
        let mut rest = corner;
        for i in 0..n {
            let span = t.hi[i] - t.lo[i];
            x[i] = [
                t.lo[i],
                t.hi[i],
                0.5 * (t.lo[i] + t.hi[i]),
                t.lo[i] - span,
                t.hi[i] + span,
            ][rest % 5];
            rest /= 5;
        }
        probe(&x);
    }
    for _ in 0..probes {
        for i in 0..n {
            x[i] = t.lo[i] + (t.hi[i] - t.lo[i]) * rng.unit();
        }
        probe(&x);
    }
    (1.1 * worst, count)
}

/// Template data: every value formatted once.
struct View {
    name: String,
    upper: String,
    header: Vec<String>,
    n_inputs: usize,
    lo: Vec<String>,
    hi: Vec<String>,
    out_lo: String,
    out_hi: String,
    sizes: String,
    n_entries: usize,
    values: Vec<String>,
    runtime: String,
}

fn view(t: &Q15Table, name: &str, header: &[String], runtime: String) -> View {
    View {
        name: name.to_string(),
        upper: name.to_ascii_uppercase(),
        header: header
            .iter()
            .map(|l| crate::names::comment_text(l))
            .collect(),
        n_inputs: t.size.len(),
        // `{:?}` of an f64 is its shortest round-trip form, a valid C and Rust literal.
        lo: t.lo.iter().map(|v| format!("{v:?}")).collect(),
        hi: t.hi.iter().map(|v| format!("{v:?}")).collect(),
        out_lo: format!("{:?}", t.out[0]),
        out_hi: format!("{:?}", t.out[1]),
        sizes: t
            .size
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        n_entries: t.values.len(),
        values: t
            .values
            .chunks(12)
            .map(|c| {
                c.iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .collect(),
        runtime,
    }
}

#[derive(Template)]
#[template(path = "c_q15_header.tmpl", escape = "none")]
struct CHeader<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "c_q15_source.tmpl", escape = "none")]
struct CSource<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "rust_q15_module.tmpl", escape = "none")]
struct RustModule<'a> {
    m: &'a View,
}

/// `<name>.h` + `<name>.c`, or `<name>.rs`.
pub fn render(
    t: &Q15Table,
    name: &str,
    header: &[String],
    lang: crate::Lang,
) -> Result<Vec<(String, String)>, CodegenError> {
    Ok(match lang {
        crate::Lang::C => {
            let v = view(t, name, header, String::new());
            vec![
                (format!("{name}.h"), CHeader { m: &v }.render()?),
                (format!("{name}.c"), CSource { m: &v }.render()?),
            ]
        }
        crate::Lang::Rust => {
            let v = view(t, name, header, Q15_SRC.trim_end().to_string());
            vec![(format!("{name}.rs"), RustModule { m: &v }.render()?)]
        }
    })
}
