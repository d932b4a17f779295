//! The runtime the generated Rust module ships, compiled here too: [`approx`] is exactly
//! the generated code's arithmetic (core-only exp/ln/pow approximations); [`libm`] is the
//! same evaluation with the platform's libm, which is what the generated C computes.

// The runtime mirrors the generated C line by line, index loops included.
#![allow(missing_docs, dead_code, clippy::needless_range_loop)]

/// Builds a runtime's table view over [`crate::tables::EvalTables`]; each runtime module
/// has its own (identically shaped) `Fis` type.
macro_rules! fis_tables_fn {
    () => {
        /// Builds tables from owned vectors.
        pub(crate) fn fis_tables<'a>(
            t: &'a crate::tables::EvalTables,
            lo: &'a [f32],
            hi: &'a [f32],
        ) -> FisTables<'a> {
            FisTables {
                lo,
                hi,
                mf_kind: &t.mf_kind,
                mf_input: &t.mf_input,
                mf_params: &t.mf_params,
                rule_ante: &t.rule_ante,
                rule_cons: &t.rule_cons,
                rule_weight: &t.rule_weight,
                rule_or: &t.rule_or,
                cons: &t.cons,
                samples: &t.samples,
                and_min: t.and_min,
                or_max: t.or_max,
                wtsum: t.wtsum,
                imp_prod: t.mamdani.is_some_and(|m| m.imp_prod),
                agg: t.mamdani.map_or(0, |m| m.agg),
                defuzz: t.mamdani.map_or(0, |m| m.defuzz),
                points: t.mamdani.map_or(0, |m| m.points),
                default_output: &t.default_output,
                out_lo: &t.out_lo,
                out_hi: &t.out_hi,
            }
        }
    };
}

/// Scratch of one evaluation, sized for its tables; `out` holds the outputs after it.
pub(crate) struct Scratch {
    pub x: Vec<f32>,
    pub mu: Vec<f32>,
    pub den: Vec<f32>,
    pub w: Vec<f32>,
    pub agg: Vec<f32>,
    pub out: Vec<f32>,
}

impl Scratch {
    /// Sized for `t` with `n` inputs.
    pub fn new(t: &crate::tables::EvalTables, n: usize) -> Scratch {
        Scratch {
            x: vec![0.0; n],
            mu: vec![0.0; t.mf_kind.len()],
            den: vec![0.0; t.n_outputs],
            w: vec![0.0; if t.mamdani.is_some() { t.n_rules() } else { 0 }],
            agg: vec![0.0; t.mamdani.map_or(0, |m| m.points)],
            out: vec![0.0; t.n_outputs],
        }
    }
}

/// Runtime sources, as included into generated Rust modules.
pub const MATH_SRC: &str = include_str!("runtime/math.rs");
/// Direct-evaluation runtime source.
pub const FIS_SRC: &str = include_str!("runtime/fis.rs");
/// Lookup-table runtime source.
pub const LUT_SRC: &str = include_str!("runtime/lut.rs");
/// Q15 lookup-table runtime source.
pub const Q15_SRC: &str = include_str!("runtime/q15.rs");

/// The generated Q15 arithmetic.
pub mod q15 {
    include!("runtime/q15.rs");

    /// Runs the shipped Q15 interpolation.
    pub fn eval(size: &[u16], values: &[i16], inputs: &[i16]) -> i16 {
        rt_eval_q15(&Q15 { size, values }, inputs)
    }
}

/// The generated Rust arithmetic.
pub mod approx {
    include!("runtime/math.rs");
    include!("runtime/fis.rs");
    include!("runtime/lut.rs");

    pub(crate) use self::{Fis as FisTables, Lut as LutTables};

    /// Runs the shipped evaluation.
    pub(crate) fn eval_fis(f: &FisTables, inputs: &[f32], s: &mut crate::rt::Scratch) {
        rt_eval_fis(
            f, inputs, &mut s.x, &mut s.mu, &mut s.den, &mut s.w, &mut s.agg, &mut s.out,
        )
    }

    /// Runs the shipped interpolation.
    pub(crate) fn eval_lut(
        t: &LutTables,
        inputs: &[f32],
        cell: &mut [usize],
        frac: &mut [f32],
        out: &mut [f32],
    ) {
        rt_eval_lut(t, inputs, cell, frac, out)
    }

    /// The value of the shipped runtime's `MF_<name>` constant (for the test that holds
    /// the runtime to [`crate::Family`]'s codes).
    pub fn family_constant(name: &str) -> Option<u8> {
        Some(match name {
            "GBELL" => MF_GBELL,
            "GAUSS" => MF_GAUSS,
            "GAUSS2" => MF_GAUSS2,
            "TRI" => MF_TRI,
            "TRAP" => MF_TRAP,
            "SIG" => MF_SIG,
            "DSIG" => MF_DSIG,
            "PSIG" => MF_PSIG,
            "PI" => MF_PI,
            "S" => MF_S,
            "Z" => MF_Z,
            _ => return None,
        })
    }

    /// The shipped exp (for tests of its error bound).
    pub fn exp(x: f32) -> f32 {
        rt_exp(x)
    }

    /// The shipped natural log.
    pub fn ln(x: f32) -> f32 {
        rt_ln(x)
    }

    /// The shipped power.
    pub fn pow(x: f32, y: f32) -> f32 {
        rt_pow(x, y)
    }

    fis_tables_fn!();

    /// Builds a table view.
    pub(crate) fn lut_tables<'a>(
        t: &'a crate::tables::LutTable,
        lo: &'a [f32],
        hi: &'a [f32],
    ) -> LutTables<'a> {
        LutTables {
            lo,
            hi,
            size: &t.size,
            values: &t.values,
        }
    }
}

/// The same evaluation with libm's expf/powf: what the generated C computes.
pub mod libm {
    fn rt_exp(x: f32) -> f32 {
        x.exp()
    }
    fn rt_pow(x: f32, y: f32) -> f32 {
        x.powf(y)
    }
    include!("runtime/fis.rs");

    pub(crate) use self::Fis as FisTables;

    /// Runs the evaluation.
    pub(crate) fn eval_fis(f: &FisTables, inputs: &[f32], s: &mut crate::rt::Scratch) {
        rt_eval_fis(
            f, inputs, &mut s.x, &mut s.mu, &mut s.den, &mut s.w, &mut s.agg, &mut s.out,
        )
    }

    fis_tables_fn!();
}
