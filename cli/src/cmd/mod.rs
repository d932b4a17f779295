//! One module per command.

pub mod codegen;
pub mod collect;
pub mod design;
pub mod eval;
pub mod export;
pub mod genfis;
pub mod host;
pub mod identify;
pub mod pipeline;
pub mod replay;
pub mod simulate;
pub mod train;
pub mod tune;
pub mod verify;

/// Reads a model (JSON or .fis) and shows on stderr what reading it noticed.
pub fn read_model(path: &std::path::Path) -> anfis::Result<anfis::format::model::Model> {
    let m = anfis::format::read_model(path)?;
    for w in &m.warnings {
        crate::out::noteln!("warning: {w}");
    }
    Ok(m)
}
