//! Sizes of generated C on Cortex-M4F, when the cross-compiler is installed.

use std::path::Path;
use std::process::Command;

/// Flash and static RAM of a compiled object, from `arm-none-eabi-size`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    /// .text bytes.
    pub text: u64,
    /// .data bytes.
    pub data: u64,
    /// .bss bytes.
    pub bss: u64,
}

impl Size {
    /// Flash: text + data.
    pub fn flash(&self) -> u64 {
        self.text + self.data
    }

    /// Static RAM: data + bss.
    pub fn ram(&self) -> u64 {
        self.data + self.bss
    }
}

/// `c` compiled for Cortex-M4F (`arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb
/// -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os`) and measured; `None` when the cross-compiler
/// is not installed or the build fails.
pub fn cortex_m4f_size(c: &Path, scratch: &Path) -> Option<Size> {
    let obj = scratch.join(format!("anfis-m4-{}.o", std::process::id()));
    let built = Command::new("arm-none-eabi-gcc")
        .args([
            "-std=c99",
            "-mcpu=cortex-m4",
            "-mthumb",
            "-mfpu=fpv4-sp-d16",
            "-mfloat-abi=hard",
            "-Os",
            "-c",
        ])
        .arg(c)
        .arg("-o")
        .arg(&obj)
        .output()
        .ok()
        .filter(|o| o.status.success());
    let size = built.and_then(|_| Command::new("arm-none-eabi-size").arg(&obj).output().ok());
    let _ = std::fs::remove_file(&obj);
    let text = String::from_utf8_lossy(&size?.stdout).into_owned();
    let f: Vec<u64> = text
        .lines()
        .nth(1)?
        .split_whitespace()
        .take(3)
        .filter_map(|v| v.parse().ok())
        .collect();
    (f.len() == 3).then(|| Size {
        text: f[0],
        data: f[1],
        bss: f[2],
    })
}

/// The Cortex-M4F figures of the generated C `c` over inputs of `ranges`: its size, and
/// with `profile` (and QEMU installed) the stack and instructions per evaluation on the
/// emulated core; `None` when the cross-compiler is missing or the build fails.
pub fn m4f_figures(
    c: &Path,
    ranges: &[[f64; 2]],
    profile: bool,
) -> Option<anfis_firmware::CortexM4f> {
    let size = cortex_m4f_size(c, &std::env::temp_dir())?;
    let run = (profile && crate::cortex_m::available())
        .then(|| crate::cortex_m::profile_m4f(c, ranges).ok())
        .flatten();
    Some(anfis_firmware::CortexM4f {
        flash_bytes: size.flash(),
        ram_bytes: size.ram(),
        text: size.text,
        data: size.data,
        bss: size.bss,
        stack_bytes: run.as_ref().and_then(|r| r.stack_bytes),
        instructions_per_eval: run.as_ref().and_then(|r| r.instructions_per_eval),
        instructions_counted_by: run
            .as_ref()
            .map(|_| crate::cortex_m::INSTRUCTIONS_COUNTED_BY),
    })
}
