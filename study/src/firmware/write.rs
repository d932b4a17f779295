//! Generating a model's firmware into a directory: the model file's identity for the
//! header, the controller its provenance describes, and the set written as a whole.

use std::path::{Path, PathBuf};

use anfis::control::{Derivative, FilterInit};
use anfis::io::model::Model;
use anfis_codegen::{ControllerSpec, Generated, Options, Source};
use sha2::{Digest, Sha256};

use crate::error::{Error, Result};

/// The model file's name and SHA-256, for the generated header.
pub fn source_of(path: &Path) -> Result<Source> {
    let bytes = anfis::io::read_bytes(path)?;
    Ok(Source {
        file: path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        sha256: format!("{:x}", Sha256::digest(&bytes)),
    })
}

/// The per-tick controller the model's provenance describes (its data's filter N, sample
/// time and initial state), no feed-forward, clamped to the model's output range. The
/// one error when the settings are missing comes from [`Model::filter_settings`].
pub fn controller_spec(model: &Model, path: &Path) -> Result<ControllerSpec> {
    controller_spec_for(model, path, None)
}

/// [`controller_spec`] for the loop `axis` flies of a model shared by several loops (its
/// output range scaled as that loop's model is).
pub fn controller_spec_for(
    model: &Model,
    path: &Path,
    axis: Option<usize>,
) -> Result<ControllerSpec> {
    let f = model.filter_settings(path)?;
    let fis = axis_model(model, path, axis)?;
    Ok(ControllerSpec {
        n: f.n,
        sample_time: f.sample_time,
        derivative: derivative_form(f.derivative),
        feed_forward: 0.0,
        limits: fis.output().range,
        zero_init: model.loop_init(path)? == FilterInit::Zero,
        integral: model.provenance.as_ref().and_then(|p| p.integral).map(|i| {
            anfis_codegen::IntegralSpec {
                ki: i.ki,
                limit: i.limit,
            }
        }),
    })
}

/// The system a loop flies: the model itself, or, for a model whose tuning gave each
/// attitude loop its own gains, the model scaled for loop `axis` (0 φ, 1 θ, 2 ψ). A model
/// with per-axis gains needs an axis: no loop flies it unscaled.
pub fn axis_model(model: &Model, path: &Path, axis: Option<usize>) -> Result<anfis::fis::Fis> {
    let gains = model.provenance.as_ref().and_then(|p| p.axis_gains);
    match (gains, axis) {
        (None, _) => Ok(model.fis.clone()),
        (Some(_), None) => Err(anfis::Error::field(
            path,
            "provenance.axis_gains",
            "tuning gave each attitude loop its own gains; choose the loop (--axis phi, theta or psi)",
        )
        .into()),
        (Some(g), Some(k)) => {
            let mut fis = g
                .apply(&model.fis)
                .map_err(|e| e.within("provenance.axis_gains").in_file(path))?
                .into_iter()
                .nth(k)
                .ok_or_else(|| anfis::Error::flag("--axis", "must be phi, theta or psi"))?;
            fis.name = format!("{}_{}", model.fis.name, anfis::AXES[k + 1]);
            Ok(fis)
        }
    }
}

/// The generator's form of a discretization (the same equations).
pub fn derivative_form(d: Derivative) -> anfis_codegen::DerivativeForm {
    match d {
        Derivative::Tustin => anfis_codegen::DerivativeForm::Tustin,
        Derivative::Zoh => anfis_codegen::DerivativeForm::Zoh,
        Derivative::ForwardEuler => anfis_codegen::DerivativeForm::ForwardEuler,
        Derivative::BackwardEuler => anfis_codegen::DerivativeForm::BackwardEuler,
    }
}

/// Generates the set for `model` (read from `path`) and writes it into `out_dir` as a
/// whole; returns what was generated and the paths written.
pub fn generate_to(
    path: &Path,
    model: &Model,
    opts: &Options,
    out_dir: &Path,
) -> Result<(Generated, Vec<PathBuf>)> {
    generate_fis_to(path, &model.fis, opts, out_dir)
}

/// [`generate_to`] for a system derived from the model file at `path` (a loop's scaled
/// copy, [`axis_model`]).
pub fn generate_fis_to(
    path: &Path,
    fis: &anfis::fis::Fis,
    opts: &Options,
    out_dir: &Path,
) -> Result<(Generated, Vec<PathBuf>)> {
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(anfis::Error::file(out_dir, None, "is a file, not a directory").into());
    }
    let src = source_of(path)?;
    let generated = super::bridge::generate(fis, &src, opts).map_err(|source| Error::Codegen {
        path: path.to_path_buf(),
        source,
    })?;
    std::fs::create_dir_all(out_dir).map_err(|e| anfis::Error::io(out_dir, e))?;
    let files: Vec<(PathBuf, &[u8])> = generated
        .files
        .iter()
        .map(|(name, text)| (out_dir.join(name), text.as_bytes()))
        .collect();
    anfis::io::atomic::write_set(&files)?;
    let paths = files.into_iter().map(|(p, _)| p).collect();
    Ok((generated, paths))
}
