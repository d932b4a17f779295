//! Generated C on emulated Cortex-M cores: the QEMU MPS2 boards AN386 (Cortex-M4F, hard
//! float) and AN385 (Cortex-M3, soft float), newlib's rdimon semihosting for output, and a
//! harness that also measures stack use and instructions per evaluation. Used by
//! `codegen --json` (the M4F figures) and by the tests (both cores, every golden file).

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use crate::error::NativeError;

/// Start-up code: vector table, FPU enable through CPACR, .bss, semihosting, exit.
pub const START_C: &str = include_str!("../arm/start.c");
/// Linker script: code and data in SSRAM1 at 0 (QEMU loads them), stack in SSRAM2.
pub const LINK_LD: &str = include_str!("../arm/link.ld");

/// A QEMU board and the compiler flags of its core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Board {
    /// `cortex-m4f`, `cortex-m3`.
    pub name: &'static str,
    /// QEMU machine.
    pub machine: &'static str,
    /// `arm-none-eabi-gcc` core flags.
    pub flags: &'static [&'static str],
}

/// MPS2 AN386: Cortex-M4F, `-mfpu=fpv4-sp-d16 -mfloat-abi=hard`.
pub const M4F: Board = Board {
    name: "cortex-m4f",
    machine: "mps2-an386",
    flags: &[
        "-mcpu=cortex-m4",
        "-mthumb",
        "-mfpu=fpv4-sp-d16",
        "-mfloat-abi=hard",
    ],
};

/// MPS2 AN385: Cortex-M3, soft float.
pub const M3: Board = Board {
    name: "cortex-m3",
    machine: "mps2-an385",
    flags: &["-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"],
};

/// How the instruction counts are obtained, for reports.
pub const INSTRUCTIONS_COUNTED_BY: &str =
    "QEMU -icount shift=0 read through SysTick, calibrated by a loop of known length; instructions, not cycles";

/// Whether `arm-none-eabi-gcc` and `qemu-system-arm` can be run.
pub fn available() -> bool {
    let have = |c: &str| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    have("arm-none-eabi-gcc") && have("qemu-system-arm")
}

/// What a run printed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Measured {
    /// Output bit patterns, vector by vector, one per output.
    pub outputs: Vec<u32>,
    /// Deepest stack the evaluations used (ARM only).
    pub stack_bytes: Option<u64>,
    /// Mean instructions per evaluation (ARM only).
    pub instructions_per_eval: Option<u64>,
}

/// Parses a harness's output.
pub fn parse(out: &str) -> Result<Measured, NativeError> {
    let mut r = Measured {
        outputs: Vec::new(),
        stack_bytes: None,
        instructions_per_eval: None,
    };
    for line in out.lines() {
        let bad = || NativeError::Protocol(format!("unexpected harness output `{line}`"));
        if let Some(v) = line.strip_prefix("stack ") {
            r.stack_bytes = Some(v.trim().parse().map_err(|_| bad())?);
        } else if let Some(v) = line.strip_prefix("instructions ") {
            r.instructions_per_eval = Some(v.trim().parse().map_err(|_| bad())?);
        } else {
            r.outputs
                .push(u32::from_str_radix(line.trim(), 16).map_err(|_| bad())?);
        }
    }
    Ok(r)
}

fn run_command(cmd: &mut Command) -> Result<String, NativeError> {
    let o = cmd
        .output()
        .map_err(|e| NativeError::Tool(format!("{cmd:?}: {e}")))?;
    if !o.status.success() {
        return Err(NativeError::Tool(format!(
            "{cmd:?} failed ({}):\n{}{}",
            o.status,
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )));
    }
    String::from_utf8(o.stdout).map_err(|e| NativeError::Protocol(e.to_string()))
}

/// Builds the generated `c` (its header beside it) with [`harness`] over `vectors` for
/// `board` (`-O2` and `cflags`) in `scratch`, runs it under QEMU and parses what it printed.
pub fn run_on(
    board: &Board,
    c: &Path,
    vectors: &[Vec<f32>],
    scratch: &Path,
    cflags: &[&str],
) -> Result<Measured, NativeError> {
    let stem = c
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| NativeError::Missing(c.to_path_buf()))?;
    parse(&run_main(
        board,
        &harness(stem, vectors),
        c,
        scratch,
        cflags,
    )?)
}

