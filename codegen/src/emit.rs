//! The target-neutral model of what to emit: single-precision tables for direct
//! evaluation or interpolation, the controller constants, and the header text. Language
//! backends only format these; templates only lay them out.

use crate::spec::{ConsequentSpec, Inference, Reference, SystemSpec};
pub use crate::tables::{EvalTables, LutTable, MamdaniTables};

use crate::{lut, CodegenError, Lang, LutSizing, Options, Source, Variant};

type Fis = SystemSpec;

/// How the controller step discretizes the derivative filter N/(1 + N/s), exactly as the
/// simulator does (anfis_flight::control::filter): ė_k from e_k and the state x_k, then the
/// state advances.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DerivativeForm {
    /// ė = N(e − x)/(1 + N·Ts/2), x ← x + Ts·ė (Simulink's trapezoidal form).
    Tustin,
    /// ė = N(e − x), x ← a·x + (1 − a)·e, a = e^(−N·Ts) (exact, read before the update).
    Zoh,
    /// ė = N(e − x), x ← x + Ts·ė.
    ForwardEuler,
    /// ė = N(e − x)/(1 + N·Ts), x ← x + Ts·ė.
    BackwardEuler,
}

impl DerivativeForm {
    /// The name, as the header states it.
    pub fn name(self) -> &'static str {
        match self {
            DerivativeForm::Tustin => "tustin",
            DerivativeForm::Zoh => "zoh",
            DerivativeForm::ForwardEuler => "forward-euler",
            DerivativeForm::BackwardEuler => "backward-euler",
        }
    }
}

/// The per-tick controller around a two-input (e, ė) model, as the simulator computes it:
/// e = setpoint − measurement, ė by `derivative`, u = clamp(model(e, ė) + feed_forward,
/// limits).
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerSpec {
    /// Filter coefficient N [1/s].
    pub n: f64,
    /// Sample time Ts [s].
    pub sample_time: f64,
    /// Discretization of the derivative filter.
    pub derivative: DerivativeForm,
    /// Added to the model output (e.g. m·g when the model was trained on U₁ − mg).
    pub feed_forward: f64,
    /// Output clamp [lo, hi].
    pub limits: [f64; 2],
    /// Reset sets x_f = 0 (Simulink's default) instead of x_f = e (bumpless).
    pub zero_init: bool,
    /// Integral action added to the output: u += Ki·s, then s ← clamp(s + Ts·e, ±limit/Ki)
    /// (as the simulator's `anfis_flight::control::IntegralState`).
    pub integral: Option<IntegralSpec>,
}

/// Integral gain and anti-windup limit of the controller step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralSpec {
    /// Ki.
    pub ki: f64,
    /// Largest |Ki·s|.
    pub limit: f64,
}

/// What the generated code computes.
#[derive(Debug, Clone, PartialEq)]
pub enum EmitKind {
    /// Direct evaluation.
    Eval(Box<EvalTables>),
    /// Interpolation.
    Lut(LutTable),
}

/// Controller constants in single precision.
#[derive(Debug, Clone, PartialEq)]
pub struct EmitController {
    /// The zero-order-hold form (else x ← x + Ts·ė).
    pub zoh: bool,
    /// The gain of ė = gain·(e − x): N for zoh and forward Euler, N/(1 + N·Ts/2) for
    /// Tustin, N/(1 + N·Ts) for backward Euler.
    pub gain: f32,
    /// zoh: a = e^(−N·Ts).
    pub a: f32,
    /// zoh: 1 − a.
    pub one_minus_a: f32,
    /// Ts.
    pub ts: f32,
    /// Feed-forward.
    pub feed_forward: f32,
    /// Output lower limit.
    pub u_min: f32,
    /// Output upper limit.
    pub u_max: f32,
    /// Reset to x_f = 0.
    pub zero_init: bool,
    /// (Ki, bound on s = limit/Ki).
    pub integral: Option<(f32, f32)>,
}

