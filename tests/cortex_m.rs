//! The generated C run on emulated Cortex-M cores: every committed model's sources and the
//! golden systems, eval and lut, cross-compiled with `arm-none-eabi-gcc` and run under
//! `qemu-system-arm` on the MPS2 AN386 (Cortex-M4F, hard float) and AN385 (Cortex-M3, soft
//! float) boards, output over semihosting (newlib's rdimon). The outputs are compared with
//! the same harness compiled for the host, and each run measures on the M4F its stack use
//! (by painting the stack) and its instructions per evaluation (QEMU `-icount shift=0`
//! makes one instruction one virtual nanosecond, read from SysTick and calibrated by a loop
//! of known length; a mean over at least 1,000 evaluations of the golden vectors, less
//! the loop's own cost).

use std::path::{Path, PathBuf};
use std::process::Command;

use anfis_native::cortex_m::{self, Board, Measured, M3, M4F};

use crate::golden::{c_files, model_for, CFLAGS};
use crate::support::{on_ci, stated_bounds, tmpdir, vectors};

/// Whether the cross toolchain and the emulator are here; under CI (which installs them)
/// their absence is a failure.
fn tools() -> bool {
    let ok = cortex_m::available();
    if !ok {
        assert!(
            !on_ci(),
            "arm-none-eabi-gcc or qemu-system-arm missing; .ci/run installs gcc-arm-none-eabi, \
             libnewlib-arm-none-eabi and qemu-system-arm"
        );
        eprintln!("skipped: arm-none-eabi-gcc / qemu-system-arm not installed");
    }
    ok
}

/// The same harness built for the host.
fn on_host(c: &Path, vs: &[Vec<f32>], dir: &Path) -> Measured {
    let stem = c.file_stem().unwrap().to_str().unwrap();
    let main = dir.join(format!("main_{stem}_host.c"));
    std::fs::write(&main, cortex_m::harness(stem, vs)).unwrap();
    let exe = dir.join(format!("{stem}-host"));
    let o = Command::new("cc")
        .args(CFLAGS)
        .arg("-O2")
        .arg(format!("-I{}", c.parent().unwrap().display()))
        .arg(&main)
        .arg(c)
        .args(["-lm", "-o"])
        .arg(&exe)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(&exe).output().unwrap();
    assert!(o.status.success());
    cortex_m::parse(&String::from_utf8(o.stdout).unwrap()).unwrap()
}

/// Every C file on both boards: lut bit for bit as on the host (it is arithmetic only);
/// eval bit for bit where newlib's expf/powf round as glibc's do, and everywhere within
/// the file's stated error of the host's output (plus one f32 ulp of the output scale).
#[test]
fn generated_c_runs_on_emulated_cortex_m4f_and_m3() {
    if !tools() {
        return;
    }
    let dir = tmpdir("cortex-m");
    let mut report = Vec::new();
    let mut files: Vec<PathBuf> = c_files();
    let boards: [Board; 2] = [M4F, M3];
    files.sort();
    for c in &files {
        let fis = model_for(c);
        let text = std::fs::read_to_string(c).unwrap();
        let is_lut = text.contains("variant: lut");
        let vs = vectors(&fis);
        let stem = c.file_stem().unwrap().to_str().unwrap();
        let m = fis.n_outputs();
        let host = on_host(c, &vs, &dir);
        assert_eq!(
            host.outputs.len(),
            vs.len() * m,
            "{stem}: host output count"
        );
        for b in &boards {
            let arm = cortex_m::run_on(b, c, &vs, &dir, CFLAGS)
                .unwrap_or_else(|e| panic!("{stem} on {}: {e}", b.name));
            assert_eq!(
                arm.outputs.len(),
                vs.len() * m,
                "{stem} on {}: output count",
                b.name
            );
            let mut same = 0;
            // Per output: the largest |target − host|.
            let mut worst = vec![0.0f64; m];
            for (k, (&a, &h)) in arm.outputs.iter().zip(&host.outputs).enumerate() {
                let (fa, fh) = (f32::from_bits(a), f32::from_bits(h));
                assert!(
                    fa.is_finite(),
                    "{stem} on {}: non-finite output at {:?}",
                    b.name,
                    vs[k / m]
                );
                if a == h {
                    same += 1;
                }
                worst[k % m] = worst[k % m].max((fa as f64 - fh as f64).abs());
            }
            if is_lut {
                assert_eq!(
                    same,
                    vs.len() * m,
                    "{stem} on {}: lut differs from the host",
                    b.name
                );
            } else {
                let bounds = stated_bounds(&text, m);
                for j in 0..m {
                    let scale = host
                        .outputs
                        .iter()
                        .skip(j)
                        .step_by(m)
                        .map(|&h| f32::from_bits(h).abs())
                        .fold(0.0f32, f32::max);
                    let tol = bounds[j] + (scale * f32::EPSILON) as f64;
                    assert!(
                        worst[j] <= tol,
                        "{stem} on {} output {}: max |target − host| {} > {tol}",
                        b.name,
                        j + 1,
                        worst[j]
                    );
                }
            }
            let worst = worst.iter().copied().fold(0.0, f64::max);
            let (stack, instructions) =
                (arm.stack_bytes.unwrap(), arm.instructions_per_eval.unwrap());
            assert!(
                instructions > 0 && stack < 4096 * 4,
                "{stem} on {}: implausible figures",
                b.name
            );
            let line = format!(
                "{stem} on {}: {same}/{} outputs bit-identical to the host, max |Δ| {worst:.3e}, stack {} B, {} instructions per evaluation",
                b.name,
                vs.len() * m,
                stack,
                instructions
            );
            eprintln!("{line}");
            report.push(line);
        }
    }
    assert!(report.len() >= 2 * 8, "{report:?}");
}

/// `codegen --json` carries the M4F figures the issue asks for: flash, static RAM, stack
/// and instructions per evaluation, and says how the instructions were counted.
#[test]
fn codegen_json_reports_cortex_m4f_stack_and_instructions() {
    if !tools() {
        return;
    }
    let dir = tmpdir("m4f-json");
    for variant in ["eval", "lut"] {
        let o = crate::support::anfis(&[
            "codegen",
            "--model",
            crate::support::root()
                .join("datasets/models/altitude.json")
                .to_str()
                .unwrap(),
            "--lang",
            "c",
            "--variant",
            variant,
            "--out-dir",
            dir.to_str().unwrap(),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let m4 = &j["cortex_m4f"];
        for key in [
            "flash_bytes",
            "ram_bytes",
            "stack_bytes",
            "instructions_per_eval",
        ] {
            assert!(m4[key].is_u64(), "{variant}: {key} missing in {m4}");
        }
        assert!(m4["instructions_per_eval"].as_u64().unwrap() > 10, "{m4}");
        assert!(m4["instructions_counted_by"]
            .as_str()
            .unwrap()
            .contains("icount"));
    }
}
