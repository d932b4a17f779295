//! Codegen over arbitrary valid models: a seeded generator writes `.fis` text (hostile
//! names, every MF family, steep and flat MFs, tiny and huge ranges and consequents,
//! AND/OR rules, weights, negated and don't-care antecedents); what the reader accepts
//! is generated as C and Rust, eval and lut. The C is compiled with ASan and UBSan
//! (`-fno-sanitize-recover=all`, every input array allocated to its exact length) and
//! again with `-O2 -ffast-math`; the Rust with debug assertions and overflow checks.
//! Each runs on hostile inputs — NaN (both signs, a payload), ±inf, ±FLT_MAX, ±FLT_MIN,
//! denormals, ±0, the range edges and just beyond, random points — and must give a
//! finite output within the bound the file states (plus f32 rounding of the output) of
//! the documented semantics (clamp, NaN → midpoint) evaluated by the core in f64.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use anfis::fis::Fis;
use anfis_codegen::{Lang, LutSizing, Options, Source, Variant};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{iterations, save_failure};
use crate::support::{reference, tmpdir};

/// Names that pass the reader's label check yet mean something to C, C++, Rust or a
/// template: comment terminators, a trigraph splice, escapes, directives, non-ASCII.
const NAMES: &[&str] = &[
    "x */ int injected; /*",
    "e\\",
    "\"q\"",
    "#define X 1",
    "?\u{3f}/",
    "// line",
    "/* open",
    "ö中",
    "{{ x }}",
    "{% if %}",
    "%s%n",
    "`r`",
    "]] [[",
    "$x",
    "*/",
    "u",
];

const KINDS: &[&str] = &[
    "gbellmf", "gaussmf", "gauss2mf", "trimf", "trapmf", "sigmf", "dsigmf", "psigmf", "pimf",
    "smf", "zmf",
];

fn name(rng: &mut ChaCha8Rng, i: usize) -> String {
    format!("{} {i}", NAMES[rng.gen_range(0..NAMES.len())])
}

/// A scale for ranges and consequents, from 1e-30 to 1e20 (products beyond f32).
fn magnitude(rng: &mut ChaCha8Rng) -> f64 {
    [1.0, 1e-3, 1e3, 1e6, 1e-6, 1e12, 1e20, 1e-30][rng.gen_range(0..8)]
}

/// Sorted points spread over `[lo − span/2, hi + span/2]`.
fn points(rng: &mut ChaCha8Rng, n: usize, lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let mut v: Vec<f64> = (0..n)
        .map(|_| lo - 0.5 * span + 2.0 * span * rng.gen::<f64>())
        .collect();
    if rng.gen_bool(0.15) && n > 1 {
        v[1] = v[0]; // a vertical edge
    }
    v.sort_by(f64::total_cmp);
    v
}

fn mf_params(rng: &mut ChaCha8Rng, kind: &str, lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let w = |rng: &mut ChaCha8Rng| span * [1e-3, 0.05, 0.3, 1.0, 5.0][rng.gen_range(0..5)];
    let c = |rng: &mut ChaCha8Rng| lo + span * rng.gen_range(-0.3..1.3);
    let slope = |rng: &mut ChaCha8Rng| {
        let s = [0.1, 1.0, 10.0, 1e3][rng.gen_range(0..4)] / span;
        if rng.gen_bool(0.5) {
            s
        } else {
            -s
        }
    };
    match kind {
        "gbellmf" => vec![
            w(rng),
            [0.5, 1.0, 2.0, 3.7, 40.0][rng.gen_range(0..5)],
            c(rng),
        ],
        "gaussmf" => vec![w(rng), c(rng)],
        "gauss2mf" => {
            let p = points(rng, 2, lo, hi);
            vec![w(rng), p[0], w(rng), p[1]]
        }
        "trimf" => points(rng, 3, lo, hi),
        "trapmf" | "pimf" => points(rng, 4, lo, hi),
        "sigmf" => vec![slope(rng), c(rng)],
        "dsigmf" | "psigmf" => vec![slope(rng), c(rng), slope(rng), c(rng)],
        _ => points(rng, 2, lo, hi), // smf, zmf
    }
}

