//! Mamdani and multi-output inference against MATLAB's published results, hand-computed
//! aggregates and the file formats' round trips.

use std::path::Path;

use anfis::fis::*;
use anfis::format::{fis_text, model};

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data")
        .join(name)
}

fn read(name: &str) -> Fis {
    fis_text::read(&data(name)).unwrap()
}

#[test]
fn tipper_matches_matlabs_published_evalfis() {
    // MATLAB's evalfis reference page: fis = readfis('tipper'); evalfis(fis, [1 2])
    // returns 5.5586 (printed to four decimals).
    let fis = read("tipper.fis");
    assert_eq!(fis.kind, FisType::Mamdani);
    let y = fis.eval(&[1.0, 2.0]);
    assert!((y - 5.5586).abs() < 5e-5, "{y}");
}

#[test]
fn defuzz_matches_the_trapezoid_of_matlabs_defuzz_page() {
    // MATLAB's defuzz reference page: x = -10:0.1:10, mf = trapmf(x, [-10 -8 -4 7]).
    // Analytically the centroid is -34.5/10.5 = -3.2857; the plateau [-8, -4] gives mom
    // -6, som (smallest magnitude) -4, lom -8; the bisector, where half of the area 10.5
    // lies left, is at -4 + d with d − d²/22 = 0.25, d = 0.2529, on the 0.1 grid the first
    // point past it.
    let x: Vec<f64> = (0..=200).map(|k| -10.0 + 0.1 * k as f64).collect();
    let t = Mf::new(MfKind::Trap, &[-10.0, -8.0, -4.0, 7.0]);
    let mu: Vec<f64> = x.iter().map(|&v| t.eval(v)).collect();
    let d = |m| defuzzify(m, &x, &mu).unwrap();
    assert!((d(Defuzz::Centroid) + 34.5 / 10.5).abs() < 1e-9);
    assert!((d(Defuzz::Mom) + 6.0).abs() < 0.05, "{}", d(Defuzz::Mom));
    assert!(
        (d(Defuzz::Som) + 4.0).abs() < 0.1 + 1e-9,
        "{}",
        d(Defuzz::Som)
    );
    assert!(
        (d(Defuzz::Lom) + 8.0).abs() < 0.1 + 1e-9,
        "{}",
        d(Defuzz::Lom)
    );
    let b = d(Defuzz::Bisector);
    assert!((-3.75..=-3.65).contains(&b), "{b}");
    // An empty set has no defuzzified value (the caller uses the midpoint).
    assert_eq!(defuzzify(Defuzz::Centroid, &x, &vec![0.0; x.len()]), None);
}

/// One input on [0, 1] with two triangles; one output on [0, 10] with two triangles;
/// rule 1: low → small, rule 2: high → NOT big (weight 0.5).
fn tiny(imp: ImpMethod, agg: AggMethod) -> Fis {
    Fis {
        name: "tiny".into(),
        kind: FisType::Mamdani,
        inputs: vec![Input {
            name: "x".into(),
            range: [0.0, 1.0],
            mfs: vec![
                InputMf {
                    name: "low".into(),
                    mf: Mf::new(MfKind::Tri, &[-1.0, 0.0, 1.0]),
                },
                InputMf {
                    name: "high".into(),
                    mf: Mf::new(MfKind::Tri, &[0.0, 1.0, 2.0]),
                },
            ],
        }],
        outputs: vec![Output {
            name: "y".into(),
            range: [0.0, 10.0],
            mfs: vec![
                OutputMf {
                    name: "small".into(),
                    consequent: Consequent::Set(Mf::new(MfKind::Tri, &[0.0, 0.0, 10.0])),
                },
                OutputMf {
                    name: "big".into(),
                    consequent: Consequent::Set(Mf::new(MfKind::Tri, &[0.0, 10.0, 10.0])),
                },
            ],
        }],
        rules: vec![
            Rule {
                antecedent: vec![1],
                consequents: vec![1],
                weight: 1.0,
                connective: Connective::And,
            },
            Rule {
                antecedent: vec![2],
                consequents: vec![-2],
                weight: 0.5,
                connective: Connective::And,
            },
        ],
        and_method: AndMethod::Min,
        or_method: OrMethod::Max,
        imp_method: imp,
        agg_method: agg,
        defuzz: Defuzz::Centroid,
        num_sample_points: 11,
    }
    .check()
    .unwrap()
}

