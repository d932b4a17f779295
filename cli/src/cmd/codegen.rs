//! `anfis codegen`.

use anfis::Error;
use anfis_codegen::{ControllerSpec, DerivativeForm, Lang, LutSizing, Options, Variant};
use anfis_study::firmware::{axis_model, controller_spec_for, derivative_form, generate_fis_to};

use crate::args::{CodegenArgs, FilterInitArg, LangArg, PrecisionArg, TargetArg, VariantArg};
use crate::parse;
use anfis_codegen::names::c_identifier;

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

/// The controller: the model's provenance (N, sample time, filter init of its data),
/// each setting overridable by a flag.
/// `--axis`: 0 φ, 1 θ, 2 ψ.
fn axis(a: &CodegenArgs) -> Option<usize> {
    a.axis.map(|x| x as usize)
}

fn controller(a: &CodegenArgs, m: &anfis::io::model::Model) -> anyhow::Result<ControllerSpec> {
    let from_model = match (a.filter_n, a.sample_time) {
        (Some(_), Some(_)) => None,
        _ => Some(
            controller_spec_for(m, &a.model, axis(a))
                .map_err(|e| anyhow::anyhow!("{e}; give --filter-n and --sample-time"))?,
        ),
    };
    let base = from_model.unwrap_or(ControllerSpec {
        n: 0.0,
        sample_time: 0.0,
        derivative: DerivativeForm::Tustin,
        integral: None,
        feed_forward: 0.0,
        limits: m.fis.output().range,
        zero_init: false,
    });
    let limits = match &a.output_limits {
        Some(t) => {
            let v = numbers("--output-limits", t, ',')?;
            if v.len() != 2 {
                return Err(Error::flag("--output-limits", "expected LO,HI").into());
            }
            [v[0], v[1]]
        }
        None => base.limits,
    };
    let derivative = match a.derivative {
        Some(d) => derivative_form(parse::derivative(d).ok_or_else(|| {
            Error::flag(
                "--derivative",
                "continuous cannot be sampled by a controller step",
            )
        })?),
        None => base.derivative,
    };
    Ok(ControllerSpec {
        integral: base.integral,
        n: a.filter_n.unwrap_or(base.n),
        sample_time: a.sample_time.unwrap_or(base.sample_time),
        derivative,
        feed_forward: a.feed_forward,
        limits,
        zero_init: match a.filter_init {
            Some(FilterInitArg::Zero) => true,
            Some(FilterInitArg::Error) => false,
            None => base.zero_init,
        },
    })
}

/// The checked request.
fn options(a: &CodegenArgs, m: &anfis::io::model::Model) -> anyhow::Result<Options> {
    let variant = match a.variant.unwrap_or(VariantArg::Eval) {
        VariantArg::Eval => {
            if a.lut_size.is_some() || a.lut_error.is_some() {
                return Err(Error::flag("--lut-size", "only applies to --variant lut").into());
            }
            Variant::Eval
        }
        VariantArg::Lut => {
            let sizing = match (&a.lut_size, a.lut_error) {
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
            };
            match a.precision {
                PrecisionArg::F32 => Variant::Lut(sizing),
                PrecisionArg::Q15 => Variant::LutQ15(sizing),
            }
        }
    };
    if a.precision == PrecisionArg::Q15 && variant == Variant::Eval {
        return Err(Error::flag(
            "--precision",
            "q15 is a lookup table (--variant lut): a fixed-point evaluation of exp/pow-based MFs would not be honest to its error bound",
        )
        .into());
    }
    let controller_flags = a.filter_n.is_some()
        || a.derivative.is_some()
        || a.sample_time.is_some()
        || a.output_limits.is_some()
        || a.filter_init.is_some()
        || a.feed_forward != 0.0;
    if !a.controller && controller_flags {
        return Err(Error::flag(
            "--controller",
            "--filter-n, --sample-time, --derivative, --output-limits, --filter-init and --feed-forward configure the controller; add --controller",
        )
        .into());
    }
    Ok(Options {
        lang: match a.lang {
            Some(LangArg::Rust) => Lang::Rust,
            Some(LangArg::C) | None => Lang::C,
        },
        variant,
        // An explicit --name must already be valid; the model's own name is made one.
        name: a.name.clone().unwrap_or_else(|| {
            c_identifier(
                &axis_model(m, &a.model, axis(a)).map_or_else(|_| m.fis.name.clone(), |f| f.name),
            )
        }),
        controller: if a.controller {
            Some(controller(a, m)?)
        } else {
            None
        },
    })
}

