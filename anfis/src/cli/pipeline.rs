//! `anfis pipeline`: the main job on one config — sweep, train the altitude and attitude
//! models, generate C and Rust (eval and lut, with controllers), verify in closed loop
//! with the generated code flying, and write the report.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anfis::fis::{Fis, MfKind};
use anfis::sweep::{collect, write_outputs, Collected, SweepConfig};
use anfis::train::{Order, TrainOptions, TrainResult};
use anfis::Error;
use anfis_codegen::{Lang, LutSizing, Options, Variant};
use serde::Deserialize;

use super::args::PipelineArgs;
use super::codegen;
use super::report;
use super::train::{execute, TrainJob};
use super::verify::verify;

/// Training settings of the pipeline (both models).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrainSection {
    #[serde(default = "five")]
    mfs: usize,
    #[serde(default = "gbell")]
    mf_type: String,
    #[serde(default = "ten")]
    epochs: usize,
    #[serde(default = "step")]
    step_size: f64,
    /// Ridge λ of the least-squares pass (1e-6 reproduces MATLAB; larger values keep the
    /// consequents of rules the data barely reaches small, which firmware in f32 prefers).
    #[serde(default = "ridge")]
    ridge: f64,
}

fn five() -> usize {
    5
}
fn ten() -> usize {
    10
}
fn step() -> f64 {
    0.01
}
fn gbell() -> String {
    "gbellmf".into()
}
fn ridge() -> f64 {
    anfis::train::lse::MATLAB_RIDGE
}

/// Verification settings.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct VerifySection {
    /// Random initial conditions flown (as `anfis verify --random`).
    random: usize,
}

impl Default for VerifySection {
    fn default() -> Self {
        VerifySection { random: 100 }
    }
}

/// The pipeline file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PipelineConfig {
    /// Sweep configuration, relative to the pipeline file.
    sweep: PathBuf,
    train: TrainSection,
    #[serde(default)]
    verify: VerifySection,
}

/// Default lookup-table accuracy, as a fraction of the model's output span.
const LUT_ERROR_FRACTION: f64 = 0.005;

/// A finished stage and its wall time.
pub struct Stage {
    pub name: &'static str,
    pub seconds: f64,
}

/// A trained model with the system it started from.
pub struct Trained {
    pub name: &'static str,
    pub result: TrainResult,
    pub initial: Fis,
}

/// One generated source set.
pub struct GeneratedSet {
    pub name: String,
    pub lang: Lang,
    pub generated: anfis_codegen::Generated,
}

/// Everything the report needs.
pub struct Outcome {
    pub stages: Vec<Stage>,
    pub collected: Collected,
    pub trained: Vec<Trained>,
    pub generated: Vec<GeneratedSet>,
    pub verification: super::verify::Verification,
}

