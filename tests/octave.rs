//! The core's inference against an independent implementation: GNU Octave's
//! fuzzy-logic-toolkit (`.ci/run` installs both from Debian), on the toolkit's own example
//! systems and on ours, where the two implement the same semantics.
//!
//! Where they differ, the test changes the system, not the tolerance, and says so:
//! - Octave applies ImpMethod/AggMethod to Sugeno systems (MATLAB does not), so Sugeno
//!   copies get `prod`/`sum`, under which the two agree;
//! - the toolkit spells probor `algebraic_sum`, so the copies Octave reads say that;
//! - Octave's own operators (`einstein_*`) and hedges (fractional rule indices) are not
//!   MATLAB's: copies use prod/probor and whole indices (anfis refuses the originals);
//! - Octave's centroid and bisector integrate with `trapz`, and its som/lom take the
//!   smallest/largest x rather than MATLAB's smallest/largest magnitude, so Mamdani outputs
//!   are compared three ways: the aggregated output set sample by sample; the final output
//!   where both follow the same formula (`mom`, and `centroid` when the aggregate is 0 at
//!   both ends of the range); and, for every method, the core's
//!   output against MATLAB's `defuzz` formula ([`anfis::fis::defuzzify`]) applied to
//!   Octave's aggregate.
//!
//! - the toolkit refuses trapezoids with vertical edges (a = b or c = d), so its copy opens
//!   them by 1e-6, away from every probe point ([`open_shoulders`]);
//! - the toolkit refuses a gbellmf whose exponent b is not an integer (MATLAB does not), so
//!   systems with one are left out.
//!
//! Tolerance: 1e-9 of each output's span (the issue's), aggregates 1e-9 absolute.

use std::path::{Path, PathBuf};
use std::process::Command;

use anfis::fis::{defuzzify, Defuzz, Evaluator, Fis, FisType};

use crate::support::{on_ci, root, tmpdir};

const TOOLKIT: &str = "/usr/share/octave/packages";

/// Octave with the toolkit loaded, or `None` (a failure under CI, which installs them).
fn octave() -> Option<PathBuf> {
    let ok = Command::new("octave")
        .args(["--no-gui", "-q", "--eval", "pkg load fuzzy-logic-toolkit"])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some(PathBuf::from("octave"));
    }
    assert!(
        !on_ci(),
        "GNU Octave with octave-fuzzy-logic-toolkit is missing; .ci/run installs it"
    );
    eprintln!("skipped: GNU Octave with the fuzzy-logic-toolkit is not installed");
    None
}

/// The toolkit's shipped example systems.
fn toolkit_examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(TOOLKIT)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with("fuzzy-logic-toolkit")
        })
        .flat_map(|e| std::fs::read_dir(e.path()).into_iter().flatten().flatten())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "fis"))
        .collect();
    v.sort();
    v
}

