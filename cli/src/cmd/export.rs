//! `anfis export`.

use crate::args::ExportArgs;

pub fn run(a: ExportArgs) -> anyhow::Result<()> {
    let m = super::read_model(&a.model)?;
    let text = anfis_firmware::export(&m, &a.model, a.axis, a.format)?;
    anfis::io::write_atomic(&a.out, text.as_bytes())?;
    Ok(())
}
