//! The C99 backend: formats the emit model's values as C literals (round-trip `f` floats)
//! and renders `c_header.tmpl` and `c_source.tmpl`.

use askama::Template;

use crate::emit::{EmitKind, EmitModel};
use crate::CodegenError;

/// A C float literal that parses back to the same f32.
pub fn cfloat(v: f32) -> String {
    // Rust's `{:?}` is the shortest string that round-trips through f32 and always has a
    // '.' or an exponent, so appending `f` gives a valid C float constant.
    format!("{v:?}f")
}

fn rows<T>(items: &[T], per: usize, fmt: impl Fn(&T) -> String) -> Vec<String> {
    items
        .chunks(per)
        .map(|c| c.iter().map(&fmt).collect::<Vec<_>>().join(", "))
        .collect()
}

pub struct CCtrl {
    pub n: String,
    pub a: String,
    pub one_minus_a: String,
    pub ff: String,
    pub u_min: String,
    pub u_max: String,
    pub zero_init: bool,
}

pub struct CView {
    pub name: String,
    pub upper: String,
    pub header: Vec<String>,
    pub n_inputs: usize,
    pub lo: String,
    pub hi: String,
    pub is_eval: bool,
    pub n_mfs: usize,
    pub n_rules: usize,
    pub n_cons: usize,
    pub cons_width: usize,
    pub mf_kind: Vec<String>,
    pub mf_input: Vec<String>,
    pub mf_params: Vec<String>,
    pub rule_ante: Vec<String>,
    pub rule_cons: Vec<String>,
    pub rule_weight: Vec<String>,
    pub rule_or: Vec<String>,
    pub cons: Vec<String>,
    pub and_min: u8,
    pub or_max: u8,
    pub wtsum: u8,
    pub default_output: String,
    pub sizes: String,
    pub n_entries: usize,
    pub values: Vec<String>,
    pub ctrl: Option<CCtrl>,
}

#[derive(Template)]
#[template(path = "c_header.tmpl", escape = "none")]
struct Header<'a> {
    m: &'a CView,
}

#[derive(Template)]
#[template(path = "c_source.tmpl", escape = "none")]
struct Source<'a> {
    m: &'a CView,
}

fn view(e: &EmitModel) -> CView {
    let list = |v: &[f32]| v.iter().map(|x| cfloat(*x)).collect::<Vec<_>>().join(", ");
    let mut v = CView {
        name: e.name.clone(),
        upper: e.name.to_ascii_uppercase(),
        header: e.header.clone(),
        n_inputs: e.n_inputs(),
        lo: list(&e.lo),
        hi: list(&e.hi),
        is_eval: matches!(e.kind, EmitKind::Eval(_)),
        n_mfs: 0,
        n_rules: 0,
        n_cons: 0,
        cons_width: e.n_inputs() + 1,
        mf_kind: vec![],
        mf_input: vec![],
        mf_params: vec![],
        rule_ante: vec![],
        rule_cons: vec![],
        rule_weight: vec![],
        rule_or: vec![],
        cons: vec![],
        and_min: 0,
        or_max: 0,
        wtsum: 0,
        default_output: cfloat(0.0),
        sizes: String::new(),
        n_entries: 0,
        values: vec![],
        ctrl: e.controller.as_ref().map(|c| CCtrl {
            n: cfloat(c.n),
            a: cfloat(c.a),
            one_minus_a: cfloat(c.one_minus_a),
            ff: cfloat(c.feed_forward),
            u_min: cfloat(c.u_min),
            u_max: cfloat(c.u_max),
            zero_init: c.zero_init,
        }),
    };
    match &e.kind {
        EmitKind::Eval(t) => {
            let n = e.n_inputs();
            v.n_mfs = t.mf_kind.len();
            v.n_rules = t.rule_cons.len();
            v.n_cons = t.cons.len() / (n + 1);
            v.mf_kind = rows(&t.mf_kind, 16, |k| k.to_string());
            v.mf_input = rows(&t.mf_input, 16, |k| k.to_string());
            v.mf_params = t
                .mf_params
                .iter()
                .map(|p| format!("{{{}}}", list(p)))
                .collect();
            v.rule_ante = t
                .rule_ante
                .chunks(n)
                .map(|r| {
                    format!(
                        "{{{}}}",
                        r.iter()
                            .map(|a| a.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })
                .collect();
            v.rule_cons = rows(&t.rule_cons, 16, |k| k.to_string());
            v.rule_weight = rows(&t.rule_weight, 8, |w| cfloat(*w));
            v.rule_or = rows(&t.rule_or, 16, |k| k.to_string());
            v.cons = t
                .cons
                .chunks(n + 1)
                .map(|c| format!("{{{}}}", list(c)))
                .collect();
            v.and_min = t.and_min as u8;
            v.or_max = t.or_max as u8;
            v.wtsum = t.wtsum as u8;
            v.default_output = cfloat(t.default_output);
        }
        EmitKind::Lut(t) => {
            v.sizes = t
                .size
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            v.n_entries = t.values.len();
            v.values = rows(&t.values, 8, |x| cfloat(*x));
        }
    }
    v
}

/// `<name>.h` and `<name>.c`.
pub fn render(e: &EmitModel) -> Result<Vec<(String, String)>, CodegenError> {
    let v = view(e);
    Ok(vec![
        (format!("{}.h", v.name), Header { m: &v }.render()?),
        (format!("{}.c", v.name), Source { m: &v }.render()?),
    ])
}
