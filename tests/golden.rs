//! Generated C: golden outputs (byte for byte, `UPDATE_GOLDEN=1` rewrites), strict
//! compilation as C99 and C++, golden vectors through the compiled code against the core,
//! the controller step against the simulator's filter, the Cortex-M4F build and its size.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::support::*;
use std::io::Write;

pub(crate) const CFLAGS: &[&str] = &[
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wdouble-promotion",
    "-Wshadow",
    "-Wfloat-equal",
    "-Wcast-align",
    "-Wstrict-prototypes",
    "-Wundef",
    "-O2",
];
const CXXFLAGS: &[&str] = &[
    "-x",
    "c++",
    "-std=c++11",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-Wdouble-promotion",
    "-Wshadow",
    "-Wfloat-equal",
    "-O2",
];

/// The golden set: tests/data/mixed.fis (three inputs, OR/NOT/weights, min/max),
/// tests/data/single.fis (one input, gbellmf and psigmf, wtsum) — together every MF
/// family — and tests/data/hostile.fis (names written to break out of comments), as C and
/// Rust, eval and lut.
fn golden_cases() -> Vec<(&'static str, &'static str, Vec<&'static str>)> {
    vec![
        (
            "single.fis",
            "single_eval",
            vec!["--lang", "c", "--variant", "eval"],
        ),
        (
            "single.fis",
            "single_lut",
            vec!["--lang", "c", "--variant", "lut", "--lut-size", "17"],
        ),
        (
            "single.fis",
            "single_eval",
            vec!["--lang", "rust", "--variant", "eval"],
        ),
        (
            "single.fis",
            "single_lut",
            vec!["--lang", "rust", "--variant", "lut", "--lut-size", "17"],
        ),
        (
            "mixed.fis",
            "mixed_eval",
            vec!["--lang", "c", "--variant", "eval"],
        ),
        (
            "mixed.fis",
            "mixed_lut",
            vec!["--lang", "c", "--variant", "lut", "--lut-size", "9x7x5"],
        ),
        (
            "mixed.fis",
            "mixed_eval",
            vec!["--lang", "rust", "--variant", "eval"],
        ),
        (
            "mixed.fis",
            "mixed_lut",
            vec!["--lang", "rust", "--variant", "lut", "--lut-size", "9x7x5"],
        ),
        // Mamdani, three outputs, every MF family among the output sets, NOT consequents,
        // don't-care consequents, OR rules and weights.
        (
            "mamdani_3out.fis",
            "mamdani3_eval",
            vec!["--lang", "c", "--variant", "eval"],
        ),
        (
            "mamdani_3out.fis",
            "mamdani3_lut",
            vec!["--lang", "c", "--variant", "lut", "--lut-size", "33x33"],
        ),
        (
            "mamdani_3out.fis",
            "mamdani3_eval",
            vec!["--lang", "rust", "--variant", "eval"],
        ),
        (
            "mamdani_3out.fis",
            "mamdani3_lut",
            vec!["--lang", "rust", "--variant", "lut", "--lut-size", "33x33"],
        ),
        // MATLAB's tipper (one output, centroid).
        (
            "tipper.fis",
            "tipper_eval",
            vec!["--lang", "c", "--variant", "eval"],
        ),
        // Sugeno, two outputs, don't-care consequents per output.
        (
            "sugeno_2out.fis",
            "sugeno2_eval",
            vec!["--lang", "c", "--variant", "eval"],
        ),
        (
            "sugeno_2out.fis",
            "sugeno2_lut",
            vec!["--lang", "c", "--variant", "lut", "--lut-size", "17x17"],
        ),
        (
            "sugeno_2out.fis",
            "sugeno2_eval",
            vec!["--lang", "rust", "--variant", "eval"],
        ),
        (
            "sugeno_2out.fis",
            "sugeno2_lut",
            vec!["--lang", "rust", "--variant", "lut", "--lut-size", "17x17"],
        ),
        // Names with comment terminators, a trigraph, backslashes, quotes, `#` and
        // non-ASCII text, in every template.
        (
            "hostile.fis",
            "hostile_eval",
            vec!["--lang", "c", "--variant", "eval"],
        ),
        (
            "hostile.fis",
            "hostile_lut",
            vec!["--lang", "c", "--variant", "lut", "--lut-size", "5x5"],
        ),
        (
            "hostile.fis",
            "hostile_eval",
            vec!["--lang", "rust", "--variant", "eval"],
        ),
        (
            "hostile.fis",
            "hostile_lut",
            vec!["--lang", "rust", "--variant", "lut", "--lut-size", "5x5"],
        ),
    ]
}

