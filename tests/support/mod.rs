//! Helpers shared by the workspace tests: paths, running the binary, golden vectors.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use anfis::fis::{Evaluator, Fis};

/// Whether this is a CI run (`CI=true`, as .ci/run sets it): there, a test whose
/// toolchain .ci/run installs fails when the toolchain is missing instead of skipping.
pub fn on_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// Whether python3 imports every one of `modules` (`"pyulog, pymavlink"`): under CI=true
/// a missing one fails the test (`.ci/run` installs them); elsewhere the test skips with
/// a note.
pub fn python_has(modules: &str) -> bool {
    let ok = std::process::Command::new("python3")
        .args(["-c", &format!("import {modules}")])
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        ok || !on_ci(),
        "python3 lacks {modules}; .ci/run installs them"
    );
    if !ok {
        eprintln!("skipped: python3 lacks {modules}");
    }
    ok
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Runs the `anfis` binary.
pub fn anfis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_anfis"))
        .args(args)
        .output()
        .expect("run anfis")
}

/// A fresh temporary directory for one test.
pub fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("anfis-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Golden input vectors: a grid inside the ranges (edges included), points beyond each
/// range, and a NaN in each input.
pub fn vectors(fis: &Fis) -> Vec<Vec<f32>> {
    let n = fis.n_inputs();
    let per: usize = if n <= 2 {
        9
    } else if n <= 4 {
        4
    } else {
        2
    };
    let mut out = Vec::new();
    let total = per.pow(n as u32);
    for idx in 0..total {
        let mut rest = idx;
        let mut v = vec![0.0f32; n];
        for i in (0..n).rev() {
            let k = rest % per;
            rest /= per;
            let r = fis.inputs[i].range;
            v[i] = (r[0] + (r[1] - r[0]) * k as f64 / (per - 1) as f64) as f32;
        }
        out.push(v);
    }
    let mid: Vec<f32> = fis
        .inputs
        .iter()
        .map(|i| (0.5 * (i.range[0] + i.range[1])) as f32)
        .collect();
    for i in 0..n {
        let r = fis.inputs[i].range;
        let span = (r[1] - r[0]).max(1.0);
        for x in [r[0] - span, r[1] + 2.0 * span, f64::NAN] {
            let mut v = mid.clone();
            v[i] = x as f32;
            out.push(v);
        }
    }
    out
}

/// The generated code's documented semantics, in f64 through the core: clamp each input
/// to its range, NaN reads as the midpoint. The first output.
pub fn reference(fis: &Fis, v: &[f32]) -> f64 {
    reference_all(fis, v)[0]
}

/// [`reference`] for every output.
pub fn reference_all(fis: &Fis, v: &[f32]) -> Vec<f64> {
    let x: Vec<f64> = v
        .iter()
        .zip(&fis.inputs)
        .map(|(&x, i)| {
            let (lo, hi) = (i.range[0] as f32, i.range[1] as f32);
            let c = if x.is_nan() {
                0.5 * (lo + hi)
            } else {
                x.clamp(lo, hi)
            };
            c as f64
        })
        .collect();
    let mut y = vec![0.0; fis.n_outputs()];
    Evaluator::new(fis).eval_all(&x, &mut y);
    y
}

/// The error bound a generated file states in its header for each of its `m` outputs.
pub fn stated_bounds(text: &str, m: usize) -> Vec<f64> {
    if m == 1 {
        return vec![stated_bound(text)];
    }
    let lines: Vec<&str> = text.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.contains("vs the core's f64 evaluation on"))
        .expect("header states its errors per output");
    lines[at + 1..=at + m]
        .iter()
        .map(|l| l.split_whitespace().last().unwrap().parse().unwrap())
        .collect()
}

/// The error bound a generated file states in its header.
pub fn stated_bound(text: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.contains("vs the core's f64 evaluation:"))
        .expect("header states its error");
    let after = line.split("evaluation:").nth(1).unwrap();
    after.split_whitespace().next().unwrap().parse().unwrap()
}

/// A committed generated set of the defaults (`altitude_eval`, `attitude_phi_lut`, …)
/// and what it evaluates.
pub struct DefaultSet {
    /// The model file it was generated from (datasets/models/altitude.json or attitude.json).
    pub model: anfis::format::model::Model,
    /// The system it evaluates: the model, or the attitude model as its axis flies it.
    pub fis: Fis,
    /// The integral its controller step adds, if any.
    pub integral: Option<anfis_flight::control::Integral>,
}

/// The default set named by a generated file's stem.
pub fn default_set(stem: &str) -> DefaultSet {
    let mut parts = stem.split('_');
    let name = parts.next().unwrap();
    let model =
        anfis::format::read_model(&root().join(format!("datasets/models/{name}.json"))).unwrap();
    let prov = model.provenance.as_ref();
    let axis = parts
        .next()
        .and_then(anfis::Axis::from_name)
        .and_then(anfis::Axis::attitude_index);
    let fis = match (axis, prov.and_then(|p| p.axis_gains)) {
        (Some(k), Some(g)) => g.apply(&model.fis).unwrap()[k].clone(),
        _ => model.fis.clone(),
    };
    let integral = prov.and_then(|p| p.integral);
    DefaultSet {
        model,
        fis,
        integral,
    }
}

pub mod golden;

/// Every file under `dir` (recursively), sorted.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Compares each of `files` in `fresh_dir` with `tests/golden/<sub>/` byte for byte; with
/// `UPDATE_GOLDEN=1` rewrites the golden copies instead.
pub fn check_golden_files(fresh_dir: &Path, files: &[String], sub: &str) {
    let dir = root().join("tests/golden").join(sub);
    for f in files {
        let fresh = std::fs::read_to_string(fresh_dir.join(f)).unwrap();
        golden::check(&dir.join(f), &format!("tests/golden/{sub}/{f}"), &fresh);
    }
}

/// Runs `cmd` with `input` on its stdin and returns its stdout; the input is written from
/// another thread, so a child whose output fills its pipe first cannot deadlock us.
pub fn run_with_input(cmd: &mut Command, input: String) -> String {
    use std::io::Write as _;
    use std::process::Stdio;
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()).unwrap());
    let o = child.wait_with_output().unwrap();
    writer.join().unwrap();
    assert!(o.status.success(), "{cmd:?} failed: {}", o.status);
    String::from_utf8(o.stdout).unwrap()
}

/// Lines of three f32 bit patterns in hex (what the autopilot drivers print).
pub fn hex_triples(out: &str) -> Vec<[f32; 3]> {
    out.lines()
        .map(|l| {
            let v: Vec<f32> = l
                .split_whitespace()
                .map(|h| f32::from_bits(u32::from_str_radix(h, 16).unwrap()))
                .collect();
            assert_eq!(v.len(), 3, "`{l}`");
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// The width and height in a PNG file's IHDR chunk (asserting it is a PNG).
pub fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n") && &bytes[12..16] == b"IHDR");
    let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The width and height an SVG document's root element states.
pub fn svg_size(svg: &str) -> (u32, u32) {
    let attr = |name: &str| -> u32 {
        let root = &svg[..svg.find('>').unwrap_or(svg.len())];
        let v = root.split(&format!(" {name}=\"")).nth(1).unwrap();
        v[..v.find('"').unwrap()].parse().unwrap()
    };
    (attr("width"), attr("height"))
}
