//! `anfis codegen`.

use anfis::Error;
use anfis_codegen::{Lang, Options, Variant};
use anfis_firmware::autopilot::{write_autopilot, Autopilot};
use anfis_firmware::{
    axis_model, controller_with, default_name, generate_fis_to, variant_of, CodegenSummary,
    ControllerOverrides, TargetSummary,
};

use anfis_firmware::request::{parse_lut_size, parse_output_limits};

use crate::args::CodegenArgs;

fn flag(e: Error) -> Error {
    e.as_flag(crate::parse::flag_of)
}

fn overrides(a: &CodegenArgs) -> anyhow::Result<ControllerOverrides> {
    Ok(ControllerOverrides {
        n: a.filter_n,
        sample_time: a.sample_time,
        derivative: a.derivative,
        feed_forward: a.feed_forward,
        limits: a
            .output_limits
            .as_deref()
            .map(parse_output_limits)
            .transpose()
            .map_err(flag)?,
        filter_init: a.filter_init,
    })
}

fn variant(a: &CodegenArgs) -> anyhow::Result<Variant> {
    let size = a
        .lut_size
        .as_deref()
        .map(parse_lut_size)
        .transpose()
        .map_err(flag)?;
    Ok(variant_of(
        a.variant.as_deref().unwrap_or("eval"),
        &a.precision,
        size,
        a.lut_error,
    )?)
}

/// The checked request.
fn options(a: &CodegenArgs, m: &anfis::format::model::Model) -> anyhow::Result<Options> {
    let o = overrides(a)?;
    if !a.controller && o.any() {
        return Err(Error::flag(
            "--controller",
            "--filter-n, --sample-time, --derivative, --output-limits, --filter-init and --feed-forward configure the controller; add --controller",
        )
        .into());
    }
    let axis = a.axis;
    Ok(Options {
        lang: a.lang.unwrap_or(Lang::C),
        variant: variant(a)?,
        // An explicit --name must already be valid; the model's own name is made one.
        name: a
            .name
            .clone()
            .unwrap_or_else(|| default_name(m, &a.model, axis)),
        controller: if a.controller {
            Some(controller_with(m, &a.model, axis, &o)?)
        } else {
            None
        },
    })
}

fn target(
    a: &CodegenArgs,
    t: Autopilot,
    model: &anfis::format::model::Model,
) -> anyhow::Result<()> {
    if a.controller || a.precision == "q15" || a.axis.is_some() || a.name.is_some() {
        return Err(Error::flag(
            "--target",
            "the autopilot glue is made of f32 evaluators of all three attitude loops with its own filter; --controller, --precision q15, --axis and --name do not apply",
        )
        .into());
    }
    let variant = variant(a)?;
    let files = write_autopilot(
        t,
        &a.model,
        model,
        variant.clone(),
        &anfis_flight::quad::Plant::default(),
        &a.out_dir,
    )?;
    crate::out::report(
        a.json,
        &TargetSummary::of(t.name(), files, &variant),
        String::new,
    )
}

/// A table sized by default is capped ([`anfis_codegen::lut::DEFAULT_MAX_ENTRIES`]); with
/// many inputs the cap can leave it far from the default error target, which the header
/// states but a user running without `--json` would not see.
fn missed_target(g: &anfis_codegen::Generated) {
    if let (Some(t), Some(size)) = (g.error_target, &g.table_size) {
        if g.max_abs_error > t {
            let dims: Vec<String> = size.iter().map(usize::to_string).collect();
            crate::out::noteln!(
                "warning: the {} table's measured error {:.4e} is above its target {:.4e}; give --lut-size or --lut-error, or use --variant eval",
                dims.join("x"),
                g.max_abs_error,
                t
            );
        }
    }
}

pub fn run(a: CodegenArgs) -> anyhow::Result<()> {
    if a.loop_.is_some() {
        return rate(&a);
    }
    let model = super::read_model(&a.model)?;
    if let Some(t) = a.target {
        return target(&a, t, &model);
    }
    let opts = options(&a, &model)?;
    let fis = axis_model(&model, &a.model, a.axis)?;
    let (generated, paths) = generate_fis_to(&a.model, &fis, &opts, &a.out_dir)?;
    missed_target(&generated);
    if a.json {
        let mut s = CodegenSummary::new(&opts, &generated, paths);
        // Stack and instructions on the emulated M4F only for the float API.
        let profile = !matches!(opts.variant, Variant::LutQ15(_));
        let ranges: Vec<[f64; 2]> = fis.inputs.iter().map(|i| i.range).collect();
        s.cortex_m4f = s
            .c_file()
            .and_then(|c| anfis_native::toolchain::m4f_figures(c, &ranges, profile));
        crate::out::outln!("{}", serde_json::to_string_pretty(&s)?);
    }
    Ok(())
}

/// `codegen --target px4 --loop rate`: a tuned rate controller as a PX4 module.
fn rate(a: &CodegenArgs) -> anyhow::Result<()> {
    if a.target != Some(Autopilot::Px4) || a.controller || a.precision == "q15" {
        let why = "rate: a PX4 module (--target px4) of f32 evaluators; --controller and --precision q15 do not apply";
        return Err(Error::flag("--loop", why).into());
    }
    let variant = variant(a)?;
    let files =
        anfis_firmware::rate_module::write_rate_module(&a.model, variant.clone(), &a.out_dir)?;
    crate::out::report(
        a.json,
        &TargetSummary::of("px4", files, &variant),
        String::new,
    )
}
