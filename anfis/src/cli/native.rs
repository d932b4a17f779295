//! Building the generated firmware and loading it to fly: the C sources compiled into a
//! shared library with the C compiler the cc crate finds, the Rust modules into a cdylib
//! with cargo, both loaded with libloading and called through FFI every control tick.

use std::ffi::c_void;
use std::path::{Path, PathBuf};
use std::process::Command;

use anfis::verify::AxisSteps;
use anyhow::{anyhow, bail, Context};
use libloading::Library;

/// The four sets the pipeline generates, `<model>_<variant>`.
pub const SETS: [&str; 4] = [
    "altitude_eval",
    "altitude_lut",
    "attitude_eval",
    "attitude_lut",
];

/// The generated C controller state (`<name>_state_t` in the generated header).
#[repr(C)]
#[derive(Clone, Copy, Default)]
pub struct CState {
    xf: f32,
    primed: i32,
}

type CStep = unsafe extern "C" fn(*mut CState, f32, f32) -> f32;
type RsNew = unsafe extern "C" fn() -> *mut c_void;
type RsStep = unsafe extern "C" fn(*mut c_void, f32, f32) -> f32;
type RsFree = unsafe extern "C" fn(*mut c_void);

/// Compiles `dir/c/*.c` of the four sets into a shared library.
pub fn build_c(gen: &Path, scratch: &Path) -> anyhow::Result<PathBuf> {
    let cdir = gen.join("c");
    let sources: Vec<PathBuf> = SETS.iter().map(|s| cdir.join(format!("{s}.c"))).collect();
    for s in &sources {
        if !s.exists() {
            bail!("generated C source {} is missing", s.display());
        }
    }
    std::fs::create_dir_all(scratch)?;
    let out = scratch.join("libanfis_generated_c.so");
    let tool = cc::Build::new()
        .target(env!("ANFIS_BUILD_TARGET"))
        .host(env!("ANFIS_BUILD_HOST"))
        .opt_level(2)
        .cargo_metadata(false)
        .cargo_warnings(false)
        .try_get_compiler()
        .context("no C compiler found to build the generated C")?;
    let mut cmd = tool.to_command();
    cmd.args(["-std=c99", "-shared", "-fPIC", "-O2"])
        .arg(format!("-I{}", cdir.display()));
    cmd.args(&sources).arg("-lm").arg("-o").arg(&out);
    let o = cmd.output().context("running the C compiler")?;
    if !o.status.success() {
        bail!(
            "the generated C in {} failed to build:\n{}",
            cdir.display(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
    Ok(out)
}

/// Wraps the generated Rust modules in a cdylib exporting C-ABI step functions and builds it.
pub fn build_rust(gen: &Path, scratch: &Path) -> anyhow::Result<PathBuf> {
    let src = gen.join("rust/src");
    let dir = scratch.join("rust-wrapper");
    std::fs::create_dir_all(dir.join("src"))?;
    let mut lib = String::from("// Built by anfis verify: C-ABI entry points over the generated modules.\n#![allow(dead_code, clippy::all)]\n");
    for s in SETS {
        let file = src.join(format!("{s}.rs"));
        if !file.exists() {
            bail!("generated Rust module {} is missing", file.display());
        }
        let abs = file.canonicalize()?;
        lib.push_str(&format!(
            "#[path = {:?}]\nmod {s};\n#[no_mangle]\npub extern \"C\" fn {s}_rs_new() -> *mut {s}::Controller {{ Box::into_raw(Box::new({s}::Controller::new())) }}\n\
             /// # Safety\n/// `c` comes from `{s}_rs_new` and is not freed.\n#[no_mangle]\npub unsafe extern \"C\" fn {s}_rs_step(c: *mut {s}::Controller, sp: f32, y: f32) -> f32 {{ (*c).step(sp, y) }}\n\
             /// # Safety\n/// `c` comes from `{s}_rs_new`, once.\n#[no_mangle]\npub unsafe extern \"C\" fn {s}_rs_free(c: *mut {s}::Controller) {{ drop(Box::from_raw(c)) }}\n",
            abs.display().to_string()
        ));
    }
    let cargo_toml = "[package]\nname = \"anfis_generated_rs\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n[lib]\ncrate-type = [\"cdylib\"]\npath = \"src/lib.rs\"\n\n[workspace]\n";
    std::fs::write(dir.join("Cargo.toml"), cargo_toml)?;
    std::fs::write(dir.join("src/lib.rs"), lib)?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let o = Command::new(cargo)
        .args([
            "build",
            "--release",
            "--quiet",
            "--offline",
            "--manifest-path",
        ])
        .arg(dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(dir.join("target"))
        .output()
        .context("running cargo to build the generated Rust")?;
    if !o.status.success() {
        bail!(
            "the generated Rust in {} failed to build:\n{}",
            src.display(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
    Ok(dir.join("target/release/libanfis_generated_rs.so"))
}

/// A loaded C controller set: altitude on axis 0, attitude on axes 1–3.
pub struct CPair {
    alt: CStep,
    att: CStep,
    state: [CState; 4],
}

impl CPair {
    /// Looks up `<alt>_step` and `<att>_step` in `lib`.
    pub fn new(lib: &Library, alt: &str, att: &str) -> anyhow::Result<CPair> {
        // The library was built from the generated sources, whose headers declare
        // `float <name>_step(<name>_state_t *, float, float)` with that struct layout.
        let get = |n: &str| symbol::<CStep>(lib, &format!("{n}_step"));
        Ok(CPair {
            alt: get(alt)?,
            att: get(att)?,
            state: [CState::default(); 4],
        })
    }
}

impl AxisSteps for CPair {
    /// Clears every axis's state (the generated step primes itself on its first call).
    fn reset(&mut self) {
        self.state = [CState::default(); 4];
    }

    fn step(&mut self, axis: usize, sp: f32, y: f32) -> f32 {
        let f = if axis == 0 { self.alt } else { self.att };
        // SAFETY: the state is a live, correctly laid-out `<name>_state_t`.
        unsafe { f(&mut self.state[axis], sp, y) }
    }
}

/// A loaded Rust controller set.
pub struct RsPair {
    new: [RsNew; 2],
    step: [RsStep; 2],
    free: [RsFree; 2],
    ctrl: [*mut c_void; 4],
}

impl RsPair {
    /// Looks up the wrapper's entry points for `alt` and `att`.
    pub fn new(lib: &Library, alt: &str, att: &str) -> anyhow::Result<RsPair> {
        // SAFETY (the lookups): the wrapper built by `build_rust` exports exactly these
        // signatures.
        let new: [RsNew; 2] = [
            symbol(lib, &format!("{alt}_rs_new"))?,
            symbol(lib, &format!("{att}_rs_new"))?,
        ];
        let step = [
            symbol(lib, &format!("{alt}_rs_step"))?,
            symbol(lib, &format!("{att}_rs_step"))?,
        ];
        let free = [
            symbol(lib, &format!("{alt}_rs_free"))?,
            symbol(lib, &format!("{att}_rs_free"))?,
        ];
        // SAFETY: the constructors take nothing and return an owned controller.
        let ctrl = unsafe { [new[0](), new[1](), new[1](), new[1]()] };
        Ok(RsPair {
            new,
            step,
            free,
            ctrl,
        })
    }
}

impl AxisSteps for RsPair {
    /// Fresh controllers on every axis.
    fn reset(&mut self) {
        for (k, c) in self.ctrl.iter_mut().enumerate() {
            let which = (k > 0) as usize;
            // SAFETY: each pointer came from the matching `_rs_new` and is freed once.
            unsafe {
                (self.free[which])(*c);
                *c = (self.new[which])();
            }
        }
    }

    fn step(&mut self, axis: usize, sp: f32, y: f32) -> f32 {
        let which = (axis > 0) as usize;
        // SAFETY: the pointer is a live controller of the matching module.
        unsafe { (self.step[which])(self.ctrl[axis], sp, y) }
    }
}

impl Drop for RsPair {
    fn drop(&mut self) {
        for (k, c) in self.ctrl.iter().enumerate() {
            // SAFETY: as in `reset`.
            unsafe { (self.free[(k > 0) as usize])(*c) }
        }
    }
}

/// A function pointer from `lib`; the caller vouches that `T` is the symbol's real type.
fn symbol<T: Copy>(lib: &Library, name: &str) -> anyhow::Result<T> {
    // SAFETY: `T` is one of this module's fn-pointer types, matching the declarations of
    // the generated sources (C) or of the wrapper `build_rust` writes (Rust).
    unsafe {
        Ok(*lib
            .get::<T>(format!("{name}\0").as_bytes())
            .map_err(|e| anyhow!("{name}: {e}"))?)
    }
}

/// Loads a shared library built above.
pub fn load(path: &Path) -> anyhow::Result<Library> {
    // SAFETY: the library is one this process just built from generated sources; loading
    // it runs no initializers beyond the C/Rust runtime's.
    unsafe { Library::new(path).with_context(|| format!("loading {}", path.display())) }
}
