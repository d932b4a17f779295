//! Standard output and standard error as fallible writers. `println!` panics when stdout
//! is a closed pipe or a full disk (`anfis design --json | head -c1`, `> /dev/full`); here
//! a failed write is an error the command returns — a broken pipe then ends the program
//! quietly with success, as ripgrep does (the reader chose to stop), anything else is
//! reported with exit code 2. Messages to stderr never fail the command.

use std::io::Write;

/// Writes `text` to stdout and flushes it.
pub fn write(text: &str) -> anyhow::Result<()> {
    let mut lock = std::io::stdout().lock();
    lock.write_all(text.as_bytes())
        .and_then(|()| lock.flush())
        .map_err(|e| anyhow::Error::new(e).context("writing to standard output"))
}

/// Prints `value` as pretty JSON when `json`, else `text()`.
pub fn report<T: serde::Serialize>(
    json: bool,
    value: &T,
    text: impl FnOnce() -> String,
) -> anyhow::Result<()> {
    let out = if json {
        serde_json::to_string_pretty(value)? + "\n"
    } else {
        text()
    };
    write(&out)
}

/// Whether `err` is, at its root, a write into a pipe whose reader has gone.
pub fn is_broken_pipe(err: &anyhow::Error) -> bool {
    let broken = |e: &std::io::Error| e.kind() == std::io::ErrorKind::BrokenPipe;
    err.chain().any(|c| {
        c.downcast_ref::<std::io::Error>().is_some_and(broken)
            || matches!(c.downcast_ref::<anfis::Error>(), Some(anfis::Error::Io { error, .. }) if broken(error))
    })
}

/// Writes one line to stderr, ignoring failure (there is nowhere left to report it).
pub fn note(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// `println!` that returns the write error from the enclosing function.
macro_rules! outln {
    () => {
        $crate::out::write("\n")?
    };
    ($($t:tt)*) => {
        $crate::out::write(&format!("{}\n", format_args!($($t)*)))?
    };
}

/// `eprintln!` that never panics.
macro_rules! noteln {
    ($($t:tt)*) => {
        $crate::out::note(&format!($($t)*))
    };
}

pub(crate) use {noteln, outln};
