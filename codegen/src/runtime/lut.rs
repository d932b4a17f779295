// Multilinear interpolation in a table over the input ranges. Entry order: the first
// input varies slowest (row-major; for two inputs, rows are input 1, columns input 2).
// Inputs are clamped to their ranges; a NaN input is replaced by the range midpoint.

pub(crate) struct Lut<'a> {
    lo: &'a [f32],
    hi: &'a [f32],
    size: &'a [u16],
    values: &'a [f32],
}

// Interpolates every output's table (`values` holds them one after another) into `out`;
// `cell` and `frac` are scratch of the input count.
fn rt_eval_lut(t: &Lut, inputs: &[f32], cell: &mut [usize], frac: &mut [f32], out: &mut [f32]) {
    let n = cell.len();
    for i in 0..n {
        let (lo, hi) = (t.lo[i], t.hi[i]);
        let v = inputs[i];
        let v = if v.is_nan() {
            0.5 * (lo + hi)
        } else if v < lo {
            lo
        } else if v > hi {
            hi
        } else {
            v
        };
        let cells = (t.size[i] - 1) as usize;
        let pos = if hi > lo { (v - lo) / (hi - lo) * cells as f32 } else { 0.0 };
        let mut k = pos as usize;
        if k >= cells {
            k = cells - 1;
        }
        cell[i] = k;
        frac[i] = pos - k as f32;
    }
    let entries = t.values.len() / out.len();
    for o in 0..out.len() {
        let table = &t.values[o * entries..(o + 1) * entries];
        let mut acc = 0.0f32;
        for corner in 0..(1usize << n) {
            let mut w = 1.0f32;
            let mut index = 0usize;
            for i in 0..n {
                let up = (corner >> (n - 1 - i)) & 1;
                w *= if up == 1 { frac[i] } else { 1.0 - frac[i] };
                index = index * t.size[i] as usize + cell[i] + up;
            }
            acc += w * table[index];
        }
        out[o] = acc;
    }
}
