//! Lookup tables: building the grid from the core's f64 evaluation, and choosing its size.

use crate::spec::{Reference, SystemSpec as Fis};
use crate::tables::{grid_point, LutTable};
use crate::{CodegenError, LutSizing};

/// Largest table this generator writes (entries).
pub const MAX_ENTRIES: usize = 1 << 20;

/// The default table's error target, as a fraction of each output's span: 1 %.
pub const DEFAULT_ERROR_FRACTION: f64 = 0.01;

/// The default table's memory cap, in entries per output table: 16,384 (64 KiB of f32,
/// 32 KiB of Q15) — a 128 × 128 table over two inputs.
pub const DEFAULT_MAX_ENTRIES: usize = 16_384;

/// Per output, the error the default table aims for: [`DEFAULT_ERROR_FRACTION`] of its
/// span (a zero-width output is met by any table).
pub fn default_targets(fis: &Fis) -> Vec<f64> {
    fis.outputs
        .iter()
        .map(|o| (DEFAULT_ERROR_FRACTION * (o.range[1] - o.range[0])).max(f64::MIN_POSITIVE))
        .collect()
}

/// The most entries per table a sizing allows; `None` for an explicit size.
pub fn cap_of(fis: &Fis, sizing: &LutSizing) -> Option<usize> {
    let n = fis.n_inputs() as u32;
    match sizing {
        LutSizing::Size(_) => None,
        LutSizing::MaxError(_) => Some(MAX_ENTRIES),
        LutSizing::Budget { max_per_input, .. } => {
            Some(max_per_input.saturating_pow(n).min(MAX_ENTRIES))
        }
        LutSizing::Default => {
            Some(per_input_cap(fis.n_inputs(), DEFAULT_MAX_ENTRIES).saturating_pow(n))
        }
    }
}

/// Points per input of the largest uniform table within `max_entries` (at least 2).
pub fn per_input_cap(n: usize, max_entries: usize) -> usize {
    let mut per = ((max_entries as f64).powf(1.0 / n as f64).floor() as usize).max(2);
    // Floating-point roots may land one above the exact integer root.
    while per > 2 && (per as f64).powi(n as i32) > max_entries as f64 {
        per -= 1;
    }
    per
}

/// The error a sizing aims for, in output units (the smallest over the outputs); `None`
/// for an explicit size.
pub fn target_of(fis: &Fis, sizing: &LutSizing) -> Option<f64> {
    match sizing {
        LutSizing::Size(_) => None,
        LutSizing::MaxError(e) | LutSizing::Budget { error: e, .. } => Some(*e),
        LutSizing::Default => default_targets(fis).into_iter().reduce(f64::min),
    }
}

/// Checks a requested size.
pub fn check_size(fis: &Fis, size: &[usize]) -> Result<Vec<usize>, CodegenError> {
    let opt = |m: String| CodegenError::Option {
        option: "lut_size".into(),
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

/// The smallest uniform size whose measured bound is at most `targets[j]` for every
/// output j; with `cap`, at most `cap` points per input (the cap itself when the targets
/// need more).
pub fn size_for_error(
    fis: &Fis,
    reference: Reference,
    lo: &[f32],
    hi: &[f32],
    targets: &[f64],
    cap: Option<usize>,
) -> Result<Vec<usize>, CodegenError> {
    if targets.iter().any(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(CodegenError::Option {
            option: "lut_error".into(),
            message: "must be a finite number > 0".into(),
        });
    }
    let n = fis.n_inputs();
    let max_per = per_input_cap(n, MAX_ENTRIES);
    let max_per = cap.map_or(max_per, |c| c.clamp(2, max_per.max(2)));
    let mut meets = |s: usize| -> Result<bool, CodegenError> {
        let t = build(fis, &mut *reference, &vec![s; n])?;
        let (per_output, _) = crate::measure::lut_error_of(&mut *reference, &t, lo, hi);
        Ok(per_output.iter().zip(targets).all(|(e, t)| e <= t))
    };
    // Double the cell count until the bound is met, then bisect.
    let (mut ok, mut bad) = (None, 2usize);
    let mut s = 2usize;
    while s <= max_per.max(2) {
        if meets(s)? {
            ok = Some(s);
            break;
        }
        bad = s;
        s = (s - 1) * 2 + 1;
    }
    // The doubling may step over the largest allowed size: try that one too.
    if ok.is_none() && bad < max_per && meets(max_per)? {
        ok = Some(max_per);
    }
    let Some(mut good) = ok else {
        if cap.is_some() {
            return Ok(vec![max_per.max(2); n]);
        }
        return Err(CodegenError::Unsupported(format!(
            "no table of at most {MAX_ENTRIES} entries reaches `lut_error` {}",
            targets.iter().copied().fold(f64::INFINITY, f64::min)
        )));
    };
    while good - bad > 1 {
        let mid = (good + bad) / 2;
        if meets(mid)? {
            good = mid;
        } else {
            bad = mid;
        }
    }
    Ok(vec![good; n])
}
