//! Lookup tables: building the grid from the core's f64 evaluation, and choosing its size.

use crate::spec::{Reference, SystemSpec as Fis};
use crate::tables::LutTable;
use crate::CodegenError;

/// Largest table this generator writes (entries).
pub const MAX_ENTRIES: usize = 1 << 20;

/// 33 points per input for one or two inputs; for more, as many as keep ≤ 65,536 entries
/// (at least 2 per input, so from 21 inputs on the default exceeds [`MAX_ENTRIES`] and
/// [`check_size`] refuses it: such a system needs the eval variant).
pub fn default_size(n: usize) -> Vec<usize> {
    let per = if n <= 2 {
        33
    } else {
        ((65_536f64).powf(1.0 / n as f64).floor() as usize).max(2)
    };
    vec![per; n]
}

/// Checks a requested size.
pub fn check_size(fis: &Fis, size: &[usize]) -> Result<Vec<usize>, CodegenError> {
    let opt = |m: String| CodegenError::Option {
        flag: "--lut-size".into(),
        message: m,
    };
    if size.len() != fis.n_inputs() {
        return Err(opt(format!(
            "gives {} sizes for {} inputs",
            size.len(),
            fis.n_inputs()
        )));
    }
    if size.iter().any(|&s| !(2..=u16::MAX as usize).contains(&s)) {
        return Err(opt("each size must be between 2 and 65535".into()));
    }
    let total = size
        .iter()
        .try_fold(1usize, |acc, &s| acc.checked_mul(s))
        .unwrap_or(usize::MAX);
    let m = fis.n_outputs().max(1);
    if total.saturating_mul(m) > MAX_ENTRIES {
        return Err(opt(if m == 1 {
            format!("{total} entries is more than {MAX_ENTRIES}")
        } else {
            format!("{total} entries for each of {m} outputs is more than {MAX_ENTRIES} in all")
        }));
    }
    Ok(size.to_vec())
}

/// Grid coordinate k of input i (exact at both ends).
pub fn grid_point(lo: f64, hi: f64, size: usize, k: usize) -> f64 {
    if k + 1 == size {
        hi
    } else {
        lo + (hi - lo) * k as f64 / (size - 1) as f64
    }
}

/// The tables: the core's f64 outputs at every grid point, stored as f32, one table per
/// output.
pub fn build(fis: &Fis, reference: Reference, size: &[usize]) -> Result<LutTable, CodegenError> {
    let n = fis.n_inputs();
    let m = fis.n_outputs();
    let total: usize = size.iter().product();
    let mut x = vec![0.0; n];
    let mut y = vec![0.0; m];
    let mut values = vec![0.0f32; total * m];
    for idx in 0..total {
        let mut rest = idx;
        for i in (0..n).rev() {
            let k = rest % size[i];
            rest /= size[i];
            let r = fis.inputs[i].range;
            x[i] = grid_point(r[0], r[1], size[i], k);
        }
        reference(&x, &mut y);
        for (j, &v) in y.iter().enumerate() {
            let v = v as f32;
            if !v.is_finite() {
                return Err(CodegenError::Unsupported(format!(
                    "output {} at {x:?} is not representable in single precision",
                    j + 1
                )));
            }
            values[j * total + idx] = v;
        }
    }
    Ok(LutTable {
        size: size.iter().map(|&s| s as u16).collect(),
        n_outputs: m,
        values,
    })
}

/// The smallest uniform size whose measured bound (the largest over the outputs) is
/// ≤ `target`; with `cap`, at most
/// `cap` points per input (the cap itself when the target needs more).
pub fn size_for_error(
    fis: &Fis,
    reference: Reference,
    lo: &[f32],
    hi: &[f32],
    target: f64,
    cap: Option<usize>,
) -> Result<Vec<usize>, CodegenError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(CodegenError::Option {
            flag: "--lut-error".into(),
            message: "must be a finite number > 0".into(),
        });
    }
    let n = fis.n_inputs();
    let max_per = (MAX_ENTRIES as f64).powf(1.0 / n as f64).floor() as usize;
    let max_per = cap.map_or(max_per, |c| c.clamp(2, max_per.max(2)));
    let mut err_at = |s: usize| -> Result<f64, CodegenError> {
        let t = build(fis, &mut *reference, &vec![s; n])?;
        let (per_output, _) = crate::measure::lut_error_of(&mut *reference, &t, lo, hi);
        Ok(per_output.into_iter().fold(0.0, f64::max))
    };
    // Double the cell count until the bound is met, then bisect.
    let (mut ok, mut bad) = (None, 2usize);
    let mut s = 2usize;
    while s <= max_per.max(2) {
        if err_at(s)? <= target {
            ok = Some(s);
            break;
        }
        bad = s;
        s = (s - 1) * 2 + 1;
    }
    // The doubling may step over the largest allowed size: try that one too.
    if ok.is_none() && bad < max_per && err_at(max_per)? <= target {
        ok = Some(max_per);
    }
    let Some(mut good) = ok else {
        if cap.is_some() {
            return Ok(vec![max_per.max(2); n]);
        }
        return Err(CodegenError::Unsupported(format!(
            "no table of at most {MAX_ENTRIES} entries reaches --lut-error {target}"
        )));
    };
    while good - bad > 1 {
        let mid = (good + bad) / 2;
        if err_at(mid)? <= target {
            good = mid;
        } else {
            bad = mid;
        }
    }
    Ok(vec![good; n])
}