/// Everything a backend needs.
#[derive(Debug, Clone, PartialEq)]
pub struct EmitModel {
    /// Base name.
    pub name: String,
    /// Input names.
    pub input_names: Vec<String>,
    /// Range lower bounds.
    pub lo: Vec<f32>,
    /// Range upper bounds.
    pub hi: Vec<f32>,
    /// Eval or lut.
    pub kind: EmitKind,
    /// Controller, if requested.
    pub controller: Option<EmitController>,
    /// Header comment lines (no comment markers).
    pub header: Vec<String>,
}

fn f32_of(v: f64, what: &str) -> Result<f32, CodegenError> {
    let f = v as f32;
    if !v.is_finite() || !f.is_finite() {
        return Err(CodegenError::Unsupported(format!(
            "{what} = {v} is not representable in single precision"
        )));
    }
    Ok(f)
}

/// Most sample points of a Mamdani output the generated tables hold.
pub const MAX_POINTS: usize = 4096;

fn params_f32(p: &[f64], what: &str) -> Result<[f32; 4], CodegenError> {
    if p.len() > 4 {
        return Err(CodegenError::Unsupported(format!(
            "{what} has {} parameters",
            p.len()
        )));
    }
    let mut q = [0.0f32; 4];
    for (k, v) in p.iter().enumerate() {
        q[k] = f32_of(*v, &format!("{what} parameter {}", k + 1))?;
    }
    Ok(q)
}

