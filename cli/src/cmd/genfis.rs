//! `anfis genfis`: flags → a [`GenfisMethod`] → the initial system's job.

use anfis::cluster::{FcmOptions, SubclustOptions};
use anfis::fis::MfKind;
use anfis::job::genfis::{self, GenfisJob, GenfisMethod};
use anfis::train::PerInput;
use anfis::Error;

use crate::args::GenfisArgs;
use crate::parse::flag_of;

fn bounds(text: &str) -> anfis::Result<(Vec<f64>, Vec<f64>)> {
    let pairs = PerInput::parse("bounds", text, |p| {
        let (lo, hi) = p.split_once(':')?;
        Some((
            lo.trim().parse::<f64>().ok()?,
            hi.trim().parse::<f64>().ok()?,
        ))
    })?;
    let v = match pairs {
        PerInput::All(p) => vec![p],
        PerInput::Each(v) => v,
    };
    Ok(v.into_iter().unzip())
}

fn method(a: &GenfisArgs) -> anfis::Result<GenfisMethod> {
    let list = |field: &str, t: &str| -> anfis::Result<Vec<f64>> {
        Ok(
            match PerInput::parse(field, t, |s| s.parse::<f64>().ok())? {
                PerInput::All(v) => vec![v],
                PerInput::Each(v) => v,
            },
        )
    };
    Ok(match a.method.as_str() {
        "grid" => GenfisMethod::Grid {
            mfs: PerInput::parse("mfs", a.mfs.as_deref().unwrap_or("5"), |s| s.parse().ok())?,
            kinds: PerInput::parse(
                "mf_type",
                a.mf_type.as_deref().unwrap_or("gbellmf"),
                MfKind::parse,
            )?,
            order: a.order,
        },
        "subclust" => GenfisMethod::Subclust(SubclustOptions {
            radii: list("radii", &a.radii)?,
            bounds: a.bounds.as_deref().map(bounds).transpose()?,
            squash: a.squash,
            accept: a.accept,
            reject: a.reject,
        }),
        _ => GenfisMethod::Fcm(FcmOptions {
            clusters: a
                .clusters
                .ok_or_else(|| Error::at("clusters", "fcm needs --clusters K"))?,
            exponent: a.exponent,
            max_iterations: a.max_iterations,
            min_improvement: a.min_improvement,
            seed: a.seed,
        }),
    })
}

pub fn run(a: GenfisArgs) -> anyhow::Result<()> {
    let m = method(&a).map_err(|e| e.as_flag(flag_of))?;
    let name = a
        .name
        .clone()
        .unwrap_or_else(|| super::train::default_name(&a.out));
    let job = GenfisJob {
        data: &a.data,
        method: m,
        name,
        out: &a.out,
    };
    let (_, summary) = genfis::run(&job).map_err(|e| e.as_flag(flag_of))?;
    if a.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        crate::out::note(&anfis_study::report::text::genfis(&summary));
    }
    Ok(())
}
