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
    /// Per-output no-rule-fires values, range bounds (comma lists).
    pub default_output: String,
    pub out_lo: String,
    pub out_hi: String,
    pub n_outputs: usize,
    pub is_mamdani: bool,
    /// Mamdani: output terms, sample points, methods as runtime codes.
    pub n_terms: usize,
    pub points: usize,
    pub imp_prod: bool,
    pub agg: u8,
    pub defuzz: u8,
    /// Mamdani: each term's samples, one group per term.
    pub samples: Vec<String>,
    pub n_samples_values: usize,
    /// lut: rows of `values` per output.
    pub rows_per_output: usize,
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
        default_output: String::new(),
        out_lo: String::new(),
        out_hi: String::new(),
        n_outputs: 1,
        is_mamdani: false,
        n_terms: 0,
        points: 0,
        imp_prod: false,
        agg: 0,
        defuzz: 0,
        samples: vec![],
        n_samples_values: 0,
        rows_per_output: 1,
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
            v.n_rules = t.n_rules();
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
            let m = t.n_outputs;
            v.n_outputs = m;
            v.rule_cons = t
                .rule_cons
                .chunks(m)
                .map(|r| {
                    row(r
                        .iter()
                        .map(|a| a.to_string())
                        .collect::<Vec<_>>()
                        .join(", "))
                })
                .collect();
            v.rule_weight = rows(&t.rule_weight, 8, |w| f(*w));
            v.rule_or = rows(&t.rule_or, 16, |k| k.to_string());
            v.cons = t.cons.chunks(n + 1).map(|c| row(list(c))).collect();
            v.and_min = t.and_min;
            v.or_max = t.or_max;
            v.wtsum = t.wtsum;
            v.default_output = list(&t.default_output);
            v.out_lo = list(&t.out_lo);
            v.out_hi = list(&t.out_hi);
            if let Some(mt) = t.mamdani {
                v.is_mamdani = true;
                v.points = mt.points;
                v.imp_prod = mt.imp_prod;
                v.agg = mt.agg;
                v.defuzz = mt.defuzz;
                v.n_terms = t.samples.len() / mt.points;
                v.n_samples_values = t.samples.len();
                v.samples = t
                    .samples
                    .chunks(mt.points)
                    .map(|term| {
                        let lines: Vec<String> = term.chunks(8).map(list).collect();
                        row(lines.join(",\n        "))
                    })
                    .collect();
            }
        }
        EmitKind::Lut(t) => {
            v.n_outputs = t.n_outputs;
            v.sizes = t
                .size
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            v.n_entries = t.entries();
            v.rows_per_output = t.entries().div_ceil(8);
            v.values = (0..t.n_outputs)
                .flat_map(|j| rows(t.output(j), 8, |x| f(*x)))
                .collect();
        }
    }
    v
}