fn eval_tables(fis: &Fis) -> Result<EvalTables, CodegenError> {
    let n = fis.n_inputs();
    let m = fis.n_outputs();
    let total_mfs = fis.n_input_mfs();
    let total_terms: usize = fis.outputs.iter().map(|o| o.terms.len()).sum();
    if fis.rules.is_empty() || total_mfs == 0 || total_terms == 0 || m == 0 {
        return Err(CodegenError::Unsupported(
            "the model has no rules, input MFs or output MFs to evaluate".into(),
        ));
    }
    if n > 255
        || total_mfs > i16::MAX as usize
        || fis.rules.len() > u16::MAX as usize
        || total_terms > i16::MAX as usize
    {
        return Err(CodegenError::Unsupported("the model is larger than the generated tables index (255 inputs, 32767 MFs, 65535 rules, 32767 output MFs)".into()));
    }
    let mamdani = match fis.inference {
        Inference::Sugeno { .. } => None,
        Inference::Mamdani {
            imp_prod,
            agg,
            defuzz,
            points,
        } => {
            if !(2..=MAX_POINTS).contains(&points) {
                return Err(CodegenError::Unsupported(format!(
                    "{points} defuzzification points: the generated tables hold 2 to {MAX_POINTS}"
                )));
            }
            Some(MamdaniTables {
                imp_prod,
                agg: agg as u8,
                defuzz: defuzz as u8,
                points,
            })
        }
    };
    let mut t = EvalTables {
        mf_kind: Vec::with_capacity(total_mfs),
        mf_input: Vec::with_capacity(total_mfs),
        mf_params: Vec::with_capacity(total_mfs),
        rule_ante: Vec::with_capacity(fis.rules.len() * n),
        rule_cons: Vec::with_capacity(fis.rules.len() * m),
        rule_weight: Vec::with_capacity(fis.rules.len()),
        rule_or: Vec::with_capacity(fis.rules.len()),
        n_outputs: m,
        cons: Vec::new(),
        samples: Vec::new(),
        mamdani,
        and_min: fis.and_min,
        or_max: fis.or_max,
        wtsum: matches!(fis.inference, Inference::Sugeno { wtsum: true }),
        default_output: Vec::with_capacity(m),
        out_lo: Vec::with_capacity(m),
        out_hi: Vec::with_capacity(m),
    };
    let mut offsets = Vec::with_capacity(n);
    for (i, inp) in fis.inputs.iter().enumerate() {
        offsets.push(t.mf_kind.len());
        for (j, mf) in inp.mfs.iter().enumerate() {
            t.mf_kind.push(mf.family.code());
            t.mf_input.push(i as u8);
            t.mf_params.push(params_f32(
                &mf.params,
                &format!("input {} MF {}", i + 1, j + 1),
            )?);
        }
    }
    let mut term_base = Vec::with_capacity(m);
    let mut base = 0usize;
    for o in &fis.outputs {
        term_base.push(base);
        base += o.terms.len();
    }
    for (ri, r) in fis.rules.iter().enumerate() {
        for (i, &a) in r.antecedent.iter().enumerate() {
            let flat = if a == 0 {
                0
            } else {
                (offsets[i] + a.unsigned_abs() as usize) as i16
            };
            t.rule_ante.push(if a < 0 { -flat } else { flat });
        }
        if r.consequents.len() != m {
            return Err(CodegenError::Unsupported(format!(
                "rule {} has {} consequents for {m} outputs",
                ri + 1,
                r.consequents.len()
            )));
        }
        for (o, &c) in r.consequents.iter().enumerate() {
            let k = c.unsigned_abs() as usize;
            if k > fis.outputs[o].terms.len() || (c < 0 && mamdani.is_none()) {
                return Err(CodegenError::Unsupported(format!(
                    "rule {} names consequent {c} of output {} ({} MFs)",
                    ri + 1,
                    o + 1,
                    fis.outputs[o].terms.len()
                )));
            }
            let flat = if k == 0 { 0 } else { (term_base[o] + k) as i16 };
            t.rule_cons.push(if c < 0 { -flat } else { flat });
        }
        t.rule_weight.push(r.weight as f32);
        t.rule_or.push(r.or as u8);
    }
    for (o, out) in fis.outputs.iter().enumerate() {
        let at = |j: usize| format!("output {} MF {}", o + 1, j + 1);
        t.default_output.push(f32_of(
            out.midpoint(),
            &format!("output {} range midpoint", o + 1),
        )?);
        t.out_lo
            .push(f32_of(out.range[0], &format!("output {} range", o + 1))?);
        t.out_hi
            .push(f32_of(out.range[1], &format!("output {} range", o + 1))?);
        let points = mamdani.map(|mt| mt.points);
        for (j, c) in out.terms.iter().enumerate() {
            match (c, points) {
                (ConsequentSpec::Linear(p), None) => {
                    if p.len() != n + 1 {
                        return Err(CodegenError::Unsupported(format!(
                            "{} has {} coefficients for {n} inputs",
                            at(j),
                            p.len()
                        )));
                    }
                    for (k, v) in p.iter().enumerate() {
                        t.cons
                            .push(f32_of(*v, &format!("{} parameter {}", at(j), k + 1))?);
                    }
                }
                (ConsequentSpec::Constant(c), None) => {
                    t.cons.extend(std::iter::repeat_n(0.0, n));
                    t.cons.push(f32_of(*c, &format!("{} constant", at(j)))?);
                }
                (ConsequentSpec::Set { samples, .. }, Some(points)) => {
                    // Sampled in f64 by the reference and rounded once, as MATLAB
                    // precomputes them.
                    if samples.len() != points {
                        return Err(CodegenError::Unsupported(format!(
                            "{} has {} samples for {points} points",
                            at(j),
                            samples.len()
                        )));
                    }
                    for (k, &v) in samples.iter().enumerate() {
                        t.samples
                            .push(f32_of(v, &format!("{} sample {}", at(j), k + 1))?);
                    }
                }
                _ => {
                    return Err(CodegenError::Unsupported(format!(
                        "{} does not match the system's inference type",
                        at(j)
                    )))
                }
            }
        }
    }
    Ok(t)
}