/// `text` with a `[System]` key set to `value` (quoted).
fn with_key(text: &str, key: &str, value: &str) -> String {
    text.lines()
        .map(|l| {
            let t = l.trim_start();
            match t.split_once('=') {
                Some((k, _)) if k.trim() == key => format!("{key}='{value}'"),
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// The copy of a toolkit system that MATLAB semantics can read: Octave-only operators
/// replaced, hedges dropped, a Sugeno system's Imp/Agg set to what MATLAB applies.
fn matlab_copy(text: &str) -> (String, Vec<&'static str>) {
    let mut notes = Vec::new();
    let mut t = text.to_string();
    if t.contains("einstein_product") || t.contains("einstein_sum") {
        t = t
            .replace("'einstein_product'", "'prod'")
            .replace("'einstein_sum'", "'probor'");
        notes.push("einstein operators -> prod/probor");
    }
    let mut out = Vec::new();
    let mut in_rules = false;
    for l in t.lines() {
        if l.trim() == "[Rules]" {
            in_rules = true;
            out.push(l.to_string());
            continue;
        }
        if in_rules && l.contains(':') && l.contains('.') {
            let (head, tail) = l.split_once('(').unwrap();
            let whole: String = head
                .split(|c: char| c.is_whitespace() || c == ',')
                .filter(|s| !s.is_empty())
                .map(|s| s.parse::<f64>().unwrap().trunc().to_string())
                .collect::<Vec<_>>()
                .join(" ");
            // The first NumInputs indices are the antecedent: put the comma back.
            out.push(format!("{whole} ({tail}"));
            notes.push("hedges dropped");
            continue;
        }
        out.push(l.to_string());
    }
    t = out.join("\n") + "\n";
    if t.contains("'sugeno'") {
        t = with_key(&with_key(&t, "ImpMethod", "prod"), "AggMethod", "sum");
        notes.push("Sugeno Imp/Agg -> prod/sum");
    }
    notes.dedup();
    (t, notes)
}

/// Puts the comma between antecedent and consequent indices back into rules rewritten by
/// [`matlab_copy`], now that the input count is known.
fn fix_rule_commas(text: &str) -> String {
    let n_in: usize = text
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once('=')?;
            (k.trim() == "NumInputs").then(|| v.trim().parse().ok())?
        })
        .unwrap();
    let mut in_rules = false;
    text.lines()
        .map(|l| {
            if l.trim() == "[Rules]" {
                in_rules = true;
                return l.to_string();
            }
            if !in_rules || l.contains(',') || !l.contains(':') {
                return l.to_string();
            }
            let (head, tail) = l.split_once('(').unwrap();
            let idx: Vec<&str> = head.split_whitespace().collect();
            format!(
                "{}, {} ({tail}",
                idx[..n_in].join(" "),
                idx[n_in..].join(" ")
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

struct Case {
    name: String,
    fis: Fis,
    file: PathBuf,
    inputs: Vec<Vec<f64>>,
}

/// A grid over the input ranges, edges included (Octave refuses inputs beyond them).
fn grid(fis: &Fis) -> Vec<Vec<f64>> {
    let n = fis.n_inputs();
    let per: usize = match n {
        1 => 41,
        2 => 11,
        3 => 5,
        _ => 3,
    };
    let mut out = Vec::new();
    for idx in 0..per.pow(n as u32) {
        let mut rest = idx;
        let mut v = vec![0.0; n];
        for i in (0..n).rev() {
            let k = rest % per;
            rest /= per;
            let [lo, hi] = fis.inputs[i].range;
            v[i] = if k + 1 == per {
                hi
            } else {
                lo + (hi - lo) * k as f64 / (per - 1) as f64
            };
        }
        out.push(v);
    }
    out
}

fn case(dir: &Path, name: &str, text: &str) -> Case {
    let file = dir.join(format!("{name}.fis"));
    std::fs::write(&file, text).unwrap();
    let fis = anfis::format::fis_text::parse(&file, text)
        .unwrap_or_else(|e| panic!("{name}: anfis cannot read the MATLAB copy: {e}"));
    let inputs = grid(&fis);
    Case {
        name: name.to_string(),
        fis,
        file,
        inputs,
    }
}

fn cases(dir: &Path) -> Vec<Case> {
    let mut v = Vec::new();
    let examples = toolkit_examples();
    assert!(
        examples.len() >= 6,
        "the toolkit's example systems are missing: {examples:?}"
    );
    for p in &examples {
        let text = std::fs::read_to_string(p).unwrap();
        let (copy, notes) = matlab_copy(&text);
        let copy = fix_rule_commas(&copy);
        let stem = p.file_stem().unwrap().to_string_lossy().to_string();
        eprintln!(
            "{stem}: {}",
            if notes.is_empty() {
                "as shipped".to_string()
            } else {
                notes.join(", ")
            }
        );
        v.push(case(dir, &format!("toolkit_{stem}"), &copy));
    }
    // (single.fis is left out: its gbellmf exponents are not integers, which the toolkit
    // refuses and MATLAB accepts.)
    for f in ["mixed.fis", "sugeno_2out.fis"] {
        let text = std::fs::read_to_string(root().join("tests/data").join(f)).unwrap();
        v.push(case(dir, f.trim_end_matches(".fis"), &text));
    }
    for f in ["tipper.fis", "mamdani_3out.fis"] {
        let text = std::fs::read_to_string(root().join("tests/data").join(f)).unwrap();
        for imp in ["min", "prod"] {
            for agg in ["max", "sum", "probor"] {
                let t = with_key(&with_key(&text, "ImpMethod", imp), "AggMethod", agg);
                let t = with_key(&t, "DefuzzMethod", "mom");
                let name = format!("{}_{imp}_{agg}", f.trim_end_matches(".fis"));
                v.push(case(dir, &name, &t));
            }
        }
    }
    v
}

/// The toolkit refuses a trapmf with a = b or c = d (MATLAB's vertical edges): its copy
/// moves a down (d up) by 1e-6, which changes μ only on (a − 1e-6, a) — where no probe
/// point lies — and leaves μ(a) = 1 exactly, as MATLAB has it.
fn open_shoulders(text: &str) -> String {
    text.lines()
        .map(|l| {
            let Some(at) = l.find("'trapmf',[") else {
                return l.to_string();
            };
            let start = at + "'trapmf',[".len();
            let end = start + l[start..].find(']').unwrap();
            let mut p: Vec<f64> = l[start..end]
                .split_whitespace()
                .map(|v| v.parse().unwrap())
                .collect();
            if p[0] == p[1] {
                p[0] -= 1e-6;
            }
            if p[2] == p[3] {
                p[3] += 1e-6;
            }
            let list: Vec<String> = p.iter().map(|v| format!("{v:?}")).collect();
            format!("{}{}{}", &l[..start], list.join(" "), &l[end..])
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// One Octave run over every case: per input row, the outputs, then (Mamdani) each
/// output's aggregated set at 101 points.
fn run_octave(dir: &Path, cases: &[Case]) {
    let mut script = String::from("pkg load fuzzy-logic-toolkit\n");
    for c in cases {
        // The toolkit spells MATLAB's probor `algebraic_sum` (the same a + b − ab).
        let text = std::fs::read_to_string(&c.file)
            .unwrap()
            .replace("'probor'", "'algebraic_sum'");
        let text = open_shoulders(&text);
        let octave_file = dir.join(format!("{}.octave.fis", c.name));
        std::fs::write(&octave_file, text).unwrap();
        let inp = dir.join(format!("{}.in", c.name));
        let rows: Vec<String> = c
            .inputs
            .iter()
            .map(|r| {
                r.iter()
                    .map(|v| format!("{v:?}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect();
        std::fs::write(&inp, rows.join("\n") + "\n").unwrap();
        script.push_str(&format!(
            "fis = readfis('{}');\nX = load('{}');\nfid = fopen('{}', 'w');\nfor i = 1:rows(X)\n  [y, ri, ro, fo] = evalfis(X(i, :), fis, 101);\n  fprintf(fid, '%.17g ', y);\n  if strcmp(fis.type, 'mamdani')\n    fprintf(fid, '%.17g ', fo(:));\n  end\n  fprintf(fid, '\\n');\nend\nfclose(fid);\n",
            octave_file.display(),
            inp.display(),
            dir.join(format!("{}.out", c.name)).display()
        ));
    }
    let m = dir.join("run.m");
    std::fs::write(&m, script).unwrap();
    let o = Command::new("octave")
        .args(["--no-gui", "-q", "--no-window-system"])
        .arg(&m)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "octave failed:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Whether `method` picks its sample the same way under a change of the aggregate at the
/// last bits: the two implementations sample the range by different roundings of the
/// same `linspace`, so a maximum or a half-area crossing within 1e-9 of another sample is
/// decided by an ulp, not by the semantics. (A centroid is always decided.)
fn decided(method: Defuzz, agg: &[f64]) -> bool {
    let peak = agg.iter().copied().fold(0.0, f64::max);
    match method {
        Defuzz::Mom | Defuzz::Som | Defuzz::Lom => {
            agg.iter().all(|&v| v == peak || v < peak - 1e-9)
        }
        Defuzz::Bisector => {
            let total: f64 = agg.iter().sum();
            let mut acc = 0.0;
            agg.iter().all(|&v| {
                acc += v;
                (acc - total / 2.0).abs() > 1e-9 * total.max(1.0)
            })
        }
        _ => true,
    }
}

#[test]
fn inference_matches_octaves_fuzzy_logic_toolkit() {
    if octave().is_none() {
        return;
    }
    let dir = tmpdir("octave");
    let cases = cases(&dir);
    run_octave(&dir, &cases);
    let methods = [
        Defuzz::Centroid,
        Defuzz::Bisector,
        Defuzz::Mom,
        Defuzz::Som,
        Defuzz::Lom,
    ];
    let mut compared = 0usize;
    let mut own = 0usize;
    let mut undecided = 0usize;
    let mut methods_compared = 0usize;
    for c in &cases {
        let text = std::fs::read_to_string(dir.join(format!("{}.out", c.name))).unwrap();
        let m = c.fis.n_outputs();
        let mut ev = Evaluator::new(&c.fis);
        let mut ours = vec![0.0; m];
        assert_eq!(text.lines().count(), c.inputs.len(), "{}", c.name);
        for (x, line) in c.inputs.iter().zip(text.lines()) {
            let vals: Vec<f64> = line
                .split_whitespace()
                .map(|s| match s {
                    "NaN" | "-NaN" => f64::NAN,
                    s => s.parse().unwrap(),
                })
                .collect();
            ev.eval_all(x, &mut ours);
            for j in 0..m {
                let out = &c.fis.outputs[j];
                let tol = 1e-9 * (out.range[1] - out.range[0]).max(1e-300);
                let theirs = vals[j];
                if c.fis.kind == FisType::Sugeno {
                    if theirs.is_nan() {
                        // Octave divides 0 by 0 where no rule fires; MATLAB and anfis
                        // give the midpoint.
                        assert_eq!(ours[j], out.midpoint(), "{} at {x:?}", c.name);
                    } else {
                        assert!(
                            (ours[j] - theirs).abs() <= tol,
                            "{} output {} at {x:?}: anfis {} Octave {theirs}",
                            c.name,
                            j + 1,
                            ours[j]
                        );
                    }
                    compared += 1;
                    continue;
                }
                let p = c.fis.num_sample_points;
                let agg_theirs = &vals[m + j * p..m + (j + 1) * p];
                let agg_ours = ev.aggregate(x, j).unwrap().to_vec();
                for k in 0..p {
                    assert!(
                        (agg_ours[k] - agg_theirs[k]).abs() <= 1e-9,
                        "{} output {} at {x:?}, sample {k}: aggregate {} vs Octave {}",
                        c.name,
                        j + 1,
                        agg_ours[k],
                        agg_theirs[k]
                    );
                }
                let fired = agg_theirs.iter().any(|&v| v > 0.0);
                // Octave's own output where its formula is MATLAB's: mom always; the
                // centroid when the aggregate is 0 at both ends (trapz then equals the sum).
                let agree = match c.fis.defuzz {
                    Defuzz::Mom => true,
                    Defuzz::Centroid => agg_theirs[0] == 0.0 && agg_theirs[p - 1] == 0.0,
                    _ => false,
                };
                if fired
                    && agree
                    && decided(c.fis.defuzz, &agg_ours)
                    && decided(c.fis.defuzz, agg_theirs)
                {
                    assert!(
                        (ours[j] - theirs).abs() <= tol,
                        "{} output {} at {x:?}: {:?} {} vs Octave {theirs}",
                        c.name,
                        j + 1,
                        c.fis.defuzz,
                        ours[j]
                    );
                    own += 1;
                }
                // Every method: the core against MATLAB's defuzz of Octave's aggregate.
                let ys = c.fis.sample_points(j);
                for method in methods {
                    if !(decided(method, &agg_ours) && decided(method, agg_theirs)) {
                        undecided += 1;
                        continue;
                    }
                    let mut f = c.fis.clone();
                    f.defuzz = method;
                    let got = f.eval_all(x)[j];
                    let want = defuzzify(method, &ys, agg_theirs).unwrap_or(out.midpoint());
                    assert!(
                        (got - want).abs() <= tol,
                        "{} output {} at {x:?}, {method:?}: {got} vs MATLAB's defuzz of Octave's aggregate {want}",
                        c.name,
                        j + 1
                    );
                    methods_compared += 1;
                }
                compared += 1;
            }
        }
    }
    assert!(compared > 4000, "only {compared} outputs compared");
    assert!(
        own > 1000,
        "only {own} Mamdani outputs compared with Octave's own"
    );
    eprintln!(
        "{compared} outputs, {own} against Octave's own defuzzification, {methods_compared} defuzzifications of Octave's aggregate; {undecided} left out as undecided at the last bit"
    );
    assert!(
        undecided * 20 < methods_compared,
        "{undecided} undecided of {methods_compared}"
    );
}
