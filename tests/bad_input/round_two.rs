//! The second round of hostile input (issue 22): names that resolved silently to the
//! first of two, properties given twice, trailing text and positional arrays in JSON,
//! models flown for what they are not, reserved names, overflowing numbers, and flags that
//! were ignored silently. Each case is run by the suite's one runner.

use super::{case, json_edit, text, Case};

/// FLL text of MATLAB's tipper with `from` replaced by `to` (once).
fn fll_with(from: &str, to: &str) -> String {
    let t = "Engine: tipper\nInputVariable: service\n  enabled: true\n  range: 0.0 10.0\n  lock-range: false\n  term: poor Gaussian 0.0 1.5\n  term: good Gaussian 5.0 1.5\nOutputVariable: tip\n  enabled: true\n  range: 0.0 30.0\n  lock-range: false\n  aggregation: Maximum\n  defuzzifier: Centroid 101\n  default: nan\n  lock-previous: false\n  term: cheap Triangle 0.0 5.0 10.0\n  term: generous Triangle 20.0 25.0 30.0\nRuleBlock: rules\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n  activation: General\n  rule: if service is poor then tip is cheap\n  rule: if service is good then tip is generous\n";
    assert!(t.contains(from), "no `{from}`");
    t.replacen(from, to, 1)
}