#[test]
fn golden_outputs_match() {
    let golden = root().join("tests/golden");
    let out = tmpdir("golden");
    for (file, name, flags) in golden_cases() {
        let model = root().join("tests/data").join(file);
        let mut args = vec![
            "codegen",
            "--model",
            model.to_str().unwrap(),
            "--name",
            name,
            "--out-dir",
            out.to_str().unwrap(),
        ];
        args.extend(flags);
        let o = anfis(&args);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    for entry in std::fs::read_dir(&out).unwrap() {
        let p = entry.unwrap().path();
        let file = p.file_name().unwrap().to_owned();
        let fresh = std::fs::read_to_string(&p).unwrap();
        let shown = format!("tests/golden/{}", file.to_string_lossy());
        crate::support::golden::check(&golden.join(&file), &shown, &fresh);
    }
}

/// Every generated C file the tests check: the committed defaults and the golden set.
pub(crate) fn c_files() -> Vec<PathBuf> {
    let mut v = Vec::new();
    for dir in [root().join("generated/c"), root().join("tests/golden")] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "c"))
            .collect();
        files.sort();
        v.extend(files);
    }
    assert!(v.len() >= 8, "{v:?}");
    v
}

pub(crate) fn model_for(c: &Path) -> anfis::fis::Fis {
    let stem = c.file_stem().unwrap().to_str().unwrap();
    let file = match stem.split('_').next().unwrap() {
        "mamdani3" => "mamdani_3out",
        "sugeno2" => "sugeno_2out",
        p @ ("mixed" | "single" | "hostile" | "tipper") => p,
        _ => return default_set(stem).fis,
    };
    anfis::format::read_fis(&root().join("tests/data").join(format!("{file}.fis"))).unwrap()
}

fn cc(args: &[&str]) -> std::process::Output {
    Command::new("cc")
        .args(args)
        .output()
        .expect("a C compiler (cc) is needed for these tests")
}