fn fmt(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A random single-output Sugeno system as `.fis` text (not always valid: the reader
/// decides, as it would for a user's file).
fn random_fis(rng: &mut ChaCha8Rng) -> String {
    let n = rng.gen_range(1..=3);
    let mut t = String::new();
    let and = ["min", "prod"][rng.gen_range(0..2)];
    let or = ["max", "probor"][rng.gen_range(0..2)];
    let defuzz = ["wtaver", "wtsum"][rng.gen_range(0..2)];
    let mut nmfs = Vec::new();
    let mut inputs = String::new();
    for i in 0..n {
        let scale = magnitude(rng);
        let lo = scale * rng.gen_range(-2.0..1.0);
        let hi = lo + scale * [1e-3, 0.5, 1.0, 3.0][rng.gen_range(0..4)];
        let m = rng.gen_range(1..=4);
        nmfs.push(m);
        let _ = write!(
            inputs,
            "\n[Input{}]\nName='{}'\nRange=[{}]\nNumMFs={m}\n",
            i + 1,
            name(rng, i),
            fmt(&[lo, hi])
        );
        for j in 0..m {
            let kind = KINDS[rng.gen_range(0..KINDS.len())];
            let p = mf_params(rng, kind, lo, hi);
            let _ = writeln!(
                inputs,
                "MF{}='{}':'{kind}',[{}]",
                j + 1,
                name(rng, j),
                fmt(&p)
            );
        }
    }
    let out_scale = magnitude(rng);
    let nout = rng.gen_range(1..=4);
    let mut output = format!(
        "\n[Output1]\nName='{}'\nRange=[{}]\nNumMFs={nout}\n",
        name(rng, 0),
        fmt(&[-out_scale, out_scale])
    );
    for j in 0..nout {
        let linear = rng.gen_bool(0.6);
        let p: Vec<f64> = (0..if linear { n + 1 } else { 1 })
            .map(|_| out_scale * rng.gen_range(-1.0..1.0))
            .collect();
        let kind = if linear { "linear" } else { "constant" };
        let _ = writeln!(
            output,
            "MF{}='{}':'{kind}',[{}]",
            j + 1,
            name(rng, j),
            fmt(&p)
        );
    }
    let nrules = rng.gen_range(1..=8);
    let mut rules = String::from("\n[Rules]\n");
    for _ in 0..nrules {
        let ante: Vec<String> = nmfs
            .iter()
            .map(|&m| {
                let a = rng.gen_range(0..=m as i32);
                if rng.gen_bool(0.15) {
                    (-a).to_string()
                } else {
                    a.to_string()
                }
            })
            .collect();
        let w = [1.0, 0.5, 0.01][rng.gen_range(0..3)];
        let _ = writeln!(
            rules,
            "{}, {} ({w}) : {}",
            ante.join(" "),
            rng.gen_range(1..=nout),
            rng.gen_range(1..=2)
        );
    }
    let _ = write!(
        t,
        "[System]\nName='{}'\nType='sugeno'\nVersion=2.0\nNumInputs={n}\nNumOutputs=1\nNumRules={nrules}\nAndMethod='{and}'\nOrMethod='{or}'\nImpMethod='prod'\nAggMethod='sum'\nDefuzzMethod='{defuzz}'\n{inputs}{output}{rules}",
        name(rng, 0)
    );
    t
}

/// Hostile input vectors for `fis`: each special value in each position (the others
/// random in range), then random points inside and around the ranges.
fn hostile_vectors(rng: &mut ChaCha8Rng, fis: &Fis) -> Vec<Vec<f32>> {
    let specials: Vec<f32> = vec![
        f32::NAN,
        -f32::NAN,
        f32::from_bits(0x7fc0_1234),
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        -f32::MAX,
        f32::MIN_POSITIVE,
        -f32::MIN_POSITIVE,
        f32::from_bits(1),
        -f32::from_bits(1),
        0.0,
        -0.0,
    ];
    let n = fis.n_inputs();
    let inside = |rng: &mut ChaCha8Rng, i: usize| {
        let r = fis.inputs[i].range;
        (r[0] + (r[1] - r[0]) * rng.gen_range(-0.2..1.2)) as f32
    };
    let mut out = Vec::new();
    for i in 0..n {
        let r = fis.inputs[i].range;
        let edges = [
            r[0] as f32,
            r[1] as f32,
            next_down(r[0] as f32),
            next_up(r[1] as f32),
        ];
        for &s in specials.iter().chain(&edges) {
            let mut v: Vec<f32> = (0..n).map(|j| inside(rng, j)).collect();
            v[i] = s;
            out.push(v);
        }
    }
    out.push(vec![f32::NAN; n]);
    out.push(vec![f32::INFINITY; n]);
    for _ in 0..24 {
        out.push((0..n).map(|j| inside(rng, j)).collect());
    }
    out
}

fn next_up(x: f32) -> f32 {
    if x.is_nan() || x == f32::INFINITY {
        x
    } else if x == 0.0 {
        f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() + 1)
    } else {
        f32::from_bits(x.to_bits() - 1)
    }
}

fn next_down(x: f32) -> f32 {
    -next_up(-x)
}

/// One generated evaluator: what it was made from and what it must give.
struct Case {
    /// Symbol prefix (`fz3_lut`).
    name: String,
    /// The .fis text, for a failure report.
    text: String,
    vectors: Vec<Vec<f32>>,
    /// Reference outputs (f64, documented semantics).
    want: Vec<f64>,
    /// Allowed |got − want|.
    tol: f64,
}

fn cmd(c: &mut Command) -> String {
    let o = c.output().unwrap_or_else(|e| panic!("{c:?}: {e}"));
    assert!(
        o.status.success(),
        "{c:?} failed:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn bits_array(v: &[Vec<f32>]) -> String {
    v.iter()
        .flatten()
        .map(|x| format!("0x{:08x}u", x.to_bits()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A C program that runs every case's vectors and prints `case vector bits`.
fn c_main(cases: &[Case]) -> String {
    let mut s = String::from(
        "#include <stdint.h>\n#include <stdio.h>\n#include <stdlib.h>\n#include <string.h>\n",
    );
    for c in cases {
        let _ = writeln!(s, "#include \"{}.h\"", c.name);
    }
    s.push_str("static float from_bits(uint32_t b) { float x; memcpy(&x, &b, sizeof x); return x; }\nstatic uint32_t to_bits(float x) { uint32_t b; memcpy(&b, &x, sizeof b); return b; }\n");
    for (k, c) in cases.iter().enumerate() {
        let n = c.vectors[0].len();
        let _ = writeln!(
            s,
            "static const uint32_t v{k}[] = {{{}}};\nstatic void run{k}(void) {{\n    size_t i, j;\n    float *in = (float *)malloc({n} * sizeof(float));\n    for (i = 0; i < {m}; ++i) {{\n        for (j = 0; j < {n}; ++j) in[j] = from_bits(v{k}[i * {n} + j]);\n        printf(\"{k} %u %08x\\n\", (unsigned)i, (unsigned)to_bits({name}_eval(in)));\n    }}\n    free(in);\n}}",
            bits_array(&c.vectors),
            m = c.vectors.len(),
            name = c.name
        );
    }
    s.push_str("int main(void) {\n");
    for k in 0..cases.len() {
        let _ = writeln!(s, "    run{k}();");
    }
    s.push_str("    return 0;\n}\n");
    s
}

/// A Rust program doing the same with the generated modules.
fn rust_main(cases: &[Case]) -> String {
    let mut s = String::from("#![allow(dead_code)]\n");
    for (k, c) in cases.iter().enumerate() {
        let n = c.vectors[0].len();
        let _ = writeln!(
            s,
            "#[path = \"{name}.rs\"]\nmod {name};\nconst V{k}: [u32; {len}] = [{bits}];\nfn run{k}() {{\n    for (i, v) in V{k}.chunks({n}).enumerate() {{\n        let mut x = [0.0f32; {name}::NUM_INPUTS];\n        for j in 0..{n} {{ x[j] = f32::from_bits(v[j]); }}\n        println!(\"{k} {{i}} {{:08x}}\", {name}::eval(&x).to_bits());\n    }}\n}}",
            name = c.name,
            len = c.vectors.len() * n,
            bits = bits_array(&c.vectors).replace('u', "")
        );
    }
    s.push_str("fn main() {\n");
    for k in 0..cases.len() {
        let _ = writeln!(s, "    run{k}();");
    }
    s.push_str("}\n");
    s
}

/// Checks a program's `case vector bits` lines against the cases.
fn check_output(what: &str, out: &str, cases: &[Case], dir: &Path) -> Vec<String> {
    let mut seen = 0;
    let mut failures = Vec::new();
    for line in out.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        let (k, i): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
        let got = f32::from_bits(u32::from_str_radix(f[2], 16).unwrap()) as f64;
        let c = &cases[k];
        seen += 1;
        let err = (got - c.want[i]).abs();
        if !(got.is_finite() && err <= c.tol) {
            let p = save_failure(&format!("codegen-{}", c.name), i, c.text.as_bytes());
            failures.push(format!(
                "{what} {}: input {:?} gave {got}, want {} ± {} (model in {})",
                c.name,
                c.vectors[i],
                c.want[i],
                c.tol,
                p.display()
            ));
        }
    }
    let total: usize = cases.iter().map(|c| c.vectors.len()).sum();
    assert_eq!(
        seen,
        total,
        "{what}: {} lines of {total} in {}",
        seen,
        dir.display()
    );
    failures
}

/// The model file name in the header is hostile too: a path's last component may hold
/// a newline and a comment terminator.
fn source() -> Source {
    Source {
        file: "m */\n#include <x>\n// \u{2028}.fis".to_string(),
        sha256: "0".repeat(64),
    }
}

fn compile_c(dir: &Path, cases: &[Case], flags: &[&str], exe: &str) -> String {
    std::fs::write(dir.join("main.c"), c_main(cases)).unwrap();
    let mut c = Command::new("cc");
    c.current_dir(dir).args(flags).args([
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
        "-Wno-overlength-strings",
        "main.c",
    ]);
    for case in cases {
        c.arg(format!("{}.c", case.name));
    }
    c.args(["-lm", "-o", exe]);
    cmd(&mut c);
    cmd(Command::new(dir.join(exe))
        .current_dir(dir)
        .env("ASAN_OPTIONS", "detect_leaks=1:abort_on_error=0")
        .env("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1"))
}

#[test]
fn fuzz_codegen_under_sanitizers() {
    let models = iterations(40);
    let mut rng = ChaCha8Rng::seed_from_u64(0xC0DE);
    let dir = tmpdir("fuzz-codegen");
    let mut c_cases = Vec::new();
    let mut rust_cases = Vec::new();
    let (mut accepted, mut tried, mut refused) = (0, 0, 0);
    while accepted < models {
        tried += 1;
        assert!(
            tried < 50 * models,
            "the generator rarely makes a valid model"
        );
        let text = random_fis(&mut rng);
        let Ok(fis) = anfis::format::fis_text::parse(Path::new("fz.fis"), &text) else {
            continue;
        };
        let vectors = hostile_vectors(&mut rng, &fis);
        let want: Vec<f64> = vectors.iter().map(|v| reference(&fis, v)).collect();
        let scale = want.iter().fold(0.0f64, |a, w| a.max(w.abs()));
        let mut made = Vec::new();
        for lang in [Lang::C, Lang::Rust] {
            for variant in [Variant::Eval, Variant::Lut(LutSizing::Default)] {
                let tag = if variant == Variant::Eval {
                    "eval"
                } else {
                    "lut"
                };
                let name = format!("fz{}_{tag}", accepted + 1);
                let opts = Options {
                    lang,
                    variant: variant.clone(),
                    name: name.clone(),
                    controller: None,
                };
                match anfis_firmware::bridge::generate(&fis, &source(), &opts) {
                    Ok(g) => made.push((lang, variant, name, g)),
                    // A model codegen cannot represent (an output beyond f32) is refused
                    // with a message; that is a valid answer, counted below.
                    Err(e) => {
                        let msg = e.to_string();
                        assert!(
                            msg.contains("not representable") && msg.len() < 400,
                            "codegen refused a valid model: {msg}\n{text}"
                        );
                        refused += 1;
                        made.clear();
                        break;
                    }
                }
            }
            if made.is_empty() {
                break;
            }
        }
        if made.is_empty() {
            continue;
        }
        accepted += 1;
        for (lang, variant, name, g) in made {
            for (file, body) in &g.files {
                std::fs::write(dir.join(file), body).unwrap();
            }
            // The stated bound is measured on probes; between them, f32 rounding of the
            // output and of the inputs adds a few ulps of the output scale.
            let tol = if variant == Variant::Eval { 4.0 } else { 1.5 } * g.max_abs_error
                + 1e-5 * scale.max(f64::MIN_POSITIVE);
            let cases = if lang == Lang::C {
                &mut c_cases
            } else {
                &mut rust_cases
            };
            cases.push(Case {
                name,
                text: text.clone(),
                vectors: vectors.clone(),
                want: want.clone(),
                tol,
            });
        }
    }
    assert!(
        refused * 4 < tried,
        "codegen refused {refused} of {tried} generated models"
    );
    let mut failures = Vec::new();
    let san = compile_c(
        &dir,
        &c_cases,
        &[
            "-O1",
            "-g",
            "-fsanitize=address,undefined,float-cast-overflow",
            "-fno-sanitize-recover=all",
        ],
        "san",
    );
    failures.extend(check_output("C (ASan+UBSan)", &san, &c_cases, &dir));
    let fast = compile_c(&dir, &c_cases, &["-O2", "-ffast-math"], "fast");
    failures.extend(check_output("C (-ffast-math)", &fast, &c_cases, &dir));
    std::fs::write(dir.join("main.rs"), rust_main(&rust_cases)).unwrap();
    cmd(Command::new("rustc").current_dir(&dir).args([
        "--edition",
        "2021",
        "-C",
        "opt-level=1",
        "-C",
        "debug-assertions=on",
        "-C",
        "overflow-checks=on",
        "-D",
        "warnings",
        "-A",
        "unused",
        "main.rs",
        "-o",
        "rs",
    ]));
    let rs = cmd(&mut Command::new(dir.join("rs")));
    failures.extend(check_output(
        "Rust (debug assertions)",
        &rs,
        &rust_cases,
        &dir,
    ));
    assert!(
        failures.is_empty(),
        "{} of {} evaluations wrong ({accepted} models of {tried} generated):\n{}",
        failures.len(),
        3 * c_cases.iter().map(|c| c.vectors.len()).sum::<usize>(),
        failures[..failures.len().min(20)].join("\n")
    );
}
