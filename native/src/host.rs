//! The child side: a process that loads one library of generated controllers and answers
//! [`crate::protocol`] requests on stdin/stdout, one set per loop (z, φ, θ, ψ).

use std::io::{Read, Write};
use std::path::Path;

use crate::error::NativeError;
use crate::library::{Controllers, Instance};
use crate::protocol::{read_f32s, write_f32s, RESET, STEP};

fn fresh(c: &Controllers) -> Result<[Instance<'_>; 4], NativeError> {
    Ok([
        c.instance(0)?,
        c.instance(1)?,
        c.instance(2)?,
        c.instance(3)?,
    ])
}

/// Serves requests for the sets `sets` (z, φ, θ, ψ) of the library at `lib` until the
/// input ends.
pub fn serve(
    lib: &Path,
    sets: &[String; 4],
    input: &mut dyn Read,
    output: &mut dyn Write,
) -> Result<(), NativeError> {
    let controllers = Controllers::load(lib, sets)?;
    let mut axes = fresh(&controllers)?;
    let io = |e: std::io::Error| NativeError::Protocol(format!("host pipe: {e}"));
    let mut op = [0u8; 1];
    loop {
        match input.read(&mut op) {
            Ok(0) => return Ok(()),
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(io(e)),
        }
        match op[0] {
            RESET => {
                axes = fresh(&controllers)?;
                output.write_all(&[0]).map_err(io)?;
            }
            STEP => {
                let v: [f32; 8] = read_f32s(input).map_err(io)?;
                let u: [f32; 4] = std::array::from_fn(|k| axes[k].step(v[k], v[4 + k]));
                write_f32s(output, &u).map_err(io)?;
            }
            other => {
                return Err(NativeError::Protocol(format!(
                    "host: unknown request {other}"
                )))
            }
        }
        output.flush().map_err(io)?;
    }
}
