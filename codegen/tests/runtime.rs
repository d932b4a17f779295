//! The shipped runtime's math, the table orientation, names and option checks.

use anfis_codegen::rt::approx;
use anfis_codegen::*;

#[test]
fn exp_ln_pow_error_bounds() {
    // The bounds stated in runtime/math.rs, against f64 libm over the ranges MFs use:
    // exp relative ≤ 1e-6, ln ≤ 3e-7 + 2⁻²³·|ln x|, pow relative ≤ 1.5e-7·(1 + |y ln x|).
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..200_000 {
        let x = -87.0 + 175.0 * k as f64 / 200_000.0;
        let got = approx::exp(x as f32) as f64;
        let want = (x as f32 as f64).exp();
        worst.0 = worst.0.max(((got - want) / want).abs());
        let y = 1e-30f64 * (1e60f64).powf(k as f64 / 200_000.0);
        let got = approx::ln(y as f32) as f64;
        let want = (y as f32 as f64).ln();
        worst.1 = worst
            .1
            .max((got - want).abs() - 2f64.powi(-23) * want.abs());
    }
    for &b in &[0.3f32, 1.0, 1.7, 2.5, 4.0, 8.0] {
        for k in 1..20_000 {
            let t = k as f32 * 5e-4; // t² of a gbell, 0 < t ≤ 10
            let got = approx::pow(t, b) as f64;
            let want = (t as f64).powf(b as f64);
            if want > 1e-30 && want < 1e30 {
                let allowed = 1.5e-7 * (1.0 + (b as f64 * (t as f64).ln()).abs());
                worst.2 = worst.2.max(((got - want) / want).abs() / allowed);
            }
        }
    }
    assert!(worst.0 <= 1e-6, "exp relative error {}", worst.0);
    assert!(worst.1 <= 3e-7, "ln error beyond 2^-23·|ln x|: {}", worst.1);
    assert!(
        worst.2 <= 1.0,
        "pow error beyond 1.5e-7·(1 + |y ln x|): ratio {}",
        worst.2
    );
    assert_eq!(approx::exp(-200.0), 0.0);
    assert!(approx::ln(0.0).is_infinite());
}

/// f(x, y) = 3x − 0.5y + 1 as a one-rule Sugeno system: bilinear interpolation is exact,
/// so any transposition or misplaced stride shows at once.
fn plane(x_range: [f64; 2], y_range: [f64; 2]) -> SystemSpec {
    let inp = |name: &str, r: [f64; 2]| InputSpec {
        name: name.into(),
        range: r,
        mfs: vec![MfSpec {
            family: Family::Trap,
            params: vec![r[0] - 1.0, r[0] - 1.0, r[1] + 1.0, r[1] + 1.0],
        }],
    };
    SystemSpec {
        name: "plane".into(),
        inputs: vec![inp("x", x_range), inp("y", y_range)],
        outputs: vec![OutputSpec {
            name: "z".into(),
            range: [-100.0, 100.0],
            terms: vec![ConsequentSpec::Linear(vec![3.0, -0.5, 1.0])],
        }],
        rules: vec![RuleSpec {
            antecedent: vec![1, 1],
            consequents: vec![1],
            weight: 1.0,
            or: false,
        }],
        and_min: false,
        or_max: false,
        inference: Inference::Sugeno { wtsum: false },
    }
}

fn src() -> Source {
    Source {
        file: "test".into(),
        sha256: "0".repeat(64),
    }
}

#[test]
fn asymmetric_non_square_tables_are_not_transposed() {
    let spec = plane([0.0, 1.0], [-5.0, 20.0]);
    let f = |x: &[f64]| 3.0 * x[0] - 0.5 * x[1] + 1.0;
    let opts = Options {
        lang: Lang::Rust,
        variant: Variant::Lut(LutSizing::Size(vec![3, 7])),
        name: "plane".into(),
        controller: None,
    };
    let (model, size) =
        EmitModel::build(&spec, &mut |x: &[f64], y: &mut [f64]| y[0] = f(x), &opts).unwrap();
    assert_eq!(size, Some(vec![3, 7]));
    let emit::EmitKind::Lut(t) = &model.kind else {
        panic!("lut")
    };
    // Row-major, first input slowest: entry (i, j) = f(x_i, y_j).
    assert_eq!(t.values.len(), 21);
    assert_eq!(t.values[0], f(&[0.0, -5.0]) as f32);
    assert_eq!(t.values[6], f(&[0.0, 20.0]) as f32);
    assert_eq!(t.values[7], f(&[0.5, -5.0]) as f32);
    assert_eq!(t.values[20], f(&[1.0, 20.0]) as f32);
    let (bound, probes) = measure::lut_error_of(
        &mut |x: &[f64], y: &mut [f64]| y[0] = f(x),
        t,
        &model.lo,
        &model.hi,
    );
    assert!(probes > 1000);
    assert!(
        bound[0] < 1e-5,
        "a plane interpolates exactly; bound {bound:?}"
    );
}

