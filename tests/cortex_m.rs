//! The generated C run on emulated Cortex-M cores: every committed model's sources and the
//! golden systems, eval and lut, cross-compiled with `arm-none-eabi-gcc` and run under
//! `qemu-system-arm` on the MPS2 AN386 (Cortex-M4F, hard float) and AN385 (Cortex-M3, soft
//! float) boards, output over semihosting (newlib's rdimon). The outputs are compared with
//! the same harness compiled for the host, and each run measures on the M4F its stack use
//! (by painting the stack) and its instructions per evaluation (QEMU `-icount shift=0`
//! makes one instruction one virtual nanosecond, read from SysTick and calibrated by a loop
//! of known length; a mean over at least 1,000 evaluations of the golden vectors, less
//! the loop's own cost).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::golden::{c_files, model_for, CFLAGS};
use crate::support::{on_ci, root, stated_bound, tmpdir, vectors};

struct Board {
    name: &'static str,
    machine: &'static str,
    flags: &'static [&'static str],
}

const BOARDS: [Board; 2] = [
    Board {
        name: "cortex-m4f",
        machine: "mps2-an386",
        flags: &[
            "-mcpu=cortex-m4",
            "-mthumb",
            "-mfpu=fpv4-sp-d16",
            "-mfloat-abi=hard",
        ],
    },
    Board {
        name: "cortex-m3",
        machine: "mps2-an385",
        flags: &["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"],
    },
];

/// Whether the cross toolchain and the emulator are here; under CI (which installs them)
/// their absence is a failure.
fn tools() -> bool {
    let have = |c: &str, a: &str| {
        Command::new(c)
            .arg(a)
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let ok = have("arm-none-eabi-gcc", "--version") && have("qemu-system-arm", "--version");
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

/// The harness: the golden vectors as bit patterns, each output printed as its bits; on
/// ARM also the deepest stack the evaluations reached and the instructions per call.
fn harness(name: &str, vs: &[Vec<f32>]) -> String {
    let upper = name.to_ascii_uppercase();
    let bits: Vec<String> = vs
        .iter()
        .flatten()
        .map(|x| format!("0x{:08x}u", x.to_bits()))
        .collect();
    let mut s = String::new();
    let _ = write!(
        s,
        r#"#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "{name}.h"

static const uint32_t V[] = {{{bits}}};
#define N {upper}_NUM_INPUTS
#define COUNT {count}u
#define REPS {reps}u

static float input(uint32_t b) {{ float x; memcpy(&x, &b, sizeof x); return x; }}
static unsigned long bits_of(float x) {{ uint32_t b; memcpy(&b, &x, sizeof b); return (unsigned long)b; }}

#if defined(__arm__)
/* SysTick as a 24-bit down-counter of the processor clock: QEMU drives it from the virtual
 * clock, which -icount shift=0 advances by one nanosecond per instruction. (Semihosting's
 * SYS_ELAPSED reads the host's clock instead, so it cannot count instructions.) */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
static void systick_start(void) {{ SYST_RVR = 0xFFFFFFu; SYST_CVR = 0u; SYST_CSR = 5u; }}
static uint32_t ticks_since(uint32_t start) {{ return (start - SYST_CVR) & 0xFFFFFFu; }}
#define PAINT_WORDS 4096u
static uint32_t *stack_pointer(void) {{
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    return sp;
}}
__attribute__((noinline)) static float identity(const float *in) {{ return in[0]; }}
#endif

static uint32_t OUT[COUNT];

int main(void) {{
    float in[N];
    unsigned i, j;
#if defined(__arm__)
    /* Paint the stack below this frame, run every vector, and find the deepest word the
     * evaluations wrote: the stack they used, newlib's expf/powf included (printing comes
     * after, so its stack is not counted). */
    uint32_t *sp = stack_pointer() - 1;
    uint32_t *deepest = sp;
    for (i = 0; i < PAINT_WORDS; ++i) sp[-(long)i] = 0xDEADBEEFu;
#endif
    for (i = 0; i < COUNT; ++i) {{
        for (j = 0; j < N; ++j) in[j] = input(V[i * N + j]);
        OUT[i] = (uint32_t)bits_of({name}_eval(in));
    }}
#if defined(__arm__)
    for (i = PAINT_WORDS - 1; i > 0; --i) {{
        if (sp[-(long)i] != 0xDEADBEEFu) {{ deepest = sp - i; break; }}
    }}
#endif
    for (i = 0; i < COUNT; ++i) printf("%08lx\n", (unsigned long)OUT[i]);
#if defined(__arm__)
    printf("stack %lu\n", (unsigned long)((sp - deepest) * 4u));
    {{
        /* Instructions per call over REPS passes of every vector, less the same loops
         * calling a function that only returns its first input; ticks are converted to
         * instructions by a loop of known length (subs + bne: 2 per pass). */
        volatile float sink = 0.0f;
        uint32_t t, eval_ticks, base_ticks, cal_ticks, n = 100000u;
        unsigned r;
        systick_start();
        t = SYST_CVR;
        __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n));
        cal_ticks = ticks_since(t);
        t = SYST_CVR;
        for (r = 0; r < REPS; ++r) {{
            for (i = 0; i < COUNT; ++i) {{
                for (j = 0; j < N; ++j) in[j] = input(V[i * N + j]);
                sink = {name}_eval(in);
            }}
        }}
        eval_ticks = ticks_since(t);
        t = SYST_CVR;
        for (r = 0; r < REPS; ++r) {{
            for (i = 0; i < COUNT; ++i) {{
                for (j = 0; j < N; ++j) in[j] = input(V[i * N + j]);
                sink = identity(in);
            }}
        }}
        base_ticks = ticks_since(t);
        (void)sink;
        printf("instructions %lu\n",
               (unsigned long)(((uint64_t)(eval_ticks - base_ticks) * 200000u / cal_ticks) / (COUNT * REPS)));
    }}
#endif
    return 0;
}}
"#,
        bits = bits.join(", "),
        count = vs.len(),
        reps = 1000usize.div_ceil(vs.len())
    );
    s
}

