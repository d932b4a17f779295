//! One module per command.

pub mod codegen;
pub mod collect;
pub mod design;
pub mod eval;
pub mod export;
pub mod host;
pub mod identify;
pub mod pipeline;
pub mod simulate;
pub mod train;
pub mod tune;
pub mod verify;
