//! The pipe protocol between a verification and the process hosting generated code.
//! Little-endian, one request and one reply per control tick:
//!
//! * `R` — reset every axis; reply: one byte `0`.
//! * `S` + 8 × f32 (setpoints z, φ, θ, ψ, then measurements) — one tick; reply: 4 × f32,
//!   the controllers' U for (z, φ, θ, ψ).
//!
//! End of input ends the host.

use std::io::{Read, Write};

/// Reset request.
pub const RESET: u8 = b'R';
/// Step request.
pub const STEP: u8 = b'S';

/// Writes four f32.
pub fn write_f32s(w: &mut dyn Write, v: &[f32]) -> std::io::Result<()> {
    let mut buf = Vec::with_capacity(4 * v.len());
    for x in v {
        buf.extend_from_slice(&x.to_le_bytes());
    }
    w.write_all(&buf)
}

/// Reads `N` f32.
pub fn read_f32s<const N: usize>(r: &mut dyn Read) -> std::io::Result<[f32; N]> {
    let mut out = [0.0f32; N];
    let mut b = [0u8; 4];
    for x in out.iter_mut() {
        r.read_exact(&mut b)?;
        *x = f32::from_le_bytes(b);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32s_round_trip_bit_for_bit() {
        let v = [
            0.1f32,
            -0.0,
            f32::NAN,
            f32::MIN_POSITIVE / 2.0,
            f32::INFINITY,
        ];
        let mut buf = Vec::new();
        write_f32s(&mut buf, &v).unwrap();
        assert_eq!(buf.len(), 20);
        let back: [f32; 5] = read_f32s(&mut buf.as_slice()).unwrap();
        assert_eq!(back.map(f32::to_bits), v.map(f32::to_bits));
        assert!(read_f32s::<6>(&mut buf.as_slice()).is_err());
    }
}
