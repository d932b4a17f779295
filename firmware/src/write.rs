//! Generating a model's firmware into a directory: the model file's identity for the
//! header, the controller its provenance describes, and the set written as a whole.

use std::path::{Path, PathBuf};

use anfis::format::model::Model;
use anfis::Axis;
use anfis_codegen::{ControllerSpec, Generated, Options, Source};
use anfis_flight::control::{Derivative, FilterInit};

use crate::error::{Error, Result};

/// The model file's name and SHA-256, for the generated header.
pub fn source_of(path: &Path) -> Result<Source> {
    let bytes = anfis::io::read_bytes(path)?;
    Ok(Source {
        file: path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        sha256: anfis::io::sha256_hex(&bytes),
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
    axis: Option<Axis>,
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
/// attitude loop its own gains, the model scaled for the attitude loop `axis`. A model
/// with per-axis gains needs an axis (no loop flies it unscaled); a model without them
/// refuses one (every loop flies it as it is, so naming a loop would be ignored).
pub fn axis_model(model: &Model, path: &Path, axis: Option<Axis>) -> Result<anfis::fis::Fis> {
    let gains = model.provenance.as_ref().and_then(|p| p.axis_gains);
    match (gains, axis.map(|a| (a, a.attitude_index()))) {
        (None, None) => Ok(model.fis.clone()),
        (None, Some((a, _))) => Err(anfis::Error::at(
            "axis",
            format!(
                "{} has no per-axis gains (every attitude loop flies it as it is); {a} would change nothing",
                path.display()
            ),
        )
        .into()),
        (Some(_), None) => Err(anfis::Error::at(
            "axis",
            format!(
                "{}: tuning gave each attitude loop its own gains (provenance.axis_gains); choose the loop: phi, theta or psi",
                path.display()
            ),
        )
        .into()),
        (Some(_), Some((_, None))) => Err(anfis::Error::at(
            "axis",
            "must be an attitude loop: phi, theta or psi",
        )
        .into()),
        (Some(g), Some((a, Some(k)))) => {
            let mut fis = g
                .apply(&model.fis)
                .map_err(|e| e.within("provenance.axis_gains").in_file(path))?
                .into_iter()
                .nth(k)
                .expect("three attitude loops");
            fis.name = format!("{}_{a}", model.fis.name);
            Ok(fis)
        }
    }
}

/// `model` (read from `path`) as `format`'s text, as the loop `axis` flies it when given:
/// that loop's system stands alone (its gains applied, so none remain recorded); without
/// an axis, JSON keeps the shared model with its per-axis gains, losslessly.
pub fn export(
    model: &Model,
    path: &Path,
    axis: Option<Axis>,
    format: anfis::format::Format,
) -> Result<String> {
    let fis = match (format, axis) {
        (anfis::format::Format::Json, None) => model.fis.clone(),
        _ => axis_model(model, path, axis)?,
    };
    let mut prov = model.provenance.clone();
    if axis.is_some() {
        if let Some(p) = prov.as_mut() {
            p.axis_gains = None;
        }
    }
    Ok(format
        .write(&fis, prov.as_ref())
        .map_err(|e| e.in_file(path))?)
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
    anfis::io::check_output_dir(out_dir)?;
    let src = source_of(path)?;
    generate_with_source(path, &src, fis, opts, out_dir)
}

/// [`generate_fis_to`] for a system whose model file is described by `src` (it may never
/// have been written: the Python package's systems in memory); `path` names it in errors.
pub fn generate_with_source(
    path: &Path,
    src: &Source,
    fis: &anfis::fis::Fis,
    opts: &Options,
    out_dir: &Path,
) -> Result<(Generated, Vec<PathBuf>)> {
    anfis::io::check_output_dir(out_dir)?;
    let generated =
        super::bridge::generate(fis, src, opts).map_err(|why| Error::codegen(path, why))?;
    anfis::io::output_dir(out_dir)?;
    let files: Vec<(PathBuf, &[u8])> = generated
        .files
        .iter()
        .map(|(name, text)| (out_dir.join(name), text.as_bytes()))
        .collect();
    anfis::io::atomic::write_set(&files)?;
    let paths = files.into_iter().map(|(p, _)| p).collect();
    Ok((generated, paths))
}
