//! [`NativeLoader`]: builds each language's generated sets once and starts a host process
//! per run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anfis_firmware::{AxisSteps, FirmwareError, FirmwareLoader, FirmwareRun, Lang};

use crate::error::NativeError;

use crate::proxy::Hosted;

/// Makes the command that hosts (library, the sets of z, φ, θ, ψ).
pub type HostCommand = Box<dyn Fn(&Path, &[String; 4]) -> Command>;

/// Builds generated sets into `scratch` and flies them in host processes.
pub struct NativeLoader {
    scratch: PathBuf,
    host: HostCommand,
    built: BTreeMap<(PathBuf, Lang), Result<PathBuf, NativeError>>,
}

impl NativeLoader {
    /// A loader building into `scratch`; `host` makes the command of a host process
    /// (e.g. the `anfis` binary's `firmware-host` subcommand).
    pub fn new(scratch: PathBuf, host: HostCommand) -> NativeLoader {
        NativeLoader {
            scratch,
            host,
            built: BTreeMap::new(),
        }
    }

    fn library(&mut self, generated: &Path, lang: Lang) -> Result<PathBuf, NativeError> {
        let key = (generated.to_path_buf(), lang);
        if let Some(r) = self.built.get(&key) {
            return r.clone();
        }
        // Every set of the language in one library: eval and lut of every loop.
        let sets: Vec<String> = FirmwareRun::ALL
            .iter()
            .filter(|r| r.lang == lang)
            .flat_map(|r| r.sets())
            .collect();
        let r = match lang {
            Lang::C => crate::compile::build_c(generated, &sets, &self.scratch),
            Lang::Rust => crate::compile::build_rust(generated, &sets, &self.scratch),
        };
        self.built.insert(key, r.clone());
        r
    }
}

impl FirmwareLoader for NativeLoader {
    fn load(
        &mut self,
        generated: &Path,
        run: FirmwareRun,
    ) -> Result<Box<dyn AxisSteps>, FirmwareError> {
        let lib = self.library(generated, run.lang)?;
        let cmd = (self.host)(&lib, &run.sets());
        Ok(Box::new(Hosted::spawn(cmd, run.name().to_string())?))
    }
}