/// Builds `main` (a C `main`, e.g. [`harness`]) with the generated `c` for `board` and
/// returns what it printed under QEMU.
pub fn run_main(
    board: &Board,
    main: &str,
    c: &Path,
    scratch: &Path,
    cflags: &[&str],
) -> Result<String, NativeError> {
    let stem = c
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| NativeError::Missing(c.to_path_buf()))?;
    std::fs::create_dir_all(scratch).map_err(|e| NativeError::io(scratch, e))?;
    let write = |name: &str, text: &str| {
        let p = scratch.join(name);
        std::fs::write(&p, text)
            .map_err(|e| NativeError::io(&p, e))
            .map(|_| p)
    };
    let start = write("start.c", START_C)?;
    let link = write("link.ld", LINK_LD)?;
    let main = write(&format!("main_{stem}_{}.c", board.name), main)?;
    let elf = scratch.join(format!("{stem}-{}.elf", board.name));
    let include = format!("-I{}", c.parent().unwrap_or(Path::new(".")).display());
    run_command(
        Command::new("arm-none-eabi-gcc")
            .args(cflags)
            .args(board.flags)
            .args(["-O2", "--specs=rdimon.specs", "-nostartfiles", "-T"])
            .arg(&link)
            .arg(&include)
            .arg(&start)
            .arg(&main)
            .arg(c)
            .args(["-lm", "-o"])
            .arg(&elf),
    )?;
    run_command(
        Command::new("timeout")
            .args(["120", "qemu-system-arm", "-M", board.machine, "-nographic"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .args(["-icount", "shift=0", "-kernel"])
            .arg(&elf),
    )
}

/// The probe vectors of [`profile_m4f`] over input ranges `ranges`: a grid of 9 points
/// per input for up to two inputs, 3 for up to four, else the midpoint and each range's
/// two ends with the other inputs at their midpoints.
pub fn probe_grid(ranges: &[[f64; 2]]) -> Vec<Vec<f32>> {
    let n = ranges.len();
    let at = |i: usize, k: usize, per: usize| {
        let r = ranges[i];
        (r[0] + (r[1] - r[0]) * k as f64 / (per - 1) as f64) as f32
    };
    if n <= 4 {
        let per: usize = if n <= 2 { 9 } else { 3 };
        return (0..per.pow(n as u32))
            .map(|idx| {
                let mut rest = idx;
                (0..n)
                    .map(|i| {
                        let k = rest % per;
                        rest /= per;
                        at(i, k, per)
                    })
                    .collect()
            })
            .collect();
    }
    let mid: Vec<f32> = (0..n).map(|i| at(i, 1, 3)).collect();
    let mut v = vec![mid.clone()];
    for i in 0..n {
        for k in [0, 2] {
            let mut x = mid.clone();
            x[i] = at(i, k, 3);
            v.push(x);
        }
    }
    v
}

/// Stack and instructions per evaluation of the generated C `c` on the emulated
/// Cortex-M4F over [`probe_grid`] of `ranges` (`-std=c99 -O2`), built in a scratch
/// directory under the system's temporary directory that is removed afterwards.
pub fn profile_m4f(c: &Path, ranges: &[[f64; 2]]) -> Result<Measured, NativeError> {
    let scratch = std::env::temp_dir().join(format!("anfis-m4f-profile-{}", std::process::id()));
    let run = run_on(&M4F, c, &probe_grid(ranges), &scratch, &["-std=c99"]);
    let _ = std::fs::remove_dir_all(&scratch);
    run
}

/// A C `main` for the generated `<name>.h`: `vs` as bit patterns, every output of every
/// vector printed as its bits (`%08lx`, vector by vector, outputs in order); on ARM also `stack <bytes>` (the deepest stack the evaluations
/// reached, by painting) and `instructions <n>` per evaluation (SysTick under QEMU
/// `-icount shift=0`, calibrated by a loop of known length, less the loop's own cost).
pub fn harness(name: &str, vs: &[Vec<f32>]) -> String {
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
#define M {upper}_NUM_OUTPUTS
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

static uint32_t OUT[COUNT * M];

int main(void) {{
    float in[N];
    float o[M];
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
        {name}_eval_all(in, o);
        for (j = 0; j < M; ++j) OUT[i * M + j] = (uint32_t)bits_of(o[j]);
    }}
#if defined(__arm__)
    for (i = PAINT_WORDS - 1; i > 0; --i) {{
        if (sp[-(long)i] != 0xDEADBEEFu) {{ deepest = sp - i; break; }}
    }}
#endif
    for (i = 0; i < COUNT * M; ++i) printf("%08lx\n", (unsigned long)OUT[i]);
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
                {name}_eval_all(in, o);
                sink = o[0];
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
