//! `anfis firmware-host` (hidden): the child process that hosts generated controllers
//! for a verification, and the loader that starts it.

use std::path::PathBuf;
use std::process::Command;

use anfis_native::NativeLoader;

use crate::args::HostArgs;

pub fn run(a: HostArgs) -> anyhow::Result<()> {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let sets: [String; 4] = a
        .sets
        .clone()
        .try_into()
        .map_err(|_| anyhow::anyhow!("--sets names four sets (z, phi, theta, psi)"))?;
    anfis_native::host::serve(&a.lib, &sets, &mut stdin.lock(), &mut stdout.lock())
        .map_err(anyhow::Error::new)
}

/// A loader that builds in `scratch` and hosts each run in a child `anfis firmware-host`.
pub fn loader(scratch: PathBuf) -> anyhow::Result<NativeLoader> {
    let exe = std::env::current_exe()?;
    Ok(NativeLoader::new(
        scratch,
        Box::new(move |lib, sets| {
            let mut c = Command::new(&exe);
            c.arg("firmware-host")
                .arg("--lib")
                .arg(lib)
                .arg("--sets")
                .arg(sets.join(","));
            c
        }),
    ))
}