fn controller(fis: &Fis, spec: &ControllerSpec) -> Result<EmitController, CodegenError> {
    if fis.n_outputs() != 1 {
        return Err(CodegenError::Option {
            option: "controller".into(),
            message: format!(
                "the controller step drives one actuator: `{}` has {} outputs",
                fis.name,
                fis.n_outputs()
            ),
        });
    }
    if fis.n_inputs() != 2 {
        return Err(CodegenError::Unsupported(format!(
            "`controller` needs a two-input (e, de) model; `{}` has {} inputs",
            fis.name,
            fis.n_inputs()
        )));
    }
    let opt = |option: &str, m: &str| CodegenError::Option {
        option: option.into(),
        message: m.into(),
    };
    if !(spec.n.is_finite() && spec.n > 0.0) {
        return Err(opt("filter_n", "must be a finite number > 0"));
    }
    if !(spec.sample_time.is_finite() && spec.sample_time > 0.0) {
        return Err(opt("sample_time", "must be a finite number > 0"));
    }
    if !(spec.limits[0].is_finite()
        && spec.limits[1].is_finite()
        && spec.limits[0] < spec.limits[1])
    {
        return Err(opt("output_limits", "must be finite with lo < hi"));
    }
    let (n, ts) = (spec.n, spec.sample_time);
    let a = (-n * ts).exp();
    let gain = match spec.derivative {
        DerivativeForm::Zoh | DerivativeForm::ForwardEuler => n,
        DerivativeForm::Tustin => n * (1.0 / (1.0 + n * ts / 2.0)),
        DerivativeForm::BackwardEuler => n * (1.0 / (1.0 + n * ts)),
    };
    Ok(EmitController {
        zoh: spec.derivative == DerivativeForm::Zoh,
        gain: f32_of(gain, "N")?,
        a: a as f32,
        one_minus_a: (1.0 - a) as f32,
        ts: f32_of(ts, "sample time")?,
        feed_forward: f32_of(spec.feed_forward, "feed-forward")?,
        u_min: f32_of(spec.limits[0], "output lower limit")?,
        u_max: f32_of(spec.limits[1], "output upper limit")?,
        zero_init: spec.zero_init,
        integral: match spec.integral {
            None => None,
            Some(i) => {
                if !(i.ki.is_finite() && i.ki > 0.0 && i.limit.is_finite() && i.limit > 0.0) {
                    return Err(opt(
                        "integral",
                        "Ki and its limit must be finite numbers > 0",
                    ));
                }
                Some((
                    f32_of(i.ki, "Ki")?,
                    f32_of(i.limit / i.ki, "integral bound")?,
                ))
            }
        },
    })
}

/// The f32 input ranges of `fis`, refused where single precision cannot hold them.
pub fn ranges_f32(fis: &Fis) -> Result<(Vec<f32>, Vec<f32>), CodegenError> {
    let end = |k: usize| {
        fis.inputs
            .iter()
            .enumerate()
            .map(|(i, v)| f32_of(v.range[k], &format!("input {} range", i + 1)))
            .collect::<Result<Vec<_>, _>>()
    };
    Ok((end(0)?, end(1)?))
}

/// The table size `sizing` asks for: given, the default, or the smallest meeting an error
/// target measured on the f32 table over [lo, hi].
pub fn lut_size(
    fis: &Fis,
    reference: Reference,
    lo: &[f32],
    hi: &[f32],
    sizing: &LutSizing,
) -> Result<Vec<usize>, CodegenError> {
    match sizing {
        LutSizing::Size(s) => lut::check_size(fis, s),
        LutSizing::Default => {
            let n = fis.n_inputs();
            // 2 points per input is the smallest table: past 20 inputs none fits.
            lut::check_size(fis, &vec![2; n]).map_err(|_| CodegenError::Option {
                option: "variant".into(),
                message: format!(
                    "a table over {n} inputs needs at least 2^{n} entries, more than the {} this generator writes: set `variant` to eval",
                    lut::MAX_ENTRIES
                ),
            })?;
            let cap = lut::per_input_cap(n, lut::DEFAULT_MAX_ENTRIES);
            let targets = lut::default_targets(fis);
            lut::size_for_error(fis, reference, lo, hi, &targets, Some(cap))
        }
        LutSizing::MaxError(e) => {
            let targets = vec![*e; fis.n_outputs()];
            lut::size_for_error(fis, reference, lo, hi, &targets, None)
        }
        LutSizing::Budget {
            error,
            max_per_input,
        } => {
            let targets = vec![*error; fis.n_outputs()];
            lut::size_for_error(fis, reference, lo, hi, &targets, Some(*max_per_input))
        }
    }
}

