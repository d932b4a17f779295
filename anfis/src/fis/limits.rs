//! What a system may hold, stated once and checked by [`crate::fis::Fis::validate`] on
//! every system a reader builds. The readers themselves bound what they allocate by the
//! input: a file is read whole only up to [`crate::io::MAX_FILE_BYTES`], and a count it
//! states (`.fis` `NumInputs`, `NumMFs`, `NumRules`) is checked against the sections or
//! lines it holds before anything is sized by it; so a system too large to validate costs
//! at most its file's size.

/// MATLAB's default number of sample points of a Mamdani output (`evalfisOptions`).
pub const DEFAULT_SAMPLE_POINTS: usize = 101;
/// Most sample points of a Mamdani output.
pub const MAX_SAMPLE_POINTS: usize = 100_000;
/// Most inputs a system may have (a grid partition of 32 inputs already has 2³² rules).
pub const MAX_INPUTS: usize = 32;
/// Most outputs a system may have.
pub const MAX_OUTPUTS: usize = 32;
/// Most MFs of one input or of one output.
pub const MAX_MFS: usize = 1024;
/// Most rules of a system.
pub const MAX_RULES: usize = 1 << 20;