#[test]
fn aggregates_by_hand() {
    // At x = 0.3: w1 = 0.7, w2 = 0.5 · 0.3 = 0.15. At y = k (k = 0..10):
    // small(y) = 1 − k/10, NOT big(y) = 1 − k/10 too.
    let x = [0.3];
    for (imp, agg) in [
        (ImpMethod::Min, AggMethod::Max),
        (ImpMethod::Prod, AggMethod::Sum),
        (ImpMethod::Min, AggMethod::ProbOr),
        (ImpMethod::Prod, AggMethod::Max),
    ] {
        let fis = tiny(imp, agg);
        let mut ev = Evaluator::new(&fis);
        let got = ev.aggregate(&x, 0).unwrap().to_vec();
        assert_eq!(
            fis.sample_points(0),
            (0..11).map(|k| k as f64).collect::<Vec<_>>()
        );
        for (k, g) in got.iter().enumerate() {
            let s = 1.0 - k as f64 / 10.0;
            let (w1, w2) = (0.7, 0.5 * 0.3);
            let imp_of = |w: f64| match imp {
                ImpMethod::Min => w.min(s),
                ImpMethod::Prod => w * s,
            };
            let (a, b) = (imp_of(w1), imp_of(w2));
            let want = match agg {
                AggMethod::Max => a.max(b),
                AggMethod::Sum => a + b,
                AggMethod::ProbOr => a + b - a * b,
            };
            assert!(
                (g - want).abs() < 1e-15,
                "{imp:?} {agg:?} y = {k}: {g} vs {want}"
            );
        }
        let ys = fis.sample_points(0);
        let c: f64 = got.iter().zip(&ys).map(|(m, y)| m * y).sum::<f64>() / got.iter().sum::<f64>();
        assert!((fis.eval(&x) - c).abs() < 1e-12);
    }
}

#[test]
fn no_rule_for_an_output_gives_its_midpoint() {
    // Outside both input triangles' support nothing fires: the midpoint, per output.
    let fis = tiny(ImpMethod::Min, AggMethod::Max);
    assert_eq!(fis.eval(&[-2.0]), 5.0);
    // An output set outside its range: rules fire, the aggregate is empty, the midpoint.
    let mut f = fis.clone();
    f.outputs[0].mfs[0].consequent = Consequent::Set(Mf::new(MfKind::Tri, &[20.0, 21.0, 22.0]));
    f.rules.truncate(1);
    assert_eq!(f.eval(&[0.2]), 5.0);
    // Two outputs: rules that name only the first leave the second at its midpoint.
    let sys = read("sugeno_2out.fis");
    let mut only_first = sys.clone();
    for r in &mut only_first.rules {
        r.consequents[1] = 0;
    }
    only_first.rules[0].consequents[0] = 1;
    let y = only_first.eval_all(&[0.5, 5.0]);
    assert_eq!(y[1], only_first.outputs[1].midpoint());
}

#[test]
fn multi_output_sugeno_skips_dont_care_consequents_per_output() {
    // Output j averages over the rules that name an MF for j (R2018b-and-later evalfis).
    let fis = read("sugeno_2out.fis");
    let x = [0.7, 4.0];
    let mu = |i: usize, j: usize| fis.inputs[i].mfs[j].mf.eval(x[i]);
    let w: Vec<f64> = fis
        .rules
        .iter()
        .map(|r| {
            let terms: Vec<f64> = r
                .antecedent
                .iter()
                .enumerate()
                .filter(|(_, a)| **a != 0)
                .map(|(i, &a)| {
                    let m = mu(i, a.unsigned_abs() as usize - 1);
                    if a < 0 {
                        1.0 - m
                    } else {
                        m
                    }
                })
                .collect();
            let s = match r.connective {
                Connective::And => terms.iter().product::<f64>(),
                Connective::Or => terms.iter().fold(0.0, |a, b| a + b - a * b),
            };
            r.weight * s
        })
        .collect();
    let y = fis.eval_all(&x);
    for j in 0..2 {
        let (mut num, mut den) = (0.0, 0.0);
        for (r, rule) in fis.rules.iter().enumerate() {
            let c = rule.consequents[j];
            if c == 0 {
                continue;
            }
            num += w[r] * fis.outputs[j].mfs[c as usize - 1].consequent.eval(&x);
            den += w[r];
        }
        assert!(
            (y[j] - num / den).abs() < 1e-12,
            "output {j}: {} vs {}",
            y[j],
            num / den
        );
    }
}