pub fn run(a: PipelineArgs) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(&a.config).map_err(|e| Error::io(&a.config, e))?;
    let cfg: PipelineConfig = serde_json::from_str(&text)
        .map_err(|e| Error::file(&a.config, Some(e.line()), e.to_string()))?;
    let base = a.config.parent().unwrap_or(Path::new("."));
    let kind = MfKind::parse(&cfg.train.mf_type).ok_or_else(|| {
        Error::field(
            &a.config,
            "train.mf_type",
            format!("unknown type `{}`", cfg.train.mf_type),
        )
    })?;
    let opts = TrainOptions {
        epochs: cfg.train.epochs,
        step_size: cfg.train.step_size,
        ridge: cfg.train.ridge,
        ..TrainOptions::default()
    };
    opts.check().map_err(|e| e.in_file(&a.config))?;
    let sweep_path = base.join(&cfg.sweep);
    let sweep = SweepConfig::load(&sweep_path)?;
    if a.out_dir.exists() && !a.out_dir.is_dir() {
        return Err(Error::file(&a.out_dir, None, "--out-dir is a file").into());
    }
    let mut stages = Vec::new();
    let log = |s: &Stage, detail: &str| {
        if !a.quiet {
            eprintln!("pipeline: {:<9} {:>7.2} s  {detail}", s.name, s.seconds);
        }
    };

    let t = Instant::now();
    let data_dir = a.out_dir.join("datasets");
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let collected = collect(&sweep, threads, &|| {})?;
    write_outputs(&data_dir, &sweep, &collected)?;
    stages.push(Stage {
        name: "collect",
        seconds: t.elapsed().as_secs_f64(),
    });
    log(
        stages.last().unwrap(),
        &format!(
            "{} flights kept of {}",
            collected.summary.kept, collected.summary.simulated
        ),
    );

    let models = a.out_dir.join("models");
    std::fs::create_dir_all(&models).map_err(|e| Error::io(&models, e))?;
    let mut trained = Vec::new();
    for (name, stage) in [("altitude", "train-z"), ("attitude", "train-att")] {
        let t = Instant::now();
        let data = data_dir.join(format!("{name}.csv"));
        let out = models.join(format!("{name}.json"));
        let job = TrainJob {
            data: &data,
            validation: None,
            init_model: None,
            mfs: vec![cfg.train.mfs; 2],
            kinds: vec![kind; 2],
            order: Order::First,
            opts: opts.clone(),
            name: name.to_string(),
            out: &out,
            quiet: true,
        };
        let (result, initial) = execute(&job)?;
        stages.push(Stage {
            name: stage,
            seconds: t.elapsed().as_secs_f64(),
        });
        log(
            stages.last().unwrap(),
            &format!(
                "{name}: best epoch {} train RMSE {:.6}",
                result.best_epoch, result.best_train_rmse
            ),
        );
        trained.push(Trained {
            name,
            result,
            initial,
        });
    }

    let t = Instant::now();
    let gen_dir = a.out_dir.join("generated");
    let mut generated = Vec::new();
    for tr in &trained {
        let path = models.join(format!("{}.json", tr.name));
        let model = anfis::io::read_model(&path)?;
        let controller = codegen::default_controller(&model).ok_or_else(|| {
            anyhow::anyhow!(
                "{}: no filter coefficient and sample time in the provenance",
                path.display()
            )
        })?;
        // Tables sized to 0.5 % of the output span: the smallest uniform grid meeting it.
        let span = model.fis.output.range[1] - model.fis.output.range[0];
        for (lang, dir) in [
            (Lang::C, gen_dir.join("c")),
            (Lang::Rust, gen_dir.join("rust/src")),
        ] {
            for (variant, suffix) in [
                (Variant::Eval, "eval"),
                (
                    Variant::Lut(LutSizing::MaxError(LUT_ERROR_FRACTION * span)),
                    "lut",
                ),
            ] {
                let opts = Options {
                    lang,
                    variant,
                    name: format!("{}_{suffix}", tr.name),
                    controller: Some(controller.clone()),
                };
                let (g, _) = codegen::generate_to(&path, &model, &opts, &dir)?;
                generated.push(GeneratedSet {
                    name: opts.name.clone(),
                    lang,
                    generated: g,
                });
            }
        }
    }
    write_rust_crate(&gen_dir.join("rust"), &generated)?;
    stages.push(Stage {
        name: "codegen",
        seconds: t.elapsed().as_secs_f64(),
    });
    log(
        stages.last().unwrap(),
        &format!("{} source sets in {}", generated.len(), gen_dir.display()),
    );

    let t = Instant::now();
    let build = a.out_dir.join(".build");
    let verification = verify(
        &models,
        &gen_dir,
        &sweep_path,
        cfg.verify.random,
        &build,
        a.quiet,
    )?;
    stages.push(Stage {
        name: "verify",
        seconds: t.elapsed().as_secs_f64(),
    });
    log(
        stages.last().unwrap(),
        &format!(
            "{} thesis cases, {} random flights",
            verification.cases.len(),
            cfg.verify.random
        ),
    );

    let failures = verification.failures.clone();
    let outcome = Outcome {
        stages,
        collected,
        trained,
        generated,
        verification,
    };
    report::write(&a.out_dir, &sweep, &outcome)?;
    if !a.quiet {
        eprintln!(
            "pipeline: report in {}",
            a.out_dir.join("report.md").display()
        );
    }
    if !failures.is_empty() {
        return Err(Error::Numeric(format!(
            "{} run(s) failed (recorded in the report): {}",
            failures.len(),
            failures.join("; ")
        ))
        .into());
    }
    Ok(())
}

/// Cargo.toml and lib.rs of the generated `no_std` crate.
fn write_rust_crate(dir: &Path, generated: &[GeneratedSet]) -> anyhow::Result<()> {
    let cargo = "# Generated by anfis pipeline: the default controllers as a no_std crate.\n[package]\nname = \"anfis-generated\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n[lib]\npath = \"src/lib.rs\"\n\n[profile.dev]\npanic = \"abort\"\n\n[profile.release]\npanic = \"abort\"\n\n# Not part of the anfis workspace.\n[workspace]\n";
    let mut lib = String::from("//! The default anfis controllers, generated by `anfis pipeline`: altitude and attitude,\n//! direct evaluation (`*_eval`) and lookup table (`*_lut`). No dependencies, no unsafe.\n#![no_std]\n\n");
    for g in generated {
        if g.lang == Lang::Rust {
            lib.push_str(&format!("pub mod {};\n", g.name));
        }
    }
    std::fs::create_dir_all(dir.join("src")).map_err(|e| Error::io(dir, e))?;
    anfis::io::atomic::write_set(&[
        (dir.join("Cargo.toml"), cargo.as_bytes()),
        (dir.join("src/lib.rs"), lib.as_bytes()),
    ])?;
    Ok(())
}
