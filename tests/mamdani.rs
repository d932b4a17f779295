//! Mamdani and multi-output systems through the binary: `eval` columns, `train`'s refusal,
//! `export` round trips, the generated API and every defuzzification in generated C, and
//! bad files.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use anfis::fis::Fis;

use crate::support::{anfis, reference_all, root, stated_bound, tmpdir, vectors};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn data(name: &str) -> PathBuf {
    root().join("tests/data").join(name)
}

fn read(name: &str) -> Fis {
    anfis::format::read_fis(&data(name)).unwrap()
}

#[test]
fn eval_writes_one_column_per_output_and_reads_inputs_by_name() {
    let dir = tmpdir("mamdani-eval");
    let fis = read("sugeno_2out.fis");
    // Columns in the other order, and one the model does not read.
    let mut csv = String::from("y,unused,x\n");
    let rows: Vec<[f64; 2]> = (0..30)
        .map(|k| [-3.0 + 0.2 * k as f64, 10.0 * ((k * 7) % 30) as f64 / 29.0])
        .collect();
    for r in &rows {
        csv.push_str(&format!("{:?},1,{:?}\n", r[1], r[0]));
    }
    let input = dir.join("in.csv");
    std::fs::write(&input, csv).unwrap();
    let out = dir.join("out.csv");
    let o = anfis(&[
        "eval",
        "--model",
        s(&data("sugeno_2out.fis")),
        "--input",
        s(&input),
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("force,torque"));
    for (r, line) in rows.iter().zip(lines) {
        let got: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(got, fis.eval_all(r), "at {r:?}");
    }
    // A Mamdani system evaluates as the core does.
    let tipper = read("tipper.fis");
    std::fs::write(&input, "food,service\n2,1\n8,3\n").unwrap();
    let o = anfis(&[
        "eval",
        "--model",
        s(&data("tipper.fis")),
        "--input",
        s(&input),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let v: Vec<f64> = text.lines().skip(1).map(|l| l.parse().unwrap()).collect();
    assert_eq!(text.lines().next(), Some("tip"));
    assert_eq!(v, vec![tipper.eval(&[1.0, 2.0]), tipper.eval(&[3.0, 8.0])]);
}

#[test]
fn train_refuses_what_matlabs_anfis_cannot_train() {
    let dir = tmpdir("mamdani-train");
    let csv = dir.join("d.csv");
    let mut t = String::from("service,food,tip\n");
    for k in 0..50 {
        t.push_str(&format!("{},{},{}\n", k % 10, (k * 3) % 10, k % 7));
    }
    std::fs::write(&csv, t).unwrap();
    for (file, needle) in [("tipper.fis", "Mamdani"), ("sugeno_2out.fis", "2 outputs")] {
        let out = dir.join("m.json");
        let o = anfis(&[
            "train",
            "--data",
            s(&csv),
            "--init-model",
            s(&data(file)),
            "--out",
            s(&out),
        ]);
        assert_eq!(o.status.code(), Some(2), "{file}: {}", err(&o));
        assert!(err(&o).contains(needle), "{file}: {}", err(&o));
        assert!(!out.exists(), "{file}");
    }
}

#[test]
fn export_round_trips_every_kind_through_json_and_fis() {
    let dir = tmpdir("mamdani-export");
    for f in ["tipper.fis", "mamdani_3out.fis", "sugeno_2out.fis"] {
        let json = dir.join(format!("{f}.json"));
        let back = dir.join(format!("back_{f}"));
        for (model, format, out) in [(data(f), "json", &json), (json.clone(), "fis", &back)] {
            let o = anfis(&[
                "export",
                "--model",
                s(&model),
                "--format",
                format,
                "--out",
                s(out),
            ]);
            assert!(o.status.success(), "{f} -> {format}: {}", err(&o));
        }
        let text = std::fs::read_to_string(&json).unwrap();
        assert!(
            text.contains("\"version\": 2") && text.contains("\"outputs\""),
            "{f}"
        );
        assert_eq!(anfis::format::read_fis(&back).unwrap(), read(f), "{f}");
    }
}

#[test]
fn generated_api_names_every_output() {
    let g = root().join("tests/golden");
    let text = |f: &str| std::fs::read_to_string(g.join(f)).unwrap();
    let h = text("sugeno2_eval.h");
    assert!(h.contains("#define SUGENO2_EVAL_NUM_OUTPUTS 2"), "{h}");
    assert!(h.contains("void sugeno2_eval_eval_all(const float *inputs, float *outputs);"));
    assert!(
        !h.contains("float sugeno2_eval_eval("),
        "no single-output eval for two outputs"
    );
    let h = text("mamdani3_lut.h");
    assert!(h.contains("#define MAMDANI3_LUT_NUM_OUTPUTS 3"));
    let h = text("tipper_eval.h");
    assert!(h.contains("#define TIPPER_EVAL_NUM_OUTPUTS 1"));
    assert!(h.contains("void tipper_eval_eval_all(const float *inputs, float *outputs);"));
    assert!(h.contains("float tipper_eval_eval(const float *inputs);"));
    let rs = text("mamdani3_eval.rs");
    assert!(rs.contains("pub const NUM_OUTPUTS: usize = 3;"));
    assert!(rs.contains("pub fn eval_all(inputs: &[f32; NUM_INPUTS]) -> [f32; NUM_OUTPUTS]"));
    assert!(!rs.contains("pub fn eval("));
    let rs = text("single_eval.rs");
    assert!(rs.contains("pub const NUM_OUTPUTS: usize = 1;") && rs.contains("pub fn eval("));
}

fn compile_and_run(c: &Path, dir: &Path, fis: &Fis, vs: &[Vec<f32>]) -> Vec<Vec<f64>> {
    let name = c.file_stem().unwrap().to_str().unwrap();
    let upper = name.to_ascii_uppercase();
    let main = format!(
        "#include <stdio.h>\n#include \"{name}.h\"\nint main(void) {{\n    float in[{upper}_NUM_INPUTS], out[{upper}_NUM_OUTPUTS];\n    int i;\n    for (;;) {{\n        for (i = 0; i < {upper}_NUM_INPUTS; ++i) if (scanf(\"%f\", &in[i]) != 1) return 0;\n        {name}_eval_all(in, out);\n        for (i = 0; i < {upper}_NUM_OUTPUTS; ++i) printf(\"%.9g \", (double)out[i]);\n        printf(\"\\n\");\n    }}\n}}\n"
    );
    let main_c = dir.join(format!("main_{name}.c"));
    std::fs::write(&main_c, main).unwrap();
    let exe = dir.join(format!("run_{name}"));
    let o = Command::new("cc")
        .args(crate::golden::CFLAGS)
        .arg(format!("-I{}", c.parent().unwrap().display()))
        .args([s(&main_c), s(c), "-lm", "-o", s(&exe)])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut child = Command::new(&exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let input: String = vs
        .iter()
        .map(|v| v.iter().map(|x| format!("{x:?} ")).collect::<String>() + "\n")
        .collect::<String>()
        .replace("NaN", "nan");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let rows: Vec<Vec<f64>> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), vs.len());
    assert!(rows.iter().all(|r| r.len() == fis.n_outputs()));
    rows
}

#[test]
fn every_mamdani_method_generates_c_that_reproduces_the_core() {
    // Each implication × aggregation × defuzzification of the tipper, as strict C. The
    // centroid is continuous: within 1e-5 of the span everywhere. The discrete methods
    // (bisector, mom, som, lom) pick a sample; where f32 rounding reorders two samples
    // within rounding of each other they may pick a neighbouring one, so there they must
    // agree on at least 90 % of the vectors and stay within the error the file states.
    let dir = tmpdir("mamdani-methods");
    let base = std::fs::read_to_string(data("tipper.fis")).unwrap();
    let set = |t: &str, key: &str, v: &str| {
        t.lines()
            .map(|l| {
                if l.starts_with(&format!("{key}=")) {
                    format!("{key}='{v}'")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
            + "\n"
    };
    for imp in ["min", "prod"] {
        for agg in ["max", "sum", "probor"] {
            for defuzz in ["centroid", "bisector", "mom", "som", "lom"] {
                let text = set(
                    &set(&set(&base, "ImpMethod", imp), "AggMethod", agg),
                    "DefuzzMethod",
                    defuzz,
                );
                let tag = format!("t_{imp}_{agg}_{defuzz}");
                let fis_path = dir.join(format!("{tag}.fis"));
                std::fs::write(&fis_path, &text).unwrap();
                let fis = anfis::format::read_fis(&fis_path).unwrap();
                let o = anfis(&[
                    "codegen",
                    "--model",
                    s(&fis_path),
                    "--lang",
                    "c",
                    "--variant",
                    "eval",
                    "--name",
                    &tag,
                    "--out-dir",
                    s(&dir),
                ]);
                assert!(o.status.success(), "{tag}: {}", err(&o));
                let c = dir.join(format!("{tag}.c"));
                let stated = stated_bound(&std::fs::read_to_string(&c).unwrap());
                let vs = vectors(&fis);
                let got = compile_and_run(&c, &dir, &fis, &vs);
                let span = 30.0;
                let mut off = 0;
                let mut worst = 0.0f64;
                for (v, g) in vs.iter().zip(&got) {
                    let d = (g[0] - reference_all(&fis, v)[0]).abs();
                    worst = worst.max(d);
                    if d > 1e-5 * span {
                        off += 1;
                    }
                }
                if defuzz == "centroid" {
                    assert!(worst <= 1e-5 * span, "{tag}: {worst}");
                } else {
                    assert!(
                        off * 10 <= vs.len(),
                        "{tag}: {off} of {} vectors off",
                        vs.len()
                    );
                    // The header prints the bound to four digits.
                    let bound = stated * (1.0 + 1e-3) + 1e-5 * span;
                    assert!(worst <= bound, "{tag}: {worst} > stated {stated}");
                }
            }
        }
    }
}

#[test]
fn bad_mamdani_and_multi_output_files_exit_2_naming_file_and_line() {
    let dir = tmpdir("mamdani-bad");
    let tipper = std::fs::read_to_string(data("tipper.fis")).unwrap();
    let two = std::fs::read_to_string(data("sugeno_2out.fis")).unwrap();
    let cases = [
        (
            "hedge.fis",
            tipper.replace("1 1, 1 (1) : 2", "1.3 1, 1 (1) : 2"),
            ":38:",
            "hedges",
        ),
        (
            "sugeno_method.fis",
            tipper.replace("DefuzzMethod='centroid'", "DefuzzMethod='wtaver'"),
            ":12:",
            "DefuzzMethod",
        ),
        (
            "einstein.fis",
            tipper.replace("AndMethod='min'", "AndMethod='einstein_product'"),
            ":8:",
            "AndMethod",
        ),
        (
            "constant_in_mamdani.fis",
            tipper.replace("'cheap':'trimf',[0 5 10]", "'cheap':'constant',[5]"),
            ":33:",
            "Sugeno consequent",
        ),
        (
            "missing_output.fis",
            two.replace("NumOutputs=2", "NumOutputs=3"),
            ":6:",
            "[Output1]..[Output2]",
        ),
        (
            "one_consequent.fis",
            two.replace("1 1, 1 1 (1) : 1", "1 1, 1 (1) : 1"),
            ":45:",
            "1 consequent indices for 2 outputs",
        ),
        (
            "not_in_sugeno.fis",
            two.replace("1 1, 1 1 (1) : 1", "1 1, -1 1 (1) : 1"),
            "rule 1",
            "negated",
        ),
    ];
    for (name, text, at, what) in cases {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let out = dir.join(format!("{name}.json"));
        let o = anfis(&[
            "export",
            "--model",
            s(&p),
            "--format",
            "json",
            "--out",
            s(&out),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", err(&o));
        let e = err(&o);
        assert!(
            e.contains(name) && e.contains(at) && e.contains(what),
            "{name}: {e}"
        );
        assert!(!out.exists(), "{name}");
    }
}

#[test]
fn firmware_paths_that_drive_one_actuator_refuse_several_outputs() {
    let dir = tmpdir("mamdani-one");
    let model = data("sugeno_2out.fis");
    for (flags, needle) in [
        (
            vec!["--variant", "lut", "--precision", "q15"],
            "--precision",
        ),
        (vec!["--variant", "eval", "--controller"], "one output"),
    ] {
        let mut args = vec![
            "codegen",
            "--model",
            s(&model),
            "--lang",
            "c",
            "--out-dir",
            s(&dir),
        ];
        args.extend(flags);
        let o = anfis(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", err(&o));
        assert!(err(&o).contains(needle), "{args:?}: {}", err(&o));
        assert!(
            std::fs::read_dir(&dir).unwrap().next().is_none(),
            "{args:?} wrote files"
        );
    }
}