#[test]
fn fis_and_json_round_trip_losslessly() {
    for name in [
        "tipper.fis",
        "mamdani_3out.fis",
        "sugeno_2out.fis",
        "mixed.fis",
    ] {
        let fis = read(name);
        let text = fis_text::to_text(&fis).unwrap();
        let back = fis_text::parse(Path::new(name), &text).unwrap();
        assert_eq!(back, fis, "{name} through .fis");
        let json = model::to_json(&fis, None);
        let again = model::parse(Path::new(name), &json).unwrap().fis;
        assert_eq!(again, fis, "{name} through JSON");
        let version = if fis.is_single_sugeno() { 1 } else { 2 };
        assert!(
            json.contains(&format!("\"version\": {version}")),
            "{name}: expected version {version}"
        );
        if version == 2 {
            assert!(json.contains("\"outputs\""), "{name}");
        }
    }
    // Sample points that a .fis cannot hold are refused on export, kept by JSON.
    let mut fis = read("tipper.fis");
    fis.num_sample_points = 201;
    let e = fis_text::to_text(&fis).unwrap_err().to_string();
    assert!(e.contains("num_sample_points"), "{e}");
    let json = model::to_json(&fis, None);
    assert!(json.contains("\"num_sample_points\": 201"));
    assert_eq!(model::parse(Path::new("t"), &json).unwrap().fis, fis);
}

#[test]
fn type_and_consequents_must_agree() {
    let mut fis = read("tipper.fis");
    fis.kind = FisType::Sugeno;
    fis.defuzz = Defuzz::WtAver;
    let e = fis.validate().unwrap_err().to_string();
    assert!(
        e.contains("output 1") && e.contains("linear or constant"),
        "{e}"
    );
    let mut fis = read("tipper.fis");
    fis.defuzz = Defuzz::WtAver;
    let e = fis.validate().unwrap_err().to_string();
    assert!(e.contains("centroid"), "{e}");
    let mut fis = read("sugeno_2out.fis");
    fis.rules[0].consequents[1] = -1;
    let e = fis.validate().unwrap_err().to_string();
    assert!(e.contains("rule 1") && e.contains("negated"), "{e}");
    let mut fis = read("sugeno_2out.fis");
    fis.outputs[1].name = fis.outputs[0].name.clone();
    let e = fis.validate().unwrap_err().to_string();
    assert!(e.contains("unique"), "{e}");
}

#[test]
fn fll_round_trips_every_kind() {
    use anfis::format::fll;
    for name in [
        "tipper.fis",
        "mamdani_3out.fis",
        "sugeno_2out.fis",
        "mixed.fis",
    ] {
        let fis = read(name);
        let text = fll::to_text(&fis).unwrap();
        let (back, warnings) = fll::parse(Path::new(name), &text).unwrap();
        assert!(warnings.is_empty(), "{name}: {warnings:?}");
        assert_eq!(back, fis, "{name} through FLL:\n{text}");
    }
}

#[test]
fn fcl_tipper_is_matlabs_tipper() {
    // tests/data/tipper.fcl writes MATLAB's tipper with FCL point lists (shoulders
    // included) and jFuzzyLogic's gauss terms: the same system, rule for rule.
    let (fcl, warnings) = anfis::format::fcl::read(&data("tipper.fcl")).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(fcl, read("tipper.fis"));
    assert!((fcl.eval(&[1.0, 2.0]) - 5.5586).abs() < 5e-5);
}

