//! `anfis codegen`.

use std::path::Path;

use anfis::Error;
use anfis_codegen::{ControllerSpec, Lang, LutSizing, Options, Source, Variant};
use sha2::{Digest, Sha256};

use super::args::{CodegenArgs, FilterInitArg, LangArg, VariantArg};

fn numbers(flag: &str, text: &str, sep: char) -> anfis::Result<Vec<f64>> {
    text.split(sep)
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Error::flag(flag, format!("`{s}` is not a finite number")))
        })
        .collect()
}

/// The controller a model's provenance describes (N, sample time, filter init from its
/// sweep), with no feed-forward and the model's output range as the clamp.
pub fn default_controller(m: &anfis::io::model::Model) -> Option<ControllerSpec> {
    let c = m.provenance.get("controller")?;
    Some(ControllerSpec {
        n: c.get("n")?.as_f64()?,
        sample_time: c.get("sample_time")?.as_f64()?,
        feed_forward: 0.0,
        limits: m.fis.output.range,
        zero_init: c.get("filter_init").and_then(|v| v.as_str()) == Some("zero"),
    })
}

/// The checked request, model and source description.
pub fn options(a: &CodegenArgs, m: &anfis::io::model::Model) -> anyhow::Result<Options> {
    let fis = &m.fis;
    let variant = match a.variant {
        VariantArg::Eval => {
            if a.lut_size.is_some() || a.lut_error.is_some() {
                return Err(Error::flag("--lut-size", "only applies to --variant lut").into());
            }
            Variant::Eval
        }
        VariantArg::Lut => Variant::Lut(match (&a.lut_size, a.lut_error) {
            (Some(s), _) => LutSizing::Size(
                s.split('x')
                    .map(|v| {
                        v.trim().parse::<usize>().map_err(|_| {
                            Error::flag("--lut-size", format!("`{s}` is not like 33x33"))
                        })
                    })
                    .collect::<anfis::Result<Vec<_>>>()?,
            ),
            (None, Some(e)) => LutSizing::MaxError(e),
            (None, None) => LutSizing::Default,
        }),
    };
    let prov = m.provenance.get("controller");
    let from_prov = |key: &str| prov.and_then(|c| c.get(key)).and_then(|v| v.as_f64());
    let controller = if a.controller {
        let n = a.filter_n.or_else(|| from_prov("n")).ok_or_else(|| {
            Error::flag(
                "--filter-n",
                "the model's provenance has no filter coefficient; give --filter-n",
            )
        })?;
        let sample_time = a
            .sample_time
            .or_else(|| from_prov("sample_time"))
            .ok_or_else(|| {
                Error::flag(
                    "--sample-time",
                    "the model's provenance has no sample time; give --sample-time",
                )
            })?;
        let limits = match &a.output_limits {
            Some(t) => {
                let v = numbers("--output-limits", t, ',')?;
                if v.len() != 2 {
                    return Err(Error::flag("--output-limits", "expected LO,HI").into());
                }
                [v[0], v[1]]
            }
            None => fis.output.range,
        };
        let zero_init = match a.filter_init {
            Some(FilterInitArg::Zero) => true,
            Some(FilterInitArg::Error) => false,
            None => {
                prov.and_then(|c| c.get("filter_init"))
                    .and_then(|v| v.as_str())
                    == Some("zero")
            }
        };
        Some(ControllerSpec {
            n,
            sample_time,
            feed_forward: a.feed_forward,
            limits,
            zero_init,
        })
    } else {
        None
    };
    Ok(Options {
        lang: match a.lang {
            LangArg::C => Lang::C,
            LangArg::Rust => Lang::Rust,
        },
        variant,
        // An explicit --name must already be valid; the model's own name is made one.
        name: a
            .name
            .clone()
            .unwrap_or_else(|| super::train::c_identifier(&fis.name)),
        controller,
    })
}

/// Generates the set for `model` (read from `path`) and writes it into `out_dir`
/// atomically; returns what was generated and the paths written.
pub fn generate_to(
    path: &Path,
    model: &anfis::io::model::Model,
    opts: &Options,
    out_dir: &Path,
) -> anyhow::Result<(anfis_codegen::Generated, Vec<std::path::PathBuf>)> {
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(Error::file(out_dir, None, "--out-dir is a file, not a directory").into());
    }
    let src = source(path)?;
    let generated = anfis::firmware::generate(&model.fis, &src, opts)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let files: Vec<(std::path::PathBuf, &[u8])> = generated
        .files
        .iter()
        .map(|(name, text)| (out_dir.join(name), text.as_bytes()))
        .collect();
    anfis::io::atomic::write_set(&files)?;
    let paths = files.into_iter().map(|(p, _)| p).collect();
    Ok((generated, paths))
}

fn source(path: &Path) -> anfis::Result<Source> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    Ok(Source {
        file: path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        sha256: format!("{:x}", Sha256::digest(&bytes)),
    })
}

pub fn run(a: CodegenArgs) -> anyhow::Result<()> {
    let model = anfis::io::read_model(&a.model)?;
    let opts = options(&a, &model)?;
    let (generated, paths) = generate_to(&a.model, &model, &opts, &a.out_dir)?;
    if a.json {
        let v = serde_json::json!({
            "files": paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "lang": match opts.lang { Lang::C => "c", Lang::Rust => "rust" },
            "variant": match opts.variant { Variant::Eval => "eval", Variant::Lut(_) => "lut" },
            "name": opts.name,
            "table_size": generated.table_size,
            "table_entries": generated.table_size.as_ref().map(|s| s.iter().product::<usize>()),
            "max_abs_error": generated.max_abs_error,
            "probe_points": generated.probe_points,
            "controller": opts.controller.is_some(),
            "cortex_m4f": if opts.lang == Lang::C { cortex_m4f_size(&paths) } else { serde_json::Value::Null },
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    }
    Ok(())
}

/// Flash and static RAM of the generated C on Cortex-M4F (`arm-none-eabi-gcc -mcpu=cortex-m4
/// -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os`, then `arm-none-eabi-size`); null when
/// the cross-compiler is not installed.
fn cortex_m4f_size(paths: &[std::path::PathBuf]) -> serde_json::Value {
    let Some(c) = paths
        .iter()
        .find(|p| p.extension().is_some_and(|e| e == "c"))
    else {
        return serde_json::Value::Null;
    };
    let obj = std::env::temp_dir().join(format!("anfis-m4-{}.o", std::process::id()));
    let built = std::process::Command::new("arm-none-eabi-gcc")
        .args([
            "-std=c99",
            "-mcpu=cortex-m4",
            "-mthumb",
            "-mfpu=fpv4-sp-d16",
            "-mfloat-abi=hard",
            "-Os",
            "-c",
        ])
        .arg(c)
        .arg("-o")
        .arg(&obj)
        .output();
    let size = match built {
        Ok(o) if o.status.success() => std::process::Command::new("arm-none-eabi-size")
            .arg(&obj)
            .output()
            .ok(),
        _ => None,
    };
    let _ = std::fs::remove_file(&obj);
    let Some(size) = size else {
        return serde_json::Value::Null;
    };
    let text = String::from_utf8_lossy(&size.stdout);
    let f: Vec<u64> = text
        .lines()
        .nth(1)
        .unwrap_or_default()
        .split_whitespace()
        .take(3)
        .filter_map(|v| v.parse().ok())
        .collect();
    if f.len() < 3 {
        return serde_json::Value::Null;
    }
    serde_json::json!({"flash_bytes": f[0] + f[1], "ram_bytes": f[1] + f[2], "text": f[0], "data": f[1], "bss": f[2]})
}
