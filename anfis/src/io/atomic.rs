//! Safe output: a file is written to a temporary sibling and renamed over its
//! destination, so a failure never leaves it half-written.
//!
//! * A destination that is a symbolic link is written through: the link's target is
//!   replaced, the link stays.
//! * A destination that is not a regular file (a FIFO, `/dev/stdout`, `/dev/null`, a
//!   socket) is written through directly: it cannot be replaced, and replacing it would
//!   turn a device link into a regular file.
//! * A file set ([`write_set`]) is written to temporaries first and renamed in order, the
//!   last file last: a set whose last file is a manifest describing the others (as the
//!   sweep's `manifest.json` does, with each file's SHA-256) is whole exactly when the
//!   manifest matches, which its reader checks.
//! * Every temporary in flight is registered, so an interrupt handler can remove them
//!   ([`remove_temporaries`]).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{Error, Result};

/// Temporaries written and not yet renamed or removed.
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn register(p: &Path) {
    if let Ok(mut v) = IN_FLIGHT.lock() {
        v.push(p.to_path_buf());
    }
}

fn release(p: &Path) {
    if let Ok(mut v) = IN_FLIGHT.lock() {
        v.retain(|q| q != p);
    }
}

/// Registers a temporary directory (a build directory, say) for removal on interrupt.
pub fn register_temporary(p: &Path) {
    register(p);
}

/// Forgets a temporary registered with [`register_temporary`] (it was removed or kept).
pub fn release_temporary(p: &Path) {
    release(p);
}

/// Removes every registered temporary (files and directories). For an interrupt
/// handler: after it, the process should exit.
pub fn remove_temporaries() {
    let paths = match IN_FLIGHT.lock() {
        Ok(mut v) => std::mem::take(&mut *v),
        Err(_) => return,
    };
    for p in paths {
        if p.is_dir() {
            let _ = std::fs::remove_dir_all(&p);
        } else {
            let _ = std::fs::remove_file(&p);
        }
    }
}

/// Refuses, naming it, an output directory that exists and is not a directory — checked
/// before any work, so that a long run does not end on it.
pub fn check_output_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(Error::file(dir, None, "is a file, not a directory"));
    }
    Ok(())
}

/// Makes `dir` ready to receive an output set: [`check_output_dir`], then creates it (and
/// its parents) when it does not exist.
pub fn output_dir(dir: &Path) -> Result<()> {
    check_output_dir(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

/// An output directory built in a temporary sibling (`.NAME.tmp-PID-N`) and moved into
/// place only when the command succeeds: a command that fails, or is interrupted (the
/// sibling is registered as a temporary), leaves the directory as it found it. On
/// [`Staging::commit`] each entry of the stage replaces the entry of that name in the
/// directory (a directory entry as a whole); other entries there are kept.
#[derive(Debug)]
pub struct Staging {
    dir: PathBuf,
    stage: PathBuf,
    done: bool,
}

impl Staging {
    /// Checks `dir` ([`check_output_dir`]) and creates its stage.
    pub fn new(dir: &Path) -> Result<Staging> {
        check_output_dir(dir)?;
        let stage = temp_path(dir);
        std::fs::create_dir_all(&stage).map_err(|e| Error::io(&stage, e))?;
        register(&stage);
        Ok(Staging {
            dir: dir.to_path_buf(),
            stage,
            done: false,
        })
    }

    /// Where the command writes.
    pub fn path(&self) -> &Path {
        &self.stage
    }

    /// Moves every entry of the stage into the directory, then removes the stage.
    pub fn commit(mut self) -> Result<()> {
        output_dir(&self.dir)?;
        let entries = std::fs::read_dir(&self.stage).map_err(|e| Error::io(&self.stage, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| Error::io(&self.stage, e))?;
            let dest = self.dir.join(entry.file_name());
            match std::fs::symlink_metadata(&dest) {
                Ok(m) if m.is_dir() => std::fs::remove_dir_all(&dest),
                Ok(_) => std::fs::remove_file(&dest),
                Err(_) => Ok(()),
            }
            .map_err(|e| Error::io(&dest, e))?;
            std::fs::rename(entry.path(), &dest).map_err(|e| Error::io(&dest, e))?;
        }
        std::fs::remove_dir(&self.stage).map_err(|e| Error::io(&self.stage, e))?;
        release(&self.stage);
        self.done = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.stage);
            release(&self.stage);
        }
    }
}

/// Where a write goes.
enum Target {
    /// A regular file (or none yet) at this path: replace it by rename.
    Replace(PathBuf),
    /// Something that is not a regular file: open it and write into it.
    Through(PathBuf),
}

