//! `anfis export`.

use anfis::io::{fis_text, model};
use anfis_study::firmware::axis_model;

use crate::args::{ExportArgs, FormatArg};

pub fn run(a: ExportArgs) -> anyhow::Result<()> {
    let m = super::read_model(&a.model)?;
    let axis = a.axis.map(|x| x as usize);
    let text = match (a.format, axis) {
        // Lossless: the shared model with its per-axis gains, as read.
        (FormatArg::Json, None) => model::to_json(&m.fis, m.provenance.as_ref()),
        // One loop's system stands alone: its gains are applied, so none remain recorded.
        (FormatArg::Json, Some(_)) => {
            let fis = axis_model(&m, &a.model, axis)?;
            let mut prov = m.provenance.clone();
            if let Some(p) = prov.as_mut() {
                p.axis_gains = None;
            }
            model::to_json(&fis, prov.as_ref())
        }
        (FormatArg::Fis, _) => {
            fis_text::to_text(&axis_model(&m, &a.model, axis)?).map_err(|e| e.in_file(&a.model))?
        }
        (FormatArg::Fll, _) => anfis::io::fll::to_text(&axis_model(&m, &a.model, axis)?)
            .map_err(|e| e.in_file(&a.model))?,
    };
    anfis::io::write_atomic(&a.out, text.as_bytes())?;
    Ok(())
}
