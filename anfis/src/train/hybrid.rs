//! The epoch loop of MATLAB's `anfis`.
//!
//! Hybrid epoch k (MATLAB's `anfisOneEpoch1` and main loop):
//! 1. forward pass with the current premises; consequents by ridge least squares
//!    (λ = 1e-6 ≙ MATLAB's RLS from 1e6·I), restarted every epoch;
//! 2. training RMSE = √(Σe²/N) with the new consequents and old premises, and the
//!    validation RMSE of the same system;
//! 3. the system is remembered when its RMSE is strictly below the best so far (the
//!    earliest epoch wins ties), separately for training and validation;
//! 4. stop if the best training RMSE ≤ the error goal;
//! 5. premises move p ← p − η·g/‖g‖₂, g = ∂(Σe²)/∂p over all rows (skipped when ‖g‖ = 0;
//!    a one-rule system's premise gradient is exactly 0 and taken as such);
//! 6. η is recorded as this epoch's step size, then updated: ×decrease when the last
//!    five errors zig-zag (down, up, down, up) and ≥ 4 epochs passed since the last
//!    decrease; otherwise ×increase when they fell four times in a row and ≥ 4 epochs
//!    passed since the last increase (MATLAB's `anfisUpdateStepSize`; the counters start
//!    at epoch 0, so the first change can come after epoch 5).
//!
//! Pure back-propagation (MATLAB's method 0) skips the least squares and moves the
//! premises and consequents together along the normalized gradient.

use super::forward::{forward, forward_buffers, layout, set_consequents, solve_consequents};
use super::gradient::{error_and_gradient, rmse};
use super::options::{EpochRecord, Method, Select, TrainOptions, TrainResult, MAX_UNKNOWNS};
use super::Dataset;
use crate::error::{Error, Result};
use crate::fis::Fis;

fn zigzag(e: &[f64], i: usize, last: usize) -> bool {
    i >= 4
        && i - last >= 4
        && e[i] < e[i - 1]
        && e[i - 1] > e[i - 2]
        && e[i - 2] < e[i - 3]
        && e[i - 3] > e[i - 4]
}

fn falling(e: &[f64], i: usize, last: usize) -> bool {
    i >= 4
        && i - last >= 4
        && e[i] < e[i - 1]
        && e[i - 1] < e[i - 2]
        && e[i - 2] < e[i - 3]
        && e[i - 3] < e[i - 4]
}