fn target(path: &Path) -> Result<Target> {
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(Error::file(
            path,
            None,
            "is a directory, expected a file path",
        )),
        // A device, FIFO or socket (also behind links, like /dev/stdout → /proc/self/fd/1
        // → a pipe): written into through the path itself.
        Ok(m) if !m.is_file() => Ok(Target::Through(path.to_path_buf())),
        Ok(_) if is_link => std::fs::canonicalize(path)
            .map(Target::Replace)
            .map_err(|e| Error::io(path, e)),
        Ok(_) => Ok(Target::Replace(path.to_path_buf())),
        // A dangling link: create the file it names.
        Err(_) if is_link => {
            let link = std::fs::read_link(path).map_err(|e| Error::io(path, e))?;
            Ok(Target::Replace(match path.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            }))
        }
        Err(_) => Ok(Target::Replace(path.to_path_buf())),
    }
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    // Unique per call, not only per process: threads (Python's codegen from a pool, the
    // pipeline's stages) writing beside the same file must not share a temporary.
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = format!(".{name}.tmp-{}-{n}", std::process::id());
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.join(tmp),
        _ => PathBuf::from(tmp),
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Streams into a temporary file with `fill`, then renames it over `path`. On any error
/// the temporary file is removed and `path` is untouched.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    match target(path)? {
        Target::Through(p) => {
            let result = (|| {
                let file = std::fs::OpenOptions::new().write(true).open(&p)?;
                let mut w = std::io::BufWriter::new(file);
                fill(&mut w)?;
                w.flush()
            })();
            result.map_err(|e| Error::io(path, e))
        }
        Target::Replace(p) => {
            let tmp = temp_path(&p);
            register(&tmp);
            let result = (|| {
                let file = std::fs::File::create(&tmp)?;
                let mut w = std::io::BufWriter::new(file);
                fill(&mut w)?;
                let file = w.into_inner().map_err(|e| e.into_error())?;
                file.sync_all()?;
                std::fs::rename(&tmp, &p)
            })();
            if result.is_err() {
                let _ = std::fs::remove_file(&tmp);
            }
            release(&tmp);
            result.map_err(|e| Error::io(path, e))
        }
    }
}

/// Writes several files: all to temporaries first, then renames them in the order given,
/// so no destination is touched unless every file was written completely, and the last
/// file is replaced last (see the module's note on manifests).
pub fn write_set(files: &[(PathBuf, &[u8])]) -> Result<()> {
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(files.len());
    let mut through: Vec<(&Path, PathBuf, &[u8])> = Vec::new();
    let fail = |staged: &[(PathBuf, PathBuf)], e: Error| {
        for (tmp, _) in staged {
            let _ = std::fs::remove_file(tmp);
            release(tmp);
        }
        Err(e)
    };
    for (path, bytes) in files {
        let dest = match target(path) {
            Ok(Target::Replace(p)) => p,
            Ok(Target::Through(p)) => {
                through.push((path, p, bytes));
                continue;
            }
            Err(e) => return fail(&staged, e),
        };
        let tmp = temp_path(&dest);
        register(&tmp);
        staged.push((tmp.clone(), dest));
        let written = std::fs::File::create(&tmp).and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        });
        if let Err(e) = written {
            return fail(&staged, Error::io(path, e));
        }
    }
    for (tmp, dest) in &staged {
        let renamed = std::fs::rename(tmp, dest);
        release(tmp);
        renamed.map_err(|e| Error::io(dest, e))?;
    }
    for (path, p, bytes) in through {
        std::fs::OpenOptions::new()
            .write(true)
            .open(&p)
            .and_then(|mut f| f.write_all(bytes))
            .map_err(|e| Error::io(path, e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("anfis-atomic-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[cfg(unix)]
    #[test]
    fn writes_through_links_and_keeps_them() {
        let d = dir("link");
        std::fs::write(d.join("real.txt"), "old").unwrap();
        std::os::unix::fs::symlink("real.txt", d.join("link.txt")).unwrap();
        write_atomic(&d.join("link.txt"), b"new").unwrap();
        assert!(std::fs::symlink_metadata(d.join("link.txt"))
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(d.join("real.txt")).unwrap(), "new");
        // A device is written into, not replaced.
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
    }

    #[test]
    fn a_failed_fill_leaves_the_file_and_no_temporary() {
        let d = dir("fail");
        let p = d.join("out.txt");
        std::fs::write(&p, "old").unwrap();
        let e = write_atomic_with(&p, |w| {
            w.write_all(b"partial")?;
            Err(std::io::Error::other("stop"))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        assert!(!IN_FLIGHT.lock().unwrap().contains(&temp_path(&p)));
    }
}
