//! The emit model as strings for a template: every value formatted once, per language
//! syntax. Backends differ only in their [`Syntax`]; templates only lay the strings out.

use crate::emit::{EmitKind, EmitModel};

/// How a language writes literals and table rows.
pub struct Syntax {
    /// A float literal that parses back to the same f32.
    pub float: fn(f32) -> String,
    /// Brackets of an MF parameter group (`{…}` in C, `[…]` in Rust).
    pub group: (&'static str, &'static str),
    /// Rule and consequent rows are nested groups (C 2-D arrays) rather than flat.
    pub nested_rows: bool,
}

/// Controller constants as literals.
pub struct CtrlView {
    pub zoh: bool,
    pub gain: String,
    pub a: String,
    pub one_minus_a: String,
    pub ts: String,
    pub ff: String,
    pub u_min: String,
    pub u_max: String,
    pub zero_init: bool,
    /// (Ki, bound) literals.
    pub integral: Option<(String, String)>,
}

/// Everything a template prints.
pub struct View {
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
    pub n_cons_values: usize,
    pub mf_kind: Vec<String>,
    pub mf_input: Vec<String>,
    pub mf_params: Vec<String>,
    pub rule_ante: Vec<String>,
    pub rule_cons: Vec<String>,
    pub rule_weight: Vec<String>,
    pub rule_or: Vec<String>,
    pub cons: Vec<String>,
    pub and_min: bool,
    pub or_max: bool,
    pub wtsum: bool,
    pub default_output: String,
    pub sizes: String,
    pub n_entries: usize,
    pub values: Vec<String>,
    pub runtime: String,
    pub ctrl: Option<CtrlView>,
    /// (constant name, code) of every MF family, for the C runtime's enum.
    pub families: Vec<(&'static str, u8)>,
}

fn rows<T>(items: &[T], per: usize, fmt: impl Fn(&T) -> String) -> Vec<String> {
    items
        .chunks(per)
        .map(|c| c.iter().map(&fmt).collect::<Vec<_>>().join(", "))
        .collect()
}

/// Formats `e` in `syn`; `runtime` is shipped verbatim (Rust) or empty (C).
pub fn build(e: &EmitModel, syn: &Syntax, runtime: String) -> View {
    let f = syn.float;
    let list = |v: &[f32]| v.iter().map(|x| f(*x)).collect::<Vec<_>>().join(", ");
    let row = |s: String| {
        if syn.nested_rows {
            format!("{{{s}}}")
        } else {
            s
        }
    };
    let n = e.n_inputs();
    let mut v = View {
        name: e.name.clone(),
        upper: e.name.to_ascii_uppercase(),
        // The one place text from a model (names, file names) enters a generated file.
        header: e
            .header
            .iter()
            .map(|l| crate::names::comment_text(l))
            .collect(),
        n_inputs: n,
        lo: list(&e.lo),
        hi: list(&e.hi),
        is_eval: matches!(e.kind, EmitKind::Eval(_)),
        n_mfs: 0,
        n_rules: 0,
        n_cons: 0,
        cons_width: n + 1,
        n_cons_values: 0,
        mf_kind: vec![],
        mf_input: vec![],
        mf_params: vec![],
        rule_ante: vec![],
        rule_cons: vec![],
        rule_weight: vec![],
        rule_or: vec![],
        cons: vec![],
        and_min: false,
        or_max: false,
        wtsum: false,
        default_output: f(0.0),
        sizes: String::new(),
        n_entries: 0,
        values: vec![],
        runtime,
        ctrl: e.controller.as_ref().map(|c| CtrlView {
            zoh: c.zoh,
            gain: f(c.gain),
            a: f(c.a),
            one_minus_a: f(c.one_minus_a),
            ts: f(c.ts),
            ff: f(c.feed_forward),
            u_min: f(c.u_min),
            u_max: f(c.u_max),
            zero_init: c.zero_init,
            integral: c.integral.map(|(k, b)| (f(k), f(b))),
        }),
        families: crate::spec::Family::ALL
            .iter()
            .map(|f| (f.constant(), f.code()))
            .collect(),
    };
    match &e.kind {
        EmitKind::Eval(t) => {
            v.n_mfs = t.mf_kind.len();
            v.n_rules = t.rule_cons.len();
            v.n_cons = t.cons.len() / (n + 1);
            v.n_cons_values = t.cons.len();
            v.mf_kind = rows(&t.mf_kind, 16, |k| k.to_string());
            v.mf_input = rows(&t.mf_input, 16, |k| k.to_string());
            v.mf_params = t
                .mf_params
                .iter()
                .map(|p| format!("{}{}{}", syn.group.0, list(p), syn.group.1))
                .collect();
            v.rule_ante = t
                .rule_ante
                .chunks(n)
                .map(|r| {
                    row(r
                        .iter()
                        .map(|a| a.to_string())
                        .collect::<Vec<_>>()
                        .join(", "))
                })
                .collect();
            v.rule_cons = rows(&t.rule_cons, 16, |k| k.to_string());
            v.rule_weight = rows(&t.rule_weight, 8, |w| f(*w));
            v.rule_or = rows(&t.rule_or, 16, |k| k.to_string());
            v.cons = t.cons.chunks(n + 1).map(|c| row(list(c))).collect();
            v.and_min = t.and_min;
            v.or_max = t.or_max;
            v.wtsum = t.wtsum;
            v.default_output = f(t.default_output);
        }
        EmitKind::Lut(t) => {
            v.sizes = t
                .size
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            v.n_entries = t.values.len();
            v.values = rows(&t.values, 8, |x| f(*x));
        }
    }
    v
}