#[test]
fn generated_c_compiles_strictly_as_c99_and_cxx() {
    let out = tmpdir("cstrict");
    for c in c_files() {
        let o = cc(&[
            CFLAGS,
            &[
                "-c",
                c.to_str().unwrap(),
                "-o",
                out.join("x.o").to_str().unwrap(),
            ],
        ]
        .concat());
        assert!(
            o.status.success(),
            "{}: {}",
            c.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        let o = Command::new("c++")
            .args(
                [
                    CXXFLAGS,
                    &[
                        "-c",
                        c.to_str().unwrap(),
                        "-o",
                        out.join("y.o").to_str().unwrap(),
                    ],
                ]
                .concat(),
            )
            .output()
            .expect("c++");
        assert!(
            o.status.success(),
            "{} as C++: {}",
            c.display(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

/// Builds a harness: mode `eval` reads input vectors, mode `step` (setpoint, measurement) pairs.
fn harness(c: &Path, dir: &Path, with_step: bool) -> PathBuf {
    let name = c.file_stem().unwrap().to_str().unwrap();
    let upper = name.to_ascii_uppercase();
    let step = if with_step {
        format!(
            "    if (argc > 1 && strcmp(argv[1], \"step\") == 0) {{\n        {name}_state_t s = {{0.0f, 0}};\n        float sp, y;\n        while (scanf(\"%f %f\", &sp, &y) == 2) printf(\"%.9g\\n\", (double){name}_step(&s, sp, y));\n        return 0;\n    }}\n"
        )
    } else {
        String::new()
    };
    let main = format!(
        "#include <stdio.h>\n#include <string.h>\n#include \"{name}.h\"\nint main(int argc, char **argv) {{\n    float in[{upper}_NUM_INPUTS];\n    float out[{upper}_NUM_OUTPUTS];\n    int i;\n    (void)argv;\n{step}    for (;;) {{\n        for (i = 0; i < {upper}_NUM_INPUTS; ++i) if (scanf(\"%f\", &in[i]) != 1) return 0;\n        {name}_eval_all(in, out);\n        for (i = 0; i < {upper}_NUM_OUTPUTS; ++i) printf(\"%.9g \", (double)out[i]);\n#if {upper}_NUM_OUTPUTS == 1\n        printf(\"%.9g\", (double){name}_eval(in));\n#endif\n        printf(\"\\n\");\n    }}\n}}\n"
    );
    let main_c = dir.join(format!("main_{name}.c"));
    std::fs::write(&main_c, main).unwrap();
    let exe = dir.join(format!("run_{name}"));
    let inc = format!("-I{}", c.parent().unwrap().display());
    let o = cc(&[
        "-std=c99",
        "-O2",
        &inc,
        main_c.to_str().unwrap(),
        c.to_str().unwrap(),
        "-lm",
        "-o",
        exe.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    exe
}

fn run(exe: &Path, args: &[&str], input: &str) -> Vec<f64> {
    run_rows(exe, args, input)
        .into_iter()
        .map(|r| r[0])
        .collect()
}

/// Each output line of the harness as its numbers.
fn run_rows(exe: &Path, args: &[&str], input: &str) -> Vec<Vec<f64>> {
    let mut child = Command::new(exe)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn compiled_c_matches_the_core_on_golden_vectors() {
    let dir = tmpdir("cvec");
    for c in c_files() {
        let fis = model_for(&c);
        let m = fis.n_outputs();
        let text = std::fs::read_to_string(&c).unwrap();
        let is_lut = text.contains("variant: lut");
        // eval: within 1e-5 of each output's span; lut: within the bound the file states.
        let tol: Vec<f64> = if is_lut {
            stated_bounds(&text, m)
        } else {
            fis.outputs
                .iter()
                .map(|o| 1e-5 * (o.range[1] - o.range[0]))
                .collect()
        };
        let exe = harness(&c, &dir, false);
        let vs = vectors(&fis);
        let input: String = vs
            .iter()
            .map(|v| v.iter().map(|x| format!("{x:?} ")).collect::<String>() + "\n")
            .collect::<String>()
            .replace("NaN", "nan");
        let got = run_rows(&exe, &[], &input);
        assert_eq!(got.len(), vs.len(), "{}", c.display());
        let mut worst = vec![0.0f64; m];
        for (v, g) in vs.iter().zip(&got) {
            // eval_all's outputs, then (single-output files) eval's, which must agree.
            assert_eq!(g.len(), if m == 1 { 2 } else { m }, "{}", c.display());
            if m == 1 {
                assert_eq!(
                    g[0].to_bits(),
                    g[1].to_bits(),
                    "{}: eval vs eval_all",
                    c.display()
                );
            }
            let want = reference_all(&fis, v);
            for j in 0..m {
                assert!(
                    g[j].is_finite(),
                    "{}: non-finite output at {v:?}",
                    c.display()
                );
                worst[j] = worst[j].max((g[j] - want[j]).abs());
            }
        }
        for j in 0..m {
            assert!(
                worst[j] <= tol[j],
                "{} output {}: max error {} > {}",
                c.display(),
                j + 1,
                worst[j],
                tol[j]
            );
        }
    }
}

/// The generated step `c` of `set` against anfis_flight::control::DerivativeFilter with
/// `derivative` and `init` and the core's IntegralState in f64 (as the simulator computes
/// them) and the core's model.
fn check_step(
    c: &Path,
    dir: &Path,
    set: &DefaultSet,
    derivative: anfis_flight::control::Derivative,
    init: anfis_flight::control::FilterInit,
) {
    let settings = set.model.filter_settings(Path::new("model")).unwrap();
    let (n, ts) = (settings.n, settings.sample_time);
    let exe = harness(c, dir, true);
    let fis = &set.fis;
    let mut integral = set
        .integral
        .map(|i| anfis_flight::control::IntegralState::new(i, ts));
    let span = fis.output().range[1] - fis.output().range[0];
    let r = fis.inputs[0].range;
    let mut filt = anfis_flight::control::DerivativeFilter::new(n, ts, derivative, init);
    let mut input = String::new();
    let mut want = Vec::new();
    for k in 0..400 {
        let t = k as f64 * ts;
        let y = (0.5 * (r[0] + r[1]) + 0.4 * (r[1] - r[0]) * (1.3 * t).sin()) as f32;
        let e = (0.0f32 - y) as f64;
        if k == 0 {
            filt.reset(e);
        }
        let de = filt.step(e);
        let ui = integral.as_mut().map_or(0.0, |s| s.step(e));
        let u = (reference(fis, &[e as f32, de as f32]) + ui)
            .clamp(fis.output().range[0], fis.output().range[1]);
        input.push_str(&format!("0 {y:?}\n"));
        want.push(u);
    }
    let got = run(&exe, &["step"], &input);
    assert_eq!(got.len(), want.len());
    let worst = got
        .iter()
        .zip(&want)
        .map(|(g, w)| (g - w).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-4 * span,
        "{} ({derivative:?}, {init:?}): step deviates by {worst}",
        c.display()
    );
}

#[test]
fn controller_step_matches_the_simulators_filter() {
    // The committed generated steps compute ė (and the integral) as the simulator does.
    let dir = tmpdir("cstep");
    for name in [
        "altitude_eval",
        "attitude_phi_eval",
        "attitude_theta_eval",
        "attitude_psi_eval",
    ] {
        let c = root().join("generated/c").join(format!("{name}.c"));
        let set = default_set(name);
        let settings = set.model.filter_settings(Path::new("model")).unwrap();
        let init = set.model.loop_init(Path::new("model")).unwrap();
        check_step(&c, &dir, &set, settings.derivative, init);
    }
}

#[test]
fn every_discretization_of_the_step_matches_the_simulator() {
    use anfis_flight::control::{Derivative, FilterInit};
    let dir = tmpdir("cstep-all");
    // The altitude model: it carries the tuned integral, which every form must keep.
    let path = root().join("datasets/models/altitude.json");
    let set = default_set("altitude");
    assert!(set.integral.is_some());
    for (d, flag) in Derivative::ALL {
        for init in [FilterInit::Error, FilterInit::Zero] {
            let out = dir.join(format!("{flag}-{}", init.name()));
            let o = anfis(&[
                "codegen",
                "--model",
                path.to_str().unwrap(),
                "--lang",
                "c",
                "--variant",
                "eval",
                "--controller",
                "--derivative",
                flag,
                "--filter-init",
                init.name(),
                "--name",
                "step_check",
                "--out-dir",
                out.to_str().unwrap(),
            ]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let c = out.join("step_check.c");
            assert!(std::fs::read_to_string(&c)
                .unwrap()
                .contains(&format!("filtered ({flag})")));
            check_step(&c, &out, &set, d, init);
        }
    }
}

#[test]
fn cortex_m4f_build_and_size() {
    let gcc = "arm-none-eabi-gcc";
    if Command::new(gcc).arg("--version").output().is_err() {
        // .ci/run installs it: there a missing cross-compiler is a failure, not a skip.
        assert!(
            !on_ci(),
            "{gcc} is not installed; .ci/run installs Debian's gcc-arm-none-eabi"
        );
        eprintln!("skipped: {gcc} not installed (.ci/run installs Debian's gcc-arm-none-eabi)");
        return;
    }
    let dir = tmpdir("m4");
    for c in c_files() {
        let obj = dir.join("m4.o");
        let o = Command::new(gcc)
            .args(
                [
                    CFLAGS,
                    &[
                        "-mcpu=cortex-m4",
                        "-mthumb",
                        "-mfpu=fpv4-sp-d16",
                        "-mfloat-abi=hard",
                        "-Os",
                        "-c",
                        c.to_str().unwrap(),
                        "-o",
                        obj.to_str().unwrap(),
                    ],
                ]
                .concat(),
            )
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{}: {}",
            c.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        let size = Command::new("arm-none-eabi-size")
            .arg(&obj)
            .output()
            .unwrap();
        let line = String::from_utf8_lossy(&size.stdout)
            .lines()
            .nth(1)
            .unwrap_or_default()
            .to_string();
        let f: Vec<&str> = line.split_whitespace().collect();
        eprintln!(
            "cortex-m4f {}: flash {} B (text {} + data {}), RAM {} B",
            c.file_name().unwrap().to_string_lossy(),
            f[0].parse::<u64>().unwrap() + f[1].parse::<u64>().unwrap(),
            f[0],
            f[1],
            f[1].parse::<u64>().unwrap() + f[2].parse::<u64>().unwrap()
        );
    }
}

#[test]
fn generated_rust_crate_builds_no_std() {
    let manifest = root().join("generated/rust/Cargo.toml");
    let target_dir = root().join("target/generated-rust");
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).contains("thumbv7em-none-eabihf"))
        .unwrap_or(false);
    let mut args = vec![
        "build",
        "--release",
        "--manifest-path",
        manifest.to_str().unwrap(),
        "--target-dir",
        target_dir.to_str().unwrap(),
    ];
    if installed {
        args.extend(["--target", "thumbv7em-none-eabihf"]);
        eprintln!("building generated/rust for thumbv7em-none-eabihf");
    } else {
        assert!(
            !on_ci(),
            "thumbv7em-none-eabihf is not installed; .ci/run adds it with rustup"
        );
        eprintln!("thumbv7em-none-eabihf not installed: building generated/rust for the host with panic=abort");
    }
    let o = Command::new(env!("CARGO"))
        .args(&args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let warnings = String::from_utf8_lossy(&o.stderr)
        .matches("warning:")
        .count();
    assert_eq!(warnings, 0, "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bad_codegen_requests_exit_2_and_write_nothing() {
    let dir = tmpdir("badgen");
    let model = root().join("tests/data/mixed.fis");
    let file = dir.join("afile");
    std::fs::write(&file, "x").unwrap();
    let out = dir.join("out");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "--lang",
                "c",
                "--variant",
                "eval",
                "--name",
                "1bad",
                "--out-dir",
                out.to_str().unwrap(),
            ],
            "identifier",
        ),
        (
            vec![
                "--lang",
                "c",
                "--variant",
                "eval",
                "--out-dir",
                file.to_str().unwrap(),
            ],
            "is a file",
        ),
        (
            vec![
                "--lang",
                "c",
                "--variant",
                "eval",
                "--controller",
                "--filter-n",
                "100",
                "--sample-time",
                "0.01",
                "--out-dir",
                out.to_str().unwrap(),
            ],
            "two-input",
        ),
        (
            vec![
                "--lang",
                "c",
                "--variant",
                "eval",
                "--controller",
                "--out-dir",
                out.to_str().unwrap(),
            ],
            "--filter-n",
        ),
        (
            vec![
                "--lang",
                "rust",
                "--variant",
                "lut",
                "--lut-size",
                "4x4",
                "--out-dir",
                out.to_str().unwrap(),
            ],
            "3 inputs",
        ),
    ];
    for (flags, needle) in cases {
        let mut args = vec!["codegen", "--model", model.to_str().unwrap()];
        args.extend(flags.iter().copied());
        let o = anfis(&args);
        assert_eq!(o.status.code(), Some(2), "{flags:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle), "{flags:?}: {e}");
        assert!(
            !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
            "{flags:?} wrote files"
        );
    }
    let bad = dir.join("bad.json");
    let good = std::fs::read_to_string(root().join("datasets/models/altitude.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&good).unwrap();
    v["inputs"][0]["mfs"][0]["params"][0] = serde_json::json!(0.0);
    std::fs::write(&bad, v.to_string()).unwrap();
    let o = anfis(&[
        "codegen",
        "--model",
        bad.to_str().unwrap(),
        "--lang",
        "c",
        "--variant",
        "eval",
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.json"));
}