impl EmitModel {
    /// Builds the tables for `opts`; also returns the table size for lut.
    pub fn build(
        fis: &Fis,
        reference: Reference,
        opts: &Options,
    ) -> Result<(EmitModel, Option<Vec<usize>>), CodegenError> {
        let (lo, hi) = ranges_f32(fis)?;
        let (kind, size) = match &opts.variant {
            Variant::Eval => (EmitKind::Eval(Box::new(eval_tables(fis)?)), None),
            Variant::LutQ15(_) => {
                return Err(CodegenError::Unsupported(
                    "the Q15 table is built by `generate`, not as an f32 emit model".into(),
                ))
            }
            Variant::Lut(sizing) => {
                let size = lut_size(fis, reference, &lo, &hi, sizing)?;
                (
                    EmitKind::Lut(lut::build(fis, reference, &size)?),
                    Some(size),
                )
            }
        };
        let controller = opts
            .controller
            .as_ref()
            .map(|c| controller(fis, c))
            .transpose()?;
        Ok((
            EmitModel {
                name: opts.name.clone(),
                input_names: fis.inputs.iter().map(|i| i.name.clone()).collect(),
                lo,
                hi,
                kind,
                controller,
                header: Vec::new(),
            },
            size,
        ))
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.lo.len()
    }
}

/// The header comment every generated file opens with.
/// What was measured of a generated set, for its header.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured<'a> {
    /// Table points per input (lut).
    pub size: Option<&'a [usize]>,
    /// The error per output.
    pub errors: &'a [f64],
    /// Probe points.
    pub probes: usize,
    /// The error a table was sized for.
    pub target: Option<f64>,
    /// Per output, the share of the input box where the core leaves the output range.
    pub out_of_range: &'a [f64],
}