/// Trains `init` on `data`, optionally tracking `validation`. `progress` is called after
/// each epoch with its record.
pub fn train(
    init: Fis,
    data: &Dataset,
    validation: Option<&Dataset>,
    opts: &TrainOptions,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<TrainResult> {
    opts.check()?;
    if data.n_inputs != init.n_inputs() {
        return Err(Error::at(
            "data",
            format!(
                "has {} input columns, the model has {} inputs",
                data.n_inputs,
                init.n_inputs()
            ),
        ));
    }
    if let Some(v) = validation {
        if v.n_inputs != init.n_inputs() {
            return Err(Error::at(
                "validation",
                format!(
                    "has {} input columns, the model has {} inputs",
                    v.n_inputs,
                    init.n_inputs()
                ),
            ));
        }
    }
    let select = match (opts.select, validation.is_some()) {
        (Select::Validation, false) => {
            return Err(Error::at(
                "select",
                "validation selection needs `validation` data",
            ))
        }
        (Select::Auto, true) => Select::Validation,
        (Select::Auto, false) => Select::Train,
        (s, _) => s,
    };
    let lay = layout(&init)?;
    // The least-squares pass keeps up to 16 P × P partial Gram matrices in flight,
    // P = rules × consequent width: cap P so that stays within memory (2,000 → 32 MB each).
    let unknowns = lay.ante.len() * if lay.linear { lay.n + 1 } else { 1 };
    if unknowns > MAX_UNKNOWNS {
        return Err(Error::at(
            "mfs",
            format!("{} rules give {unknowns} least-squares unknowns; at most {MAX_UNKNOWNS} are trained", lay.ante.len()),
        ));
    }
    let min_width = init
        .inputs
        .iter()
        .map(|i| (i.range[1] - i.range[0]).abs())
        .fold(f64::INFINITY, f64::min)
        .max(1e-300)
        * 1e-9;
    let mut fis = init;
    let mut fw = forward_buffers(&lay, data);
    let mut ss = opts.step_size;
    let (mut last_dec, mut last_inc) = (0usize, 0usize);
    let mut errors = Vec::with_capacity(opts.epochs);
    let mut records = Vec::with_capacity(opts.epochs);
    let mut best_train: Option<(f64, usize, Fis, Option<f64>)> = None;
    let mut best_val: Option<(f64, usize, Fis, f64)> = None;
    for i in 0..opts.epochs {
        forward(&fis, &lay, data, &mut fw);
        if opts.method == Method::Hybrid {
            solve_consequents(&mut fis, &lay, data, &fw, opts.ridge)?;
        }
        let (trn, mut grad, cgrad) =
            error_and_gradient(&fis, &lay, data, &fw, opts.method == Method::Backprop);
        if lay.ante.len() == 1 {
            // One rule's normalized strength is 1 wherever it fires: the output does not
            // depend on the premise, whose gradient is then roundoff — which the
            // normalized step would turn into a full step of η in a random direction.
            grad.iter_mut()
                .for_each(|g| g.iter_mut().for_each(|v| *v = 0.0));
        }
        if !trn.is_finite() {
            return Err(Error::Numeric(format!(
                "training RMSE became non-finite at epoch {}",
                i + 1
            )));
        }
        let val = validation.map(|v| rmse(&fis, v));
        errors.push(trn);
        if best_train.as_ref().is_none_or(|b| trn < b.0) {
            best_train = Some((trn, i + 1, fis.clone(), val));
        }
        if let Some(v) = val {
            if best_val.as_ref().is_none_or(|b| v < b.0) {
                best_val = Some((v, i + 1, fis.clone(), trn));
            }
        }
        let rec = EpochRecord {
            epoch: i + 1,
            train_rmse: trn,
            validation_rmse: val,
            step_size: ss,
        };
        records.push(rec);
        progress(&rec);
        if best_train.as_ref().is_some_and(|b| b.0 <= opts.error_goal) {
            break;
        }
        // Premise (and, for back-propagation, consequent) step along −g/‖g‖.
        let len = (grad
            .iter()
            .flat_map(|g| g.iter())
            .map(|v| v * v)
            .sum::<f64>()
            + cgrad.iter().map(|v| v * v).sum::<f64>())
        .sqrt();
        if len > 0.0 && len.is_finite() {
            let mut m = 0;
            for inp in &mut fis.inputs {
                for f in &mut inp.mfs {
                    for k in 0..f.mf.kind.n_params() {
                        f.mf.p[k] -= ss * grad[m][k] / len;
                    }
                    f.mf.repair(min_width);
                    m += 1;
                }
            }
            if opts.method == Method::Backprop {
                let width = if lay.linear { lay.n + 1 } else { 1 };
                let mut theta = vec![0.0; lay.cons.len() * width];
                for (r, &o) in lay.cons.iter().enumerate() {
                    let cur = fis.output().mfs[o].consequent.params();
                    for k in 0..width {
                        theta[r * width + k] = cur[k] - ss * cgrad[r * width + k] / len;
                    }
                }
                set_consequents(&mut fis, &lay, &theta);
            }
        }
        if zigzag(&errors, i, last_dec) && opts.decrease_rate != 1.0 {
            ss *= opts.decrease_rate;
            last_dec = i;
        } else if falling(&errors, i, last_inc) && opts.increase_rate != 1.0 {
            ss *= opts.increase_rate;
            last_inc = i;
        }
    }
    let (fis, best_epoch, best_train_rmse, best_validation_rmse) = match select {
        Select::Validation => {
            let (v, e, f, t) =
                best_val.expect("validation data gives a validation error each epoch");
            (f, e, t, Some(v))
        }
        _ => {
            let (t, e, f, v) = best_train.expect("at least one epoch ran");
            (f, e, t, v)
        }
    };
    fis.validate()?;
    Ok(TrainResult {
        fis,
        epochs: records,
        best_epoch,
        best_train_rmse,
        best_validation_rmse,
        selected_by: select,
    })
}