/// FCL text of MATLAB's tipper (tests/data/tipper.fcl) with `from` replaced by `to`.
fn fcl_with(from: &str, to: &str) -> String {
    let t = text("tests/data/tipper.fcl");
    assert!(t.contains(from), "tipper.fcl has no `{from}`");
    t.replacen(from, to, 1)
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

pub(super) fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    let export = "export --model @/m.EXT --format json --out @/out.json";
    // 1. Two MFs of one variable with one name: a rule naming it would bind to either.
    for (name, file, ext, want) in [
        // (.fis MFs of one name are legal — rules refer to them by index — and read:
        // round_three's `duplicate_mf_names_read_from_fis_as_rules_by_index`.)
        (
            "dup names: FLL term",
            leak(fll_with("term: good", "term: poor")),
            "fll",
            "names must be unique",
        ),
        (
            "dup names: FCL TERM",
            leak(fcl_with("TERM good", "TERM poor")),
            "fcl",
            "names must be unique",
        ),
        // 2. A property given twice: the last silently won.
        (
            "repeated: FLL range",
            leak(fll_with(
                "  range: 0.0 10.0\n",
                "  range: 0.0 10.0\n  range: 0.0 5.0\n",
            )),
            "fll",
            "given a second time",
        ),
        (
            "repeated: FLL conjunction",
            leak(fll_with(
                "  conjunction: Minimum\n",
                "  conjunction: Minimum\n  conjunction: AlgebraicProduct\n",
            )),
            "fll",
            "given a second time",
        ),
        (
            "repeated: FCL RANGE",
            leak(fcl_with(
                "RANGE := (0 .. 10);",
                "RANGE := (0 .. 10); RANGE := (0 .. 5);",
            )),
            "fcl",
            "RANGE given a second time",
        ),
        (
            "repeated: FCL METHOD",
            leak(fcl_with("METHOD : COG;", "METHOD : COG; METHOD : COA;")),
            "fcl",
            "METHOD given a second time",
        ),
        (
            "repeated: FCL AND",
            leak(fcl_with("AND : MIN;", "AND : MIN; AND : PROD;")),
            "fcl",
            "AND given a second time",
        ),
        // 3. The Engine block holds only a description.
        (
            "FLL Engine: unknown property",
            leak(fll_with(
                "Engine: tipper\n",
                "Engine: tipper\n  wibble: 1\n",
            )),
            "fll",
            "unknown Engine property `wibble`",
        ),
        (
            "FLL Engine: stray rule",
            leak(fll_with(
                "Engine: tipper\n",
                "Engine: tipper\n  rule: if a is b then c is d\n",
            )),
            "fll",
            "unknown Engine property `rule`",
        ),
    ] {
        let f = format!("m.{ext}");
        v.push(case(
            name,
            &[(leak(f), file)],
            leak(export.replace("EXT", ext)),
            &[want],
        ));
    }
    // 4. A header of 100,000 columns (quadratic before): read in linear time, refused for
    // the columns it lacks, the message bounded.
    let wide: String = (0..100_000)
        .map(|k| format!("c{k}"))
        .collect::<Vec<_>>()
        .join(",");
    let row: String = vec!["0"; 100_000].join(",");
    v.push(case(
        "eval: 100k columns",
        &[("in.csv", leak(format!("{wide}\n{row}\n")))],
        "eval --model %/tests/data/tipper.fis --input @/in.csv --out @/out.csv",
        &["has no column named `service`"],
    ));
    // 5. Models flown for what they are not.
    v.push(case(
        "codegen --target: the altitude model",
        &[],
        "codegen --target ardupilot --model %/datasets/models/altitude.json --out-dir @/outdir",
        &["provenance.loops", "the autopilot glue"],
    ));
    let alt = text("datasets/models/altitude-imitation.json");
    let att = text("datasets/models/attitude-imitation.json");
    v.push(case(
        "tune: the two models swapped",
        &[("sw/altitude.json", leak(att.clone())), ("sw/attitude.json", leak(alt.clone()))],
        "tune --controller anfis --models @/sw --config %/datasets/tune.json --out-dir @/outdir --quiet",
        &["provenance.loops"],
    ));
    // 6. Names C reserves, or that shadow a standard header.
    for n in ["_", "_math", "_stdint", "math", "stdint", "assert", "errno"] {
        v.push(case(
            leak(format!("codegen --name {n}")),
            &[],
            leak(format!("codegen --model %/tests/data/tipper.fis --lang c --variant eval --name {n} --out-dir @/outdir")),
            &["--name"],
        ));
    }
    // 7. One JSON value per file, fields by name.
    let tune = text("datasets/tune.json");
    for (name, body, want) in [
        (
            "tune config: trailing word",
            leak(format!("{} x", tune.trim())),
            "text after the JSON value",
        ),
        (
            "tune config: second object",
            leak(format!("{}{{\"flights\": 9999}}", tune.trim())),
            "text after the JSON value",
        ),
        (
            "tune config: an array",
            "[20241214, 2]",
            "an array where named fields",
        ),
        (
            "tune config: empty array",
            "[]",
            "an array where named fields",
        ),
    ] {
        v.push(case(
            name,
            &[("t.json", body)],
            "tune --controller pd --config @/t.json --out-dir @/outdir --quiet",
            &["t.json", want],
        ));
    }
    for (name, file, args) in [
        ("plant: an array", "p.json", "design --plant @/p.json"),
        ("gains: an array", "g.json", "design --gains @/g.json"),
        (
            "timings: an array",
            "b.json",
            "identify bifilar --timings @/b.json",
        ),
        (
            "sweep: an array",
            "s.json",
            "collect --config @/s.json --out-dir @/outdir --quiet",
        ),
        (
            "pipeline: an array",
            "c.json",
            "pipeline --config @/c.json --out-dir @/outdir --quiet",
        ),
    ] {
        v.push(case(name, &[(file, "[0.9]")], args, &[file, "array"]));
    }
    // 8. Numbers that overflow the formula.
    let bifilar = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut b = serde_json::json!({"mass": 0.9, "string_length": 0.24, "string_distance": 0.21,
            "timings": {"x": [12.15], "y": [12.76], "z": [13.32]}});
        edit(&mut b);
        leak(b.to_string())
    };
    v.push(case(
        "bifilar: string distance 1e300",
        &[("b.json", bifilar(&|b| b["string_distance"] = 1e300.into()))],
        "identify bifilar --timings @/b.json --json",
        &["string_distance"],
    ));
    v.push(case(
        "bifilar: a timing of 1e300 s",
        &[(
            "b.json",
            bifilar(&|b| b["timings"]["x"] = serde_json::json!([1e300])),
        )],
        "identify bifilar --timings @/b.json --json",
        &["timings.x"],
    ));
    // 10. The right field named, once, numbers short.
    let tuned_att = |edit: &dyn Fn(&mut serde_json::Value)| {
        leak(json_edit("datasets/models/attitude.json", |m| edit(m)))
    };
    for (name, value) in [
        ("theta input gain -1", -1.0),
        ("theta input gain 1e300", 1e300),
    ] {
        v.push(case(
            leak(format!("models: {name}")),
            &[
                (
                    "m/altitude.json",
                    leak(text("datasets/models/altitude.json")),
                ),
                (
                    "m/attitude.json",
                    tuned_att(&|m| {
                        m["provenance"]["axis_gains"]["theta"]["input_gains"][0] = value.into()
                    }),
                ),
            ],
            "simulate --controller anfis --models @/m --init z=1",
            &["provenance.axis_gains.theta.input_gains[0]"],
        ));
    }
    v.push(case(
        "tune config: attitude design",
        &[("t.json", leak(json_edit("datasets/tune.json", |t| {
            t["pd_start"] = serde_json::json!({"name": "x", "design": {"attitude": {"wn": -1, "zeta": 0.8}}});
        })))],
        "tune --controller pd --config @/t.json --out-dir @/outdir --quiet",
        &["pd_start.design.attitude"],
    ));
    v.push(case(
        "train: a Mamdani start",
        &[("d.csv", "service,food,tip\n1,2,3\n2,3,4\n3,4,5\n")],
        "train --data @/d.csv --init-model %/tests/data/tipper.fis --out @/out.json --quiet",
        &["--init-model"],
    ));
    v.push(case(
        "codegen: filter N 1e300",
        &[],
        "codegen --model %/datasets/models/altitude.json --lang c --variant eval --controller --filter-n 1e300 --out-dir @/outdir",
        &["--filter-n", "1.000000e300"],
    ));
    // Flags that were ignored silently.
    v.push(case(
        "codegen --axis on a model without per-axis gains",
        &[],
        "codegen --model %/datasets/models/altitude.json --lang c --variant eval --axis phi --out-dir @/outdir",
        &["--axis", "no per-axis gains"],
    ));
    v.push(case(
        "simulate --gains with --controller anfis",
        &[],
        "simulate --controller anfis --gains %/datasets/models/pd-tuned.json --init z=1",
        &["--gains"],
    ));
    v.push(case(
        "simulate --stage-length without --open-loop",
        &[],
        "simulate --controller pd --stage-length 0.5",
        &["--open-loop"],
    ));
    v.push(case(
        "simulate --setpoint z=1e300",
        &[],
        "simulate --controller pd --setpoint z=1e300",
        &["--setpoint z"],
    ));
    v
}