fn run(cmd: &mut Command) -> String {
    let o = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        o.status.success(),
        "{cmd:?} failed ({}):\n{}{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// What one run printed: the outputs, and on ARM the stack and instruction figures.
struct Run {
    outputs: Vec<u32>,
    stack: Option<u64>,
    instructions: Option<u64>,
}

fn parse(out: &str) -> Run {
    let mut r = Run {
        outputs: Vec::new(),
        stack: None,
        instructions: None,
    };
    for line in out.lines() {
        if let Some(v) = line.strip_prefix("stack ") {
            r.stack = Some(v.trim().parse().unwrap());
        } else if let Some(v) = line.strip_prefix("instructions ") {
            r.instructions = Some(v.trim().parse().unwrap());
        } else {
            r.outputs
                .push(u32::from_str_radix(line.trim(), 16).unwrap());
        }
    }
    r
}

fn on_board(b: &Board, c: &Path, main: &Path, dir: &Path) -> Run {
    let stem = c.file_stem().unwrap().to_str().unwrap();
    let elf = dir.join(format!("{stem}-{}.elf", b.name));
    let arm = root().join("tests/support/arm");
    run(Command::new("arm-none-eabi-gcc")
        .args(CFLAGS)
        .args(b.flags)
        .args(["-O2", "--specs=rdimon.specs", "-nostartfiles", "-T"])
        .arg(arm.join("link.ld"))
        .arg(format!("-I{}", c.parent().unwrap().display()))
        .arg(arm.join("start.c"))
        .arg(main)
        .arg(c)
        .args(["-lm", "-o"])
        .arg(&elf));
    parse(&run(Command::new("timeout")
        .args(["120", "qemu-system-arm", "-M", b.machine, "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args(["-icount", "shift=0", "-kernel"])
        .arg(&elf)))
}

fn on_host(c: &Path, main: &Path, dir: &Path) -> Run {
    let stem = c.file_stem().unwrap().to_str().unwrap();
    let exe = dir.join(format!("{stem}-host"));
    run(Command::new("cc")
        .args(CFLAGS)
        .arg("-O2")
        .arg(format!("-I{}", c.parent().unwrap().display()))
        .arg(main)
        .arg(c)
        .args(["-lm", "-o"])
        .arg(&exe));
    parse(&run(&mut Command::new(&exe)))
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
    files.sort();
    for c in &files {
        let fis = model_for(c);
        let text = std::fs::read_to_string(c).unwrap();
        let is_lut = text.contains("variant: lut");
        let vs = vectors(&fis);
        let stem = c.file_stem().unwrap().to_str().unwrap();
        let main = dir.join(format!("main_{stem}.c"));
        std::fs::write(&main, harness(stem, &vs)).unwrap();
        let host = on_host(c, &main, &dir);
        assert_eq!(host.outputs.len(), vs.len(), "{stem}: host output count");
        for b in &BOARDS {
            let arm = on_board(b, c, &main, &dir);
            assert_eq!(
                arm.outputs.len(),
                vs.len(),
                "{stem} on {}: output count",
                b.name
            );
            let mut same = 0;
            let mut worst = 0.0f64;
            for (k, (&a, &h)) in arm.outputs.iter().zip(&host.outputs).enumerate() {
                let (fa, fh) = (f32::from_bits(a), f32::from_bits(h));
                assert!(
                    fa.is_finite(),
                    "{stem} on {}: non-finite output at {:?}",
                    b.name,
                    vs[k]
                );
                if a == h {
                    same += 1;
                }
                worst = worst.max((fa as f64 - fh as f64).abs());
            }
            if is_lut {
                assert_eq!(
                    same,
                    vs.len(),
                    "{stem} on {}: lut differs from the host",
                    b.name
                );
            } else {
                let scale = host
                    .outputs
                    .iter()
                    .map(|&h| f32::from_bits(h).abs())
                    .fold(0.0f32, f32::max);
                let tol = stated_bound(&text) + (scale * f32::EPSILON) as f64;
                assert!(
                    worst <= tol,
                    "{stem} on {}: max |target − host| {worst} > {tol}",
                    b.name
                );
            }
            let (stack, instructions) = (arm.stack.unwrap(), arm.instructions.unwrap());
            assert!(
                instructions > 0 && stack < 4096 * 4,
                "{stem} on {}: implausible figures",
                b.name
            );
            let line = format!(
                "{stem} on {}: {same}/{} outputs bit-identical to the host, max |Δ| {worst:.3e}, stack {} B, {} instructions per evaluation",
                b.name,
                vs.len(),
                stack,
                instructions
            );
            eprintln!("{line}");
            report.push(line);
        }
    }
    assert!(report.len() >= 2 * 8, "{report:?}");
}