#[test]
fn lut_error_target_picks_a_grid_that_meets_it() {
    // A curved surface: the chosen grid must meet the target, the next smaller must not.
    let mut spec = plane([-2.0, 3.0], [0.0, 1.0]);
    spec.inputs[0].mfs = vec![MfSpec {
        family: Family::Gauss,
        params: vec![1.0, 0.0],
    }];
    spec.outputs[0].terms = vec![ConsequentSpec::Constant(2.0)];
    spec.rules[0].antecedent = vec![1, 0];
    // One rule, wtaver: output is the constant wherever it fires; use wtsum to see μ.
    spec.inference = Inference::Sugeno { wtsum: true };
    let f = |x: &[f64]| 2.0 * (-x[0] * x[0] / 2.0).exp();
    let target = 1e-3;
    let opts = Options {
        lang: Lang::C,
        variant: Variant::Lut(LutSizing::MaxError(target)),
        name: "g".into(),
        controller: None,
    };
    let g = generate(
        &spec,
        &mut |x: &[f64], y: &mut [f64]| y[0] = f(x),
        &src(),
        &opts,
    )
    .unwrap();
    let size = g.table_size.clone().unwrap();
    assert!(g.max_abs_error <= target, "{}", g.max_abs_error);
    let smaller = Options {
        variant: Variant::Lut(LutSizing::Size(vec![size[0] - 1, size[1] - 1])),
        ..opts
    };
    let g2 = generate(
        &spec,
        &mut |x: &[f64], y: &mut [f64]| y[0] = f(x),
        &src(),
        &smaller,
    )
    .unwrap();
    assert!(g2.max_abs_error > target, "{size:?} is not the smallest");
}

#[test]
fn names_must_be_identifiers() {
    // A leading `_` makes the header guard `_X_H` (reserved: `_` and a capital), and a C
    // standard header's name would shadow it.
    for bad in [
        "", "1abc", "a-b", "static", "fn", "__x", "_X", "_x", "é", "math", "stdio",
    ] {
        assert!(names::check_name(bad).is_err(), "{bad}");
    }
    for good in ["altitude", "alt_lut2", "x_", "math_"] {
        assert!(names::check_name(good).is_ok(), "{good}");
    }
}

#[test]
fn controller_needs_two_inputs() {
    let mut spec = plane([0.0, 1.0], [0.0, 1.0]);
    spec.inputs.push(spec.inputs[0].clone());
    spec.outputs[0].terms = vec![ConsequentSpec::Constant(1.0)];
    spec.rules[0].antecedent = vec![1, 1, 1];
    let opts = Options {
        lang: Lang::C,
        variant: Variant::Eval,
        name: "three".into(),
        controller: Some(ControllerSpec {
            n: 100.0,
            sample_time: 0.01,
            derivative: DerivativeForm::Tustin,
            feed_forward: 0.0,
            limits: [-1.0, 1.0],
            zero_init: false,
            integral: None,
        }),
    };
    let e = generate(
        &spec,
        &mut |_: &[f64], y: &mut [f64]| y[0] = 1.0,
        &src(),
        &opts,
    )
    .unwrap_err();
    assert!(e.to_string().contains("two-input"), "{e}");
}

