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
    let bytes = std::fs::read(path).map_err(|e| anfis::Error::io(path, e))?;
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
    let f = model.filter_settings(path)?;
    Ok(ControllerSpec {
        n: f.n,
        sample_time: f.sample_time,
        derivative: derivative_form(f.derivative),
        feed_forward: 0.0,
        limits: model.fis.output.range,
        zero_init: model.loop_init(path)? == FilterInit::Zero,
    })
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
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(anfis::Error::file(out_dir, None, "is a file, not a directory").into());
    }
    let src = source_of(path)?;
    let generated =
        super::bridge::generate(&model.fis, &src, opts).map_err(|source| Error::Codegen {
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
