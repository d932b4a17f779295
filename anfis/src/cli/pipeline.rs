//! `anfis pipeline`: the main job on one config — sweep, train the altitude and attitude
//! models, and report. Code generation and closed-loop verification join this pipeline
//! when they land (issue tracker: the code generator and `anfis verify`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anfis::fis::MfKind;
use anfis::sweep::{collect, write_outputs, SweepConfig};
use anfis::train::{Order, TrainOptions, TrainResult};
use anfis::Error;
use serde::Deserialize;

use anfis_codegen::{Lang, LutSizing, Options, Variant};

use super::args::PipelineArgs;
use super::codegen;
use super::train::{execute, TrainJob};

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

fn ridge() -> f64 {
    anfis::train::lse::MATLAB_RIDGE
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

/// The pipeline file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PipelineConfig {
    /// Sweep configuration, relative to the pipeline file.
    sweep: PathBuf,
    train: TrainSection,
}

/// Default lookup-table accuracy, as a fraction of the model's output span.
const LUT_ERROR_FRACTION: f64 = 0.005;

struct Stage {
    name: &'static str,
    seconds: f64,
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
    let sweep = SweepConfig::load(&base.join(&cfg.sweep))?;
    if a.out_dir.exists() && !a.out_dir.is_dir() {
        return Err(Error::file(&a.out_dir, None, "--out-dir is a file").into());
    }
    let mut stages = Vec::new();
    let log = |s: &Stage, detail: &str| {
        if !a.quiet {
            eprintln!("pipeline: {:<8} {:>7.2} s  {detail}", s.name, s.seconds);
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
    let mut trained: Vec<(&str, TrainResult)> = Vec::new();
    for name in ["altitude", "attitude"] {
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
        let r = execute(&job)?;
        stages.push(Stage {
            name: if name == "altitude" {
                "train-z"
            } else {
                "train-att"
            },
            seconds: t.elapsed().as_secs_f64(),
        });
        log(
            stages.last().unwrap(),
            &format!(
                "{name}: best epoch {} train RMSE {:.6}",
                r.best_epoch, r.best_train_rmse
            ),
        );
        trained.push((name, r));
    }

    let t = Instant::now();
    let gen_dir = a.out_dir.join("generated");
    let mut generated = Vec::new();
    for (name, _) in &trained {
        let path = models.join(format!("{name}.json"));
        let model = anfis::io::read_model(&path)?;
        let controller = codegen::default_controller(&model).ok_or_else(|| {
            anyhow::anyhow!(
                "{}: no filter coefficient and sample time in the provenance",
                path.display()
            )
        })?;
        for (lang, dir) in [
            (Lang::C, gen_dir.join("c")),
            (Lang::Rust, gen_dir.join("rust/src")),
        ] {
            // Tables sized to 0.5 % of the output span: the smallest uniform grid that
            // meets it (bilinear interpolation of these models needs ~100 points per input).
            let span = model.fis.output.range[1] - model.fis.output.range[0];
            let lut = LutSizing::MaxError(LUT_ERROR_FRACTION * span);
            for (variant, suffix) in [(Variant::Eval, "eval"), (Variant::Lut(lut), "lut")] {
                let opts = Options {
                    lang,
                    variant,
                    name: format!("{name}_{suffix}"),
                    controller: Some(controller.clone()),
                };
                let (g, _) = codegen::generate_to(&path, &model, &opts, &dir)?;
                generated.push((opts.name.clone(), lang, g));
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

    let mut md = String::from("# anfis pipeline report\n\n");
    md.push_str("Stages run: collect, train, codegen. Closed-loop verification is not part of this build's pipeline yet.\n\n");
    md.push_str("| stage | seconds |\n|---|---|\n");
    for s in &stages {
        md.push_str(&format!("| {} | {:.2} |\n", s.name, s.seconds));
    }
    md.push_str(&format!(
        "\n## Datasets\n\n{} flights simulated, {} kept, {} rejected; altitude.csv {} rows, attitude.csv {} rows.\n\n## Models\n\n| model | epochs | best epoch | train RMSE |\n|---|---|---|---|\n",
        collected.summary.simulated, collected.summary.kept, collected.summary.rejected, collected.summary.altitude_rows, collected.summary.attitude_rows
    ));
    for (name, r) in &trained {
        md.push_str(&format!(
            "| {name} | {} | {} | {:.6} |\n",
            r.epochs.len(),
            r.best_epoch,
            r.best_train_rmse
        ));
    }
    md.push_str("\n## Generated code\n\n| name | language | table | max abs error vs core |\n|---|---|---|---|\n");
    for (name, lang, g) in &generated {
        let table = g
            .table_size
            .as_ref()
            .map(|s| {
                s.iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join("x")
            })
            .unwrap_or_else(|| "-".into());
        let lang = if *lang == Lang::C { "C" } else { "Rust" };
        md.push_str(&format!(
            "| {name} | {lang} | {table} | {:.3e} |\n",
            g.max_abs_error
        ));
    }
    let report = serde_json::json!({
        "stages": stages.iter().map(|s| serde_json::json!({"name": s.name, "seconds": s.seconds})).collect::<Vec<_>>(),
        "datasets": collected.summary,
        "generated": generated.iter().map(|(n, l, g)| serde_json::json!({"name": n, "lang": if *l == Lang::C { "c" } else { "rust" }, "table_size": g.table_size, "max_abs_error": g.max_abs_error})).collect::<Vec<_>>(),
        "models": trained.iter().map(|(n, r)| serde_json::json!({"name": n, "epochs": r.epochs, "best_epoch": r.best_epoch, "best_train_rmse": r.best_train_rmse})).collect::<Vec<_>>(),
    });
    let mut json = serde_json::to_vec_pretty(&report)?;
    json.push(b'\n');
    anfis::io::atomic::write_set(&[
        (a.out_dir.join("report.md"), md.as_bytes()),
        (a.out_dir.join("report.json"), &json),
    ])?;
    if !a.quiet {
        eprintln!(
            "pipeline: report in {}",
            a.out_dir.join("report.md").display()
        );
    }
    Ok(())
}

/// Cargo.toml and lib.rs of the generated `no_std` crate.
fn write_rust_crate(
    dir: &Path,
    generated: &[(String, Lang, anfis_codegen::Generated)],
) -> anyhow::Result<()> {
    let cargo = "# Generated by anfis pipeline: the default controllers as a no_std crate.\n[package]\nname = \"anfis-generated\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n[lib]\npath = \"src/lib.rs\"\n\n[profile.dev]\npanic = \"abort\"\n\n[profile.release]\npanic = \"abort\"\n\n# Not part of the anfis workspace.\n[workspace]\n";
    let mut lib = String::from("//! The default anfis controllers, generated by `anfis pipeline`: altitude and attitude,\n//! direct evaluation (`*_eval`) and lookup table (`*_lut`). No dependencies, no unsafe.\n#![no_std]\n\n");
    for (name, lang, _) in generated {
        if *lang == Lang::Rust {
            lib.push_str(&format!("pub mod {name};\n"));
        }
    }
    std::fs::create_dir_all(dir.join("src")).map_err(|e| Error::io(dir, e))?;
    anfis::io::atomic::write_set(&[
        (dir.join("Cargo.toml"), cargo.as_bytes()),
        (dir.join("src/lib.rs"), lib.as_bytes()),
    ])?;
    Ok(())
}