pub fn run(a: CodegenArgs) -> anyhow::Result<()> {
    if a.target.is_some()
        && (a.controller
            || a.precision == PrecisionArg::Q15
            || a.axis.is_some()
            || a.name.is_some())
    {
        return Err(Error::flag(
            "--target",
            "the autopilot glue is made of f32 evaluators of all three attitude loops with its own filter; --controller, --precision q15, --axis and --name do not apply",
        )
        .into());
    }
    let model = super::read_model(&a.model)?;
    let opts = options(&a, &model)?;
    if let Some(target) = a.target {
        use anfis_study::firmware::autopilot::{write_autopilot, Autopilot};
        let (autopilot, name) = match target {
            TargetArg::Ardupilot => (Autopilot::ArduPilot, "ardupilot"),
            TargetArg::Px4 => (Autopilot::Px4, "px4"),
        };
        let paths = write_autopilot(
            autopilot,
            &a.model,
            &model,
            opts.variant.clone(),
            &anfis::quad::Plant::default(),
            &a.out_dir,
        )?;
        if a.json {
            let v = serde_json::json!({
                "target": name,
                "files": paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
                "variant": match opts.variant { Variant::Eval => "eval", _ => "lut" },
            });
            crate::out::outln!("{}", serde_json::to_string_pretty(&v)?);
        }
        return Ok(());
    }
    let fis = axis_model(&model, &a.model, axis(&a))?;
    let (generated, paths) = generate_fis_to(&a.model, &fis, &opts, &a.out_dir)?;
    if a.json {
        let c_file = match opts.lang {
            Lang::C => paths
                .iter()
                .find(|p| p.extension().is_some_and(|e| e == "c")),
            Lang::Rust => None,
        };
        let m4 =
            c_file.and_then(|c| anfis_native::toolchain::cortex_m4f_size(c, &std::env::temp_dir()));
        // Stack and instructions on the emulated M4F, when QEMU is here (the float API).
        let profile = c_file
            .filter(|_| !matches!(opts.variant, Variant::LutQ15(_)))
            .filter(|_| anfis_native::cortex_m::available())
            .and_then(|c| m4f_profile(c, &fis));
        let v = serde_json::json!({
            "files": paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "lang": match opts.lang { Lang::C => "c", Lang::Rust => "rust" },
            "variant": match opts.variant { Variant::Eval => "eval", Variant::Lut(_) | Variant::LutQ15(_) => "lut" },
            "precision": match opts.variant { Variant::LutQ15(_) => "q15", _ => "f32" },
            "name": opts.name,
            "table_size": generated.table_size,
            "table_entries": generated.table_size.as_ref().map(|s| s.iter().product::<usize>()),
            "max_abs_error": generated.max_abs_error,
            "probe_points": generated.probe_points,
            "controller": opts.controller.is_some(),
            "cortex_m4f": m4.map(|s| serde_json::json!({
                "flash_bytes": s.flash(),
                "ram_bytes": s.ram(),
                "text": s.text,
                "data": s.data,
                "bss": s.bss,
                "stack_bytes": profile.as_ref().and_then(|r| r.stack_bytes),
                "instructions_per_eval": profile.as_ref().and_then(|r| r.instructions_per_eval),
                "instructions_counted_by": profile.as_ref().map(|_| anfis_native::cortex_m::INSTRUCTIONS_COUNTED_BY),
            })),
        });
        crate::out::outln!("{}", serde_json::to_string_pretty(&v)?);
    }
    Ok(())
}

/// The generated C run on QEMU's Cortex-M4F over a grid of the input ranges (9 points per
/// input for up to two inputs, 3 for up to four, else the midpoint and each range's ends);
/// `None` when the build or the run fails (the figures are then left out).
fn m4f_profile(c: &std::path::Path, fis: &anfis::fis::Fis) -> Option<anfis_native::cortex_m::Run> {
    let n = fis.n_inputs();
    let at = |i: usize, k: usize, per: usize| {
        let r = fis.inputs[i].range;
        (r[0] + (r[1] - r[0]) * k as f64 / (per - 1) as f64) as f32
    };
    let vectors: Vec<Vec<f32>> = if n <= 4 {
        let per: usize = if n <= 2 { 9 } else { 3 };
        (0..per.pow(n as u32))
            .map(|idx| {
                let mut rest = idx;
                (0..n)
                    .map(|i| {
                        let k = rest % per;
                        rest /= per;
                        at(i, k, per)
                    })
                    .collect()
            })
            .collect()
    } else {
        let mid: Vec<f32> = (0..n).map(|i| at(i, 1, 3)).collect();
        let mut v = vec![mid.clone()];
        for i in 0..n {
            for k in [0, 2] {
                let mut x = mid.clone();
                x[i] = at(i, k, 3);
                v.push(x);
            }
        }
        v
    };
    let scratch = std::env::temp_dir().join(format!("anfis-m4f-profile-{}", std::process::id()));
    let run = anfis_native::cortex_m::run_on(
        &anfis_native::cortex_m::M4F,
        c,
        &vectors,
        &scratch,
        &["-std=c99"],
    );
    let _ = std::fs::remove_dir_all(&scratch);
    run.ok()
}
