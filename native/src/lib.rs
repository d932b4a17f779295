//! # anfis-native
//!
//! Generated firmware flying in the loop: the C sources compiled into a shared library
//! with the C compiler the cc crate finds ([`compile`]), the Rust modules into a cdylib
//! with cargo, both behind the C ABI of `anfis-codegen`'s host shims
//! (`<set>_ffi_new/_ffi_step/_ffi_free`). The libraries are loaded ([`library`]) only in
//! a child process ([`host`]); the parent talks to it over pipes ([`proxy`]), so a crash
//! in generated code ends that run with a report instead of the whole verification.
//! [`NativeLoader`] is the `anfis_firmware::FirmwareLoader` this gives.
//!
//! The only `unsafe` code of the project is in [`library`]: loading a library and
//! calling its functions.

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

pub mod compile;
pub mod cortex_m;
pub mod error;
pub mod host;
pub mod library;
pub mod loader;
pub mod protocol;
pub mod proxy;
pub mod toolchain;

pub use error::NativeError;
pub use loader::NativeLoader;
