// Multilinear interpolation in a Q15 table, integer arithmetic only.
//
// Input i's Q15 value x_q in [-32768, 32767] stands for lo_i + (x_q + 32768) / 65535 * (hi_i - lo_i).
// With u = x_q + 32768 in [0, 65535] and s_i table points, node k sits at u = k * 65536 / (s_i - 1):
// the cell is (u * (s_i - 1)) >> 16 (at most s_i - 2, so no clamp is needed) and the fraction the
// low 16 bits, used as Q15 (>> 1) so that (b - a) * f fits in 32 bits: |b - a| <= 65535 and
// f <= 32767 give at most 2,147,385,345 < 2^31. Each lerp rounds half away from zero; the result
// is a convex combination of table values, saturated to i16 all the same. Entry order: the first
// input varies slowest. At most 4 inputs (16 corners of scratch on the stack).

pub(crate) struct Q15<'a> {
    size: &'a [u16],
    values: &'a [i16],
}

const Q15_MAX_INPUTS: usize = 4;

fn q15_lerp(a: i32, b: i32, f: i32) -> i32 {
    let t = (b - a) * f;
    let r = if t >= 0 {
        (t + 16384) >> 15
    } else {
        -((-t + 16384) >> 15)
    };
    a + r
}

fn rt_eval_q15(t: &Q15, inputs: &[i16]) -> i16 {
    let n = t.size.len();
    let mut cell = [0usize; Q15_MAX_INPUTS];
    let mut frac = [0i32; Q15_MAX_INPUTS];
    for i in 0..n {
        let u = (inputs[i] as i32 + 32768) as u32;
        let pos = u * (t.size[i] as u32 - 1);
        cell[i] = (pos >> 16) as usize;
        frac[i] = ((pos & 0xFFFF) >> 1) as i32;
    }
    // The 2^n corner values, corner bit (n - 1 - i) for input i; then one lerp per axis,
    // the last input first.
    let mut v = [0i32; 1 << Q15_MAX_INPUTS];
    for (corner, slot) in v.iter_mut().enumerate().take(1 << n) {
        let mut index = 0usize;
        for i in 0..n {
            let up = (corner >> (n - 1 - i)) & 1;
            index = index * t.size[i] as usize + cell[i] + up;
        }
        *slot = t.values[index] as i32;
    }
    let mut width = 1usize << n;
    for i in (0..n).rev() {
        width >>= 1;
        for j in 0..width {
            v[j] = q15_lerp(v[2 * j], v[2 * j + 1], frac[i]);
        }
    }
    v[0].clamp(-32768, 32767) as i16
}
