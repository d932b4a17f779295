//! `anfis identify bifilar`.

use anfis_flight::identify::{Bifilar, BifilarReport};
use anfis_flight::quad::PlantParams;

use crate::args::{IdentifyArgs, IdentifyWhat};

pub fn run(a: IdentifyArgs) -> anyhow::Result<()> {
    let IdentifyWhat::Bifilar(b) = a.what;
    let exp = match &b.timings {
        Some(p) => Bifilar::read(p)?,
        None => Bifilar::thesis(),
    };
    let report = BifilarReport::new(exp, &PlantParams::default());
    if b.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let text = anfis_study::report::text::bifilar(&report, b.timings.is_none());
        crate::out::write(&text)?;
    }
    Ok(())
}
