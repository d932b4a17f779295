//! The `no_std` Rust backend: formats the emit model's values as Rust f32 literals and
//! renders `rust_module.tmpl`, which ships the runtime in `runtime/` verbatim.

use askama::Template;

use crate::emit::{EmitKind, EmitModel};
use crate::rt::{FIS_SRC, LUT_SRC, MATH_SRC};
use crate::CodegenError;

/// A Rust f32 literal that parses back to the same value.
pub fn rfloat(v: f32) -> String {
    format!("{v:?}")
}

fn rows<T>(items: &[T], per: usize, fmt: impl Fn(&T) -> String) -> Vec<String> {
    items
        .chunks(per)
        .map(|c| c.iter().map(&fmt).collect::<Vec<_>>().join(", "))
        .collect()
}

pub struct RCtrl {
    pub n: String,
    pub a: String,
    pub one_minus_a: String,
    pub ff: String,
    pub u_min: String,
    pub u_max: String,
    pub zero_init: bool,
}

pub struct RView {
    pub header: Vec<String>,
    pub n_inputs: usize,
    pub lo: String,
    pub hi: String,
    pub is_eval: bool,
    pub n_mfs: usize,
    pub n_rules: usize,
    pub mf_kind: Vec<String>,
    pub mf_input: Vec<String>,
    pub mf_params: Vec<String>,
    pub rule_ante: Vec<String>,
    pub rule_cons: Vec<String>,
    pub rule_weight: Vec<String>,
    pub rule_or: Vec<String>,
    pub n_cons_values: usize,
    pub cons: Vec<String>,
    pub and_min: bool,
    pub or_max: bool,
    pub wtsum: bool,
    pub default_output: String,
    pub sizes: String,
    pub n_entries: usize,
    pub values: Vec<String>,
    pub runtime: String,
    pub ctrl: Option<RCtrl>,
}

#[derive(Template)]
#[template(path = "rust_module.tmpl", escape = "none")]
struct Module<'a> {
    m: &'a RView,
}

fn view(e: &EmitModel) -> RView {
    let list = |v: &[f32]| v.iter().map(|x| rfloat(*x)).collect::<Vec<_>>().join(", ");
    let mut v = RView {
        header: e.header.clone(),
        n_inputs: e.n_inputs(),
        lo: list(&e.lo),
        hi: list(&e.hi),
        is_eval: matches!(e.kind, EmitKind::Eval(_)),
        n_mfs: 0,
        n_rules: 0,
        mf_kind: vec![],
        mf_input: vec![],
        mf_params: vec![],
        rule_ante: vec![],
        rule_cons: vec![],
        rule_weight: vec![],
        rule_or: vec![],
        n_cons_values: 0,
        cons: vec![],
        and_min: false,
        or_max: false,
        wtsum: false,
        default_output: rfloat(0.0),
        sizes: String::new(),
        n_entries: 0,
        values: vec![],
        runtime: String::new(),
        ctrl: e.controller.as_ref().map(|c| RCtrl {
            n: rfloat(c.n),
            a: rfloat(c.a),
            one_minus_a: rfloat(c.one_minus_a),
            ff: rfloat(c.feed_forward),
            u_min: rfloat(c.u_min),
            u_max: rfloat(c.u_max),
            zero_init: c.zero_init,
        }),
    };
    match &e.kind {
        EmitKind::Eval(t) => {
            let n = e.n_inputs();
            v.n_mfs = t.mf_kind.len();
            v.n_rules = t.rule_cons.len();
            v.mf_kind = rows(&t.mf_kind, 16, |k| k.to_string());
            v.mf_input = rows(&t.mf_input, 16, |k| k.to_string());
            v.mf_params = t
                .mf_params
                .iter()
                .map(|p| format!("[{}]", list(p)))
                .collect();
            v.rule_ante = t
                .rule_ante
                .chunks(n)
                .map(|r| {
                    r.iter()
                        .map(|a| a.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .collect();
            v.rule_cons = rows(&t.rule_cons, 16, |k| k.to_string());
            v.rule_weight = rows(&t.rule_weight, 8, |w| rfloat(*w));
            v.rule_or = rows(&t.rule_or, 16, |k| k.to_string());
            v.n_cons_values = t.cons.len();
            v.cons = t.cons.chunks(n + 1).map(list).collect();
            v.and_min = t.and_min;
            v.or_max = t.or_max;
            v.wtsum = t.wtsum;
            v.default_output = rfloat(t.default_output);
            v.runtime = format!("{}\n{}", MATH_SRC.trim_end(), FIS_SRC.trim_end());
        }
        EmitKind::Lut(t) => {
            v.sizes = t
                .size
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            v.n_entries = t.values.len();
            v.values = rows(&t.values, 8, |x| rfloat(*x));
            v.runtime = LUT_SRC.trim_end().to_string();
        }
    }
    v
}

/// `<name>.rs`.
pub fn render(e: &EmitModel) -> Result<Vec<(String, String)>, CodegenError> {
    let v = view(e);
    Ok(vec![(format!("{}.rs", e.name), Module { m: &v }.render()?)])
}