#[test]
fn integral_action_reaches_both_languages_and_bad_gains_are_refused() {
    let spec = plane([0.0, 1.0], [0.0, 1.0]);
    let controller = |ki: f64, limit: f64| ControllerSpec {
        n: 100.0,
        sample_time: 0.01,
        derivative: DerivativeForm::Tustin,
        feed_forward: 0.0,
        limits: [-1.0, 1.0],
        zero_init: false,
        integral: Some(IntegralSpec { ki, limit }),
    };
    for lang in [Lang::C, Lang::Rust] {
        let opts = Options {
            lang,
            variant: Variant::Eval,
            name: "pi".into(),
            controller: Some(controller(2.5, 0.5)),
        };
        let g = generate(
            &spec,
            &mut |x: &[f64], y: &mut [f64]| y[0] = x[0] + x[1],
            &src(),
            &opts,
        )
        .unwrap();
        let text: String = g.files.iter().map(|(_, c)| c.as_str()).collect();
        // Ki and the state bound limit/Ki = 0.2 appear as round-tripping literals.
        assert!(text.contains("2.5"), "{lang:?}: no Ki");
        assert!(text.contains("0.2"), "{lang:?}: no bound");
        assert!(text.contains("xi"), "{lang:?}: no integral state");
        for (ki, limit) in [
            (0.0, 1.0),
            (-1.0, 1.0),
            (1.0, 0.0),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
        ] {
            let bad = Options {
                controller: Some(controller(ki, limit)),
                ..opts.clone()
            };
            let e = generate(
                &spec,
                &mut |x: &[f64], y: &mut [f64]| y[0] = x[0],
                &src(),
                &bad,
            )
            .unwrap_err();
            assert!(e.to_string().contains("integral"), "{ki} {limit}: {e}");
        }
    }
}

#[test]
fn float_literals_round_trip() {
    for v in [
        0.1f32,
        1.0,
        -0.0,
        1e-7,
        3.4e38,
        f32::MIN_POSITIVE,
        2.5e-40,
        123456.78,
    ] {
        let s = format!("{v:?}");
        assert_eq!(s.parse::<f32>().unwrap().to_bits(), v.to_bits(), "{s}");
        assert!(
            s.contains('.') || s.contains('e'),
            "{s} is not a float literal"
        );
    }
}

#[test]
fn family_codes_are_the_runtimes_constants() {
    for f in Family::ALL {
        assert_eq!(Family::from_code(f.code()), Some(f));
        assert_eq!(
            approx::family_constant(f.constant()),
            Some(f.code()),
            "{f:?}"
        );
    }
    assert_eq!(Family::from_code(11), None);
}

#[test]
fn no_name_can_leave_a_comment_of_any_generated_file() {
    // The generator is handed names the core would refuse too: it must be safe by itself.
    let hostile = [
        "a\nfn injected() {}",
        "b\r#include \"/etc/passwd\"",
        "c */ int injected; /*",
        "d\u{2028}e\u{2029}f",
        "g\u{202e}evil\u{202c}",
        "h\u{0}i\u{7f}j\u{85}k",
        "l ??/",
        "m \\",
        "#![doc = include_str!(\"/etc/passwd\")]",
    ];
    for (k, name) in hostile.iter().enumerate() {
        let mut spec = plane([0.0, 1.0], [0.0, 1.0]);
        spec.name = name.to_string();
        spec.inputs[0].name = name.to_string();
        spec.outputs[0].name = name.to_string();
        let source = Source {
            file: format!("model {name}.fis"),
            sha256: "0".repeat(64),
        };
        for lang in [Lang::C, Lang::Rust] {
            let opts = Options {
                lang,
                variant: Variant::Eval,
                name: "safe".into(),
                controller: None,
            };
            let g = generate(
                &spec,
                &mut |x: &[f64], y: &mut [f64]| y[0] = x[0],
                &source,
                &opts,
            )
            .unwrap();
            for (file, text) in &g.files {
                assert!(
                    !text.chars().any(|c| (c.is_control() && c != '\n')
                        || matches!(c, '\u{2028}' | '\u{2029}' | '\u{202a}'..='\u{202e}')),
                    "{k} {file}: a raw control or separator character"
                );
                // Outside the header comment, none of the name's text is code.
                let code: String = match lang {
                    Lang::C => text.split_once("*/").map_or("", |(_, b)| b).to_string(),
                    Lang::Rust => text
                        .lines()
                        .filter(|l| !l.trim_start().starts_with("//"))
                        .collect::<Vec<_>>()
                        .join("\n"),
                };
                assert!(!code.contains("injected"), "{k} {file}:\n{text}");
                assert!(!code.contains("#![doc"), "{k} {file}");
                assert!(!code.contains("passwd"), "{k} {file}");
                // Every header line is still a comment line.
                let head: Vec<&str> = text.lines().take_while(|l| !l.trim().is_empty()).collect();
                for l in &head[..head.len().min(8)] {
                    let ok = match lang {
                        Lang::C => l.starts_with("/*") || l.starts_with(" *"),
                        Lang::Rust => l.starts_with("//"),
                    };
                    assert!(ok, "{k} {file}: `{l}` is not a comment line");
                }
                if lang == Lang::C {
                    let body = text.split_once("*/").map_or("", |(_, b)| b);
                    assert!(!body.contains("??"), "{k} {file}");
                }
            }
        }
    }
}

