// Single-precision exp, ln and pow for targets without libm (`core` has none).
// exp: x = k·ln2 + r with |r| ≤ ln2/2 (Cody–Waite split of ln2), e^r by a degree-7
// Taylor polynomial (truncation < 5e-9 relative), scaled by 2^k through the exponent bits.
// ln: x = m·2^e with m in [√½, √2), ln m = 2·atanh(s), s = (m − 1)/(m + 1), |s| < 0.172,
// series to s⁹ (truncation < 1e-9). Measured bounds (tests in anfis-codegen): relative
// error of exp ≤ 1e-6; error of ln ≤ 3e-7 + 2⁻²³·|ln x| (about one unit in the last place);
// relative error of x^y ≤ 1.5e-7·(1 + |y·ln x|), the f32 rounding of y·ln x amplified by exp.

fn rt_exp(x: f32) -> f32 {
    if x.is_nan() {
        return x;
    }
    if x > 88.72 {
        return f32::INFINITY;
    }
    if x < -103.97 {
        return 0.0;
    }
    let k = (x * core::f32::consts::LOG2_E + if x < 0.0 { -0.5 } else { 0.5 }) as i32;
    let kf = k as f32;
    let r = (x - kf * 0.693_145_75) - kf * 1.428_606_8e-6;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (0.166_666_67
                    + r * (0.041_666_668 + r * (0.008_333_334 + r * (0.001_388_889 + r * 0.000_198_412_7))))));
    // 2^k as two factors so that k down to −149 (subnormal results) stays exact.
    let (k1, k2) = if k < -120 { (k + 60, -60) } else if k > 120 { (k - 60, 60) } else { (k, 0) };
    let s1 = f32::from_bits(((k1 + 127) as u32) << 23);
    let s2 = f32::from_bits(((k2 + 127) as u32) << 23);
    p * s1 * s2
}

fn rt_ln(x: f32) -> f32 {
    if x.is_nan() || x < 0.0 {
        return f32::NAN;
    }
    if x == 0.0 {
        return f32::NEG_INFINITY;
    }
    if x == f32::INFINITY {
        return x;
    }
    let (mut bits, mut e) = (x.to_bits(), 0i32);
    if bits < 0x0080_0000 {
        // Subnormal: scale by 2^23 first.
        bits = (x * 8_388_608.0).to_bits();
        e = -23;
    }
    e += ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    if m > core::f32::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let series = 2.0 * s * (1.0 + s2 * (0.333_333_34 + s2 * (0.2 + s2 * (0.142_857_15 + s2 * 0.111_111_11))));
    // ln 2 split so that e·LN2_HI is exact for |e| < 256.
    let ef = e as f32;
    ef * 0.693_145_75 + (series + ef * 1.428_606_8e-6)
}

// x^y for x > 0.
fn rt_pow(x: f32, y: f32) -> f32 {
    rt_exp(y * rt_ln(x))
}