/// The header comment of a generated set: where it came from, its ranges, inference,
/// variant, what was measured against what, and the controller step.
pub fn header_lines(fis: &Fis, src: &Source, opts: &Options, m: &Measured) -> Vec<String> {
    let (size, err, probes) = (m.size, m.errors, m.probes);
    let mut h = vec![
        format!(
            "Generated by anfis-codegen {} from `{}`. Do not edit.",
            crate::VERSION,
            src.file
        ),
        format!("model: {}  (source SHA-256 {})", fis.name, src.sha256),
        "inputs (clamped to these ranges; NaN reads as the range midpoint):".to_string(),
    ];
    for inp in &fis.inputs {
        h.push(format!(
            "  {} in [{:?}, {:?}]",
            inp.name, inp.range[0], inp.range[1]
        ));
    }
    if fis.outputs.len() == 1 {
        let o = &fis.outputs[0];
        h.push(format!(
            "output: {} in [{:?}, {:?}]",
            o.name, o.range[0], o.range[1]
        ));
    } else {
        h.push(format!("outputs ({}, in this order):", fis.outputs.len()));
        for o in &fis.outputs {
            h.push(format!(
                "  {} in [{:?}, {:?}]",
                o.name, o.range[0], o.range[1]
            ));
        }
    }
    if let Inference::Mamdani {
        imp_prod,
        agg,
        defuzz,
        points,
    } = fis.inference
    {
        h.push(format!(
            "inference: Mamdani, AND {}, OR {}, implication {}, aggregation {}, defuzzification {} over {points} points of each output range (MATLAB evalfis)",
            if fis.and_min { "min" } else { "prod" },
            if fis.or_max { "max" } else { "probor" },
            if imp_prod { "prod" } else { "min" },
            match agg {
                crate::spec::Aggregation::Max => "max",
                crate::spec::Aggregation::Sum => "sum",
                crate::spec::Aggregation::ProbOr => "probor",
            },
            defuzz.name()
        ));
        if defuzz != crate::spec::Defuzzification::Centroid {
            h.push(format!(
                "{} picks one sample: where two tie in f64, the f32 code may pick the other (the error below includes the largest such step the probes found)",
                defuzz.name()
            ));
        }
    }
    let q15 = matches!(opts.variant, crate::Variant::LutQ15(_));
    let math = match opts.lang {
        Lang::C => "single precision, <math.h> expf/powf/fabsf",
        Lang::Rust => "single precision, built-in exp/ln approximations (no libm)",
    };
    match size {
        None => h.push(format!(
            "variant: eval ({} rules, {} input MFs; {math})",
            fis.rules.len(),
            fis.n_input_mfs()
        )),
        Some(s) => {
            let dims = s
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join("x");
            let entries = s.iter().product::<usize>();
            if q15 {
                h.push(format!(
                    "variant: lut-q15 {dims} multilinear, {entries} entries (Q15 fixed point, integer arithmetic only)"
                ));
                h.push("Q15 codes: x_q = round((x - lo)/(hi - lo)*65535) - 32768, saturated, for each input on its range and for the output on its range".to_string());
            } else {
                h.push(format!(
                    "variant: lut {dims} multilinear, {entries} entries (single precision)"
                ));
            }
        }
    }
    let what = if q15 {
        "error bound, inputs quantized and output dequantized (max on probes off the grid, +10 %)"
    } else if size.is_some() {
        "interpolation error bound (max on probes off the grid, +10 %)"
    } else {
        "max |error|"
    };
    if let [e] = err {
        h.push(format!(
            "{what} vs the core's f64 evaluation: {e:.3e} on {probes} probe points"
        ));
    } else {
        h.push(format!(
            "{what} vs the core's f64 evaluation on {probes} probe points, per output:"
        ));
        for (o, e) in fis.outputs.iter().zip(err) {
            h.push(format!("  {} {e:.3e}", o.name));
        }
    }
    if q15 {
        h.push("(the core's output clamped to the output range: what Q15 codes can hold)".into());
    }
    let cap = match &opts.variant {
        crate::Variant::Lut(z) | crate::Variant::LutQ15(z) => crate::lut::cap_of(fis, z),
        crate::Variant::Eval => None,
    };
    if let (Some(t), Some(s), Some(cap)) = (m.target, size, cap) {
        let entries: usize = s.iter().product();
        h.push(format!(
            "table sized for an error of at most {t:.3e} (output units) within {cap} entries per table; {}",
            if err.iter().all(|e| *e <= t) {
                format!("met with {entries} entries")
            } else {
                "not met: the cap was reached, the bound above is what this size gives".into()
            }
        ));
    }
    for (o, share) in fis.outputs.iter().zip(m.out_of_range) {
        if *share > 0.0 {
            h.push(format!(
                "the core leaves the range of {} on {:.1} % of the input box (uniform grid){}",
                o.name,
                100.0 * share,
                if q15 {
                    "; the Q15 table holds the clamped value there"
                } else {
                    ""
                }
            ));
        }
    }
    if let Some(c) = &opts.controller {
        h.push(format!(
            "controller: e = setpoint - measurement, de filtered ({}) with N = {:?} 1/s at Ts = {:?} s, feed-forward {:?}, output clamped to [{:?}, {:?}], reset x_f = {}",
            c.derivative.name(),
            c.n,
            c.sample_time,
            c.feed_forward,
            c.limits[0],
            c.limits[1],
            if c.zero_init { "0" } else { "e" }
        ));
        if let Some(i) = &c.integral {
            h.push(format!(
                "integral action: u += Ki*s with Ki = {:?}, s += Ts*e after use, |Ki*s| <= {:?}",
                i.ki, i.limit
            ));
        }
    }
    h
}
