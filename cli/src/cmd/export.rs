//! `anfis export`.

use anfis::io::{fis_text, model};

use crate::args::{ExportArgs, FormatArg};

pub fn run(a: ExportArgs) -> anyhow::Result<()> {
    let m = anfis::io::read_model(&a.model)?;
    let text = match a.format {
        FormatArg::Fis => fis_text::to_text(&m.fis),
        FormatArg::Json => model::to_json(&m.fis, m.provenance.as_ref()),
    };
    anfis::io::write_atomic(&a.out, text.as_bytes())?;
    Ok(())
}