#[test]
fn what_fll_and_fcl_cannot_say_in_matlab_terms_is_refused_naming_the_line() {
    let tipper = read("tipper.fis");
    let fll_text = anfis::format::fll::to_text(&tipper).unwrap();
    let fcl_text = std::fs::read_to_string(data("tipper.fcl")).unwrap();
    let line_of = |t: &str, needle: &str| t.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let fll_cases = [
        (
            fll_text.replace(
                "if service is good then tip is average",
                "if service is good and food is rancid or food is delicious then tip is average",
            ),
            "if service is good",
            "mixes",
        ),
        (
            fll_text.replace("if service is good then", "if service is very good then"),
            "very good",
            "hedge",
        ),
        (
            fll_text.replace(
                "term: cheap Triangle 0.0 5.0 10.0",
                "term: cheap Ramp 0.0 10.0",
            ),
            "Ramp",
            "Ramp",
        ),
        (
            fll_text.replace("aggregation: Maximum", "aggregation: DrasticSum"),
            "DrasticSum",
            "aggregation",
        ),
        (
            fll_text.replace("lock-range: false", "lock-range: true"),
            "lock-range: true",
            "clamps",
        ),
    ];
    for (text, at, what) in fll_cases {
        let e = anfis::format::fll::parse(Path::new("t.fll"), &text)
            .unwrap_err()
            .to_string();
        let line = line_of(&text, at);
        assert!(
            e.contains(&format!("t.fll:{line}:")) && e.contains(what),
            "{e}"
        );
    }
    let fcl_cases = [
        (
            fcl_text.replace(
                "TERM cheap := (0, 0) (5, 1) (10, 0);",
                "TERM cheap := (0, 0) (2, 0.5) (5, 1) (10, 0);",
            ),
            "TERM cheap",
            "piecewise-linear",
        ),
        (
            fcl_text
                .replace("METHOD : COG;", "METHOD : LM;")
                .replace("RANGE := (0 .. 30);", "RANGE := (-30 .. 30);"),
            "METHOD",
            "cross 0",
        ),
        (
            fcl_text.replace("ACCU : MAX;", "ACCU : BSUM;"),
            "ACCU",
            "no MATLAB equivalent",
        ),
        (
            fcl_text.replace(
                "RULE 2 : IF service IS good THEN",
                "RULE 2 : IF (service IS good) THEN",
            ),
            "RULE 2",
            "parentheses",
        ),
    ];
    for (text, at, what) in fcl_cases {
        let e = anfis::format::fcl::parse(Path::new("t.fcl"), &text)
            .unwrap_err()
            .to_string();
        let line = line_of(&text, at);
        assert!(
            e.contains(&format!("t.fcl:{line}:")) && e.contains(what),
            "{e}"
        );
    }
    // A DEFAULT that is not the midpoint is read and reported as not applied.
    let (_, w) = anfis::format::fcl::parse(
        Path::new("t.fcl"),
        &fcl_text.replace("DEFAULT := 15;", "DEFAULT := 0;"),
    )
    .unwrap();
    assert!(w.len() == 1 && w[0].contains("not applied"), "{w:?}");
}

#[test]
fn version_2_reads_a_bare_consequent_index_and_names_a_bad_one() {
    let fis = read("tipper.fis");
    let mut v: serde_json::Value = serde_json::from_str(&model::to_json(&fis, None)).unwrap();
    for r in v["rules"].as_array_mut().unwrap() {
        r["consequent"] = r["consequent"][0].clone();
    }
    let text = serde_json::to_string(&v).unwrap();
    assert_eq!(model::parse(Path::new("t.json"), &text).unwrap().fis, fis);
    v["rules"][1]["consequent"] = serde_json::json!("two");
    let e = model::parse(Path::new("t.json"), &serde_json::to_string(&v).unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("t.json") && e.contains("rules[1].consequent"),
        "{e}"
    );
}
