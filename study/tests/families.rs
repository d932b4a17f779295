//! Every MF family through both generated runtimes — the Rust runtime (emulated exactly
//! by the generator's measurement) and the compiled C — against the core's f64 MFs.

use std::process::{Command, Stdio};

use anfis::fis::{
    AndMethod, Connective, Consequent, Defuzz, Evaluator, Fis, Input, InputMf, Mf, MfKind,
    OrMethod, Output, OutputMf, Rule,
};
use anfis_codegen::{Lang, Options, Source, Variant};
use std::io::Write;

use crate::tmpdir;

/// A one-input system whose output is the MF's membership itself: one rule with
/// consequent 1 and a second, never-weighted rule so wtsum returns μ·1 exactly.
fn system(kind: MfKind, p: &[f64]) -> Fis {
    Fis::new(
        format!("fam_{}", kind.name()),
        vec![Input {
            name: "x".into(),
            range: [-2.0, 3.0],
            mfs: vec![InputMf {
                name: "m".into(),
                mf: Mf::new(kind, p),
            }],
        }],
        Output {
            name: "mu".into(),
            range: [0.0, 1.0],
            mfs: vec![OutputMf {
                name: "one".into(),
                consequent: Consequent::Constant(1.0),
            }],
        },
        vec![Rule {
            antecedent: vec![1],
            consequents: vec![1],
            weight: 1.0,
            connective: Connective::And,
        }],
        AndMethod::Prod,
        OrMethod::ProbOr,
        Defuzz::WtSum,
    )
    .unwrap()
}

fn params(kind: MfKind) -> Vec<f64> {
    match kind {
        MfKind::GBell => vec![0.8, 2.5, 0.3],
        MfKind::Gauss => vec![0.7, 0.2],
        MfKind::Gauss2 => vec![0.4, -0.5, 0.6, 0.8],
        MfKind::Tri => vec![-1.0, 0.2, 1.5],
        MfKind::Trap => vec![-1.5, -0.5, 0.5, 2.0],
        MfKind::Sig => vec![3.0, 0.5],
        MfKind::DSig => vec![4.0, -1.0, 4.0, 1.0],
        MfKind::PSig => vec![4.0, -1.0, -4.0, 1.0],
        MfKind::Pi => vec![-1.5, -0.5, 0.5, 2.0],
        MfKind::S => vec![-1.0, 1.0],
        MfKind::Z => vec![-1.0, 1.0],
    }
}

#[test]
fn every_family_through_both_runtimes() {
    let dir = tmpdir("families");
    let src = Source {
        file: "test".into(),
        sha256: "-".into(),
    };
    for kind in MfKind::ALL {
        let fis = system(kind, &params(kind));
        let mut ev = Evaluator::new(&fis);
        let xs: Vec<f64> = (0..=500).map(|k| -2.0 + 5.0 * k as f64 / 500.0).collect();
        // The memberships must vary over the probes, or the test proves nothing.
        let mus: Vec<f64> = xs.iter().map(|&x| ev.eval(&[x])).collect();
        assert!(
            mus.iter().cloned().fold(0.0, f64::max) - mus.iter().cloned().fold(1.0, f64::min) > 0.5,
            "{kind:?}"
        );
        for lang in [Lang::Rust, Lang::C] {
            let opts = Options {
                lang,
                variant: Variant::Eval,
                name: format!("fam_{}", kind.name()),
                controller: None,
            };
            let g = anfis_firmware::generate(&fis, &src, &opts).unwrap();
            assert!(
                g.max_abs_error <= 2e-6,
                "{kind:?} {lang:?}: {}",
                g.max_abs_error
            );
            if lang == Lang::C {
                for (name, text) in &g.files {
                    std::fs::write(dir.join(name), text).unwrap();
                }
                let name = &opts.name;
                let main = format!("#include <stdio.h>\n#include \"{name}.h\"\nint main(void) {{ float x; while (scanf(\"%f\", &x) == 1) printf(\"%.9g\\n\", (double){name}_eval(&x)); return 0; }}\n");
                std::fs::write(dir.join("main.c"), main).unwrap();
                let exe = dir.join(format!("run_{name}"));
                let o = Command::new("cc")
                    .args(["-std=c99", "-O2", "-I"])
                    .arg(&dir)
                    .arg(dir.join("main.c"))
                    .arg(dir.join(format!("{name}.c")))
                    .args(["-lm", "-o"])
                    .arg(&exe)
                    .output()
                    .expect("a C compiler (cc)");
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                let mut child = Command::new(&exe)
                    .stdin(Stdio::piped())
                    .stdout(Stdio::piped())
                    .spawn()
                    .unwrap();
                let input: String = xs.iter().map(|x| format!("{:?}\n", *x as f32)).collect();
                child
                    .stdin
                    .take()
                    .unwrap()
                    .write_all(input.as_bytes())
                    .unwrap();
                let got: Vec<f64> = String::from_utf8(child.wait_with_output().unwrap().stdout)
                    .unwrap()
                    .lines()
                    .map(|l| l.parse().unwrap())
                    .collect();
                assert_eq!(got.len(), xs.len());
                for ((x, g), want) in xs.iter().zip(&got).zip(&mus) {
                    let want32 = ev.eval(&[*x as f32 as f64]);
                    assert!(
                        (g - want32).abs() <= 2e-6,
                        "{kind:?} C at {x}: {g} vs {want32} ({want})"
                    );
                }
            }
        }
    }
}
