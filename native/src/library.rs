//! A loaded library of generated controllers: its host entry points
//! (`<set>_ffi_new/_ffi_step/_ffi_free`, from `anfis-codegen`'s shims) held together with
//! the library, so no function pointer outlives it, and controller instances that borrow
//! it. The project's only `unsafe` code.

use std::ffi::c_void;
use std::path::Path;
use std::ptr::NonNull;

use crate::error::NativeError;

type NewFn = unsafe extern "C" fn() -> *mut c_void;
type StepFn = unsafe extern "C" fn(*mut c_void, f32, f32) -> f32;
type FreeFn = unsafe extern "C" fn(*mut c_void);

struct Entry {
    new: NewFn,
    step: StepFn,
    free: FreeFn,
}

/// The controllers of one library, by set.
pub struct Controllers {
    // Declared before `_lib`: dropped first, so no pointer into the library outlives it.
    entries: Vec<Entry>,
    _lib: libloading::Library,
}

/// One controller's state inside the library; freed on drop.
pub struct Instance<'lib> {
    state: NonNull<c_void>,
    entry: &'lib Entry,
}

fn symbol<T: Copy>(lib: &libloading::Library, name: &str) -> Result<T, NativeError> {
    // SAFETY: `T` is one of this module's function-pointer types, and every symbol looked
    // up here is declared with exactly that signature by the shim templates of
    // anfis-codegen (`c_ffi_shim.tmpl`, `rust_ffi_lib.tmpl`), which the library was built
    // from. The pointer is copied out of the `Symbol` and kept only beside the library.
    unsafe {
        lib.get::<T>(format!("{name}\0").as_bytes())
            .map(|s| *s)
            .map_err(|e| NativeError::Library(format!("{name}: {e}")))
    }
}

impl Controllers {
    /// Loads `path` and looks up the entry points of every set in `sets`.
    pub fn load(path: &Path, sets: &[String]) -> Result<Controllers, NativeError> {
        // SAFETY: the library is one this process's parent just built from generated
        // sources and the shim; loading it runs no initializers beyond the C and Rust
        // runtimes'.
        let lib = unsafe { libloading::Library::new(path) }
            .map_err(|e| NativeError::Library(format!("loading {}: {e}", path.display())))?;
        let mut entries = Vec::with_capacity(sets.len());
        for s in sets {
            entries.push(Entry {
                new: symbol(&lib, &format!("{s}_ffi_new"))?,
                step: symbol(&lib, &format!("{s}_ffi_step"))?,
                free: symbol(&lib, &format!("{s}_ffi_free"))?,
            });
        }
        Ok(Controllers { entries, _lib: lib })
    }

    /// A fresh controller of set `k` (its filter primes itself on the first step).
    pub fn instance(&self, k: usize) -> Result<Instance<'_>, NativeError> {
        let entry = self
            .entries
            .get(k)
            .ok_or_else(|| NativeError::Library(format!("no set {k} in the library")))?;
        // SAFETY: `new` takes nothing and returns an owned, zero-initialized state or null.
        let p = unsafe { (entry.new)() };
        let state = NonNull::new(p).ok_or_else(|| {
            NativeError::Library("the controller's state could not be allocated".into())
        })?;
        Ok(Instance { state, entry })
    }
}

impl Instance<'_> {
    /// One control tick.
    pub fn step(&mut self, setpoint: f32, measurement: f32) -> f32 {
        // SAFETY: `state` came from this entry's `new` and is live until drop.
        unsafe { (self.entry.step)(self.state.as_ptr(), setpoint, measurement) }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: `state` came from this entry's `new` and is freed exactly once, here.
        unsafe { (self.entry.free)(self.state.as_ptr()) }
    }
}