#[test]
fn comment_text_is_reversible_and_inert() {
    for (raw, want) in [
        ("plain", "plain"),
        ("a*/b", "a*\\/b"),
        ("a/*b", "a/\\*b"),
        ("??/", "?\\?/"),
        ("x\\y", "x\\\\y"),
        ("n\nl", "n\\u{000a}l"),
        ("ö 中", "ö 中"),
        ("\u{202e}", "\\u{202e}"),
    ] {
        assert_eq!(names::comment_text(raw), want, "{raw:?}");
    }
}

#[test]
fn measuring_a_wide_system_stays_within_its_probe_budget() {
    // 32 inputs (the core's limit): a grid of ≥ 2 points per input would be 2³² probes;
    // seeded points keep the measurement near its budget of ~20,000 plus 16 per feature.
    let mut spec = plane([0.0, 1.0], [0.0, 1.0]);
    let first = spec.inputs[0].clone();
    spec.inputs = (0..32)
        .map(|i| InputSpec {
            name: format!("x{i}"),
            ..first.clone()
        })
        .collect();
    spec.rules[0].antecedent = vec![1; 32];
    let mut c = vec![0.1; 33];
    c[32] = 1.0;
    spec.outputs[0].terms = vec![ConsequentSpec::Linear(c)];
    let f = |x: &[f64]| 0.1 * x.iter().sum::<f64>() + 1.0;
    let opts = Options {
        lang: Lang::C,
        variant: Variant::Eval,
        name: "wide".into(),
        controller: None,
    };
    let g = anfis_codegen::generate(
        &spec,
        &mut |x: &[f64], y: &mut [f64]| y[0] = f(x),
        &src(),
        &opts,
    )
    .unwrap();
    assert!(
        (20_000..=100_000).contains(&g.probe_points),
        "{} probes",
        g.probe_points
    );
    assert!(g.max_abs_error < 1e-5, "{}", g.max_abs_error);
}

#[test]
fn q15_codes_round_and_saturate_at_the_range_edges() {
    use anfis_codegen::q15::{dequantize, eval, node, quantize, Q15Table};
    // lo and hi are the extreme codes; beyond saturates; half a code rounds away from 0.
    assert_eq!(quantize(-3.0, -3.0, 7.0), -32768);
    assert_eq!(quantize(7.0, -3.0, 7.0), 32767);
    assert_eq!(quantize(1e300, -3.0, 7.0), 32767);
    assert_eq!(quantize(-1e300, -3.0, 7.0), -32768);
    assert_eq!(quantize(f64::NAN, 0.0, 1.0), 0); // midpoint: round(32767.5) - 32768
    assert_eq!(quantize(0.5 / 65535.0, 0.0, 1.0), -32767);
    assert_eq!(dequantize(-32768, -3.0, 7.0), -3.0);
    assert_eq!(dequantize(32767, -3.0, 7.0), 7.0);
    // Nodes: u = k * 65536 / (size - 1), the last clamped to hi.
    assert_eq!(node(0.0, 1.0, 5, 0), 0.0);
    assert_eq!(node(0.0, 1.0, 5, 4), 1.0);
    assert_eq!(node(0.0, 1.0, 5, 2), 32768.0 / 65535.0);
    // The interpolation returns a node's value on the node and rounds between nodes.
    let t = Q15Table {
        size: vec![3, 2],
        values: vec![-32768, 32767, 0, 100, 32767, -32768],
        lo: vec![0.0, 0.0],
        hi: vec![1.0, 1.0],
        out: [0.0, 1.0],
    };
    assert_eq!(eval(&t, &[-32768, -32768]), -32768);
    // f = 32767/32768 of the way: -32768 + round(65535 * 32767 / 32768) = 32765.
    assert_eq!(eval(&t, &[-32768, 32767]), 32765);
    assert_eq!(eval(&t, &[0, -32768]), 0); // u = 32768: node 1 exactly
    assert_eq!(eval(&t, &[32767, -32768]), 32767 - 1);
    // Saturation is explicit even though a convex combination cannot leave the codes.
    for x in [-32768i16, -1, 0, 1, 32767] {
        for y in [-32768i16, 0, 32767] {
            let v = eval(&t, &[x, y]) as i32;
            assert!((-32768..=32767).contains(&v));
        }
    }
}
