//! The parent side: generated controllers running in a child process, driven over pipes.
//! A crash of the child (a fault in generated code) is an error of the tick it happened
//! in, naming the signal or exit status; the verification goes on with the other runs.

use std::io::{BufReader, BufWriter, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use anfis_firmware::{AxisSteps, FirmwareError};

use crate::protocol::{read_f32s, write_f32s, RESET, STEP};

/// A hosted controller set.
pub struct Hosted {
    child: Child,
    to: BufWriter<ChildStdin>,
    from: BufReader<ChildStdout>,
    what: String,
}

impl Hosted {
    /// Starts `cmd` (a host process speaking [`crate::protocol`]); `what` names it in errors.
    pub fn spawn(mut cmd: Command, what: String) -> Result<Hosted, FirmwareError> {
        let mut child = cmd
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| FirmwareError::Load(format!("{what}: starting the host process: {e}")))?;
        let piped = || FirmwareError::Load(format!("{what}: the host process has no pipes"));
        let to = BufWriter::new(child.stdin.take().ok_or_else(piped)?);
        let from = BufReader::new(child.stdout.take().ok_or_else(piped)?);
        let mut h = Hosted {
            child,
            to,
            from,
            what,
        };
        // The first reset proves the library loaded.
        h.reset()?;
        Ok(h)
    }

    /// Why the child is gone: its exit status or signal, and what it printed.
    fn died(&mut self, io: std::io::Error) -> FirmwareError {
        let status = match self.child.wait() {
            Ok(s) => describe(s),
            Err(_) => "status unknown".into(),
        };
        let mut err = String::new();
        if let Some(mut e) = self.child.stderr.take() {
            let _ = std::io::Read::read_to_string(&mut e, &mut err);
        }
        let err = err.trim();
        let err = if err.is_empty() {
            String::new()
        } else {
            format!(": {}", err.lines().take(3).collect::<Vec<_>>().join(" / "))
        };
        FirmwareError::Host(format!(
            "{}: the generated code's host process {status} ({io}){err}",
            self.what
        ))
    }

    fn exchange(&mut self, request: &[u8]) -> std::io::Result<()> {
        self.to.write_all(request)?;
        self.to.flush()
    }
}

#[cfg(unix)]
fn describe(s: std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (s.code(), s.signal()) {
        (_, Some(sig)) => format!("was killed by signal {sig}{}", signal_name(sig)),
        (Some(c), _) => format!("exited with status {c}"),
        _ => "ended".into(),
    }
}

#[cfg(unix)]
fn signal_name(sig: i32) -> &'static str {
    match sig {
        4 => " (SIGILL)",
        6 => " (SIGABRT)",
        7 => " (SIGBUS)",
        8 => " (SIGFPE)",
        9 => " (SIGKILL)",
        11 => " (SIGSEGV)",
        _ => "",
    }
}

#[cfg(not(unix))]
fn describe(s: std::process::ExitStatus) -> String {
    format!("ended with {s}")
}

impl AxisSteps for Hosted {
    fn reset(&mut self) -> Result<(), FirmwareError> {
        let r = self
            .exchange(&[RESET])
            .and_then(|_| std::io::Read::read_exact(&mut self.from, &mut [0u8; 1]));
        r.map_err(|e| self.died(e))
    }

    fn step(
        &mut self,
        setpoint: [f32; 4],
        measurement: [f32; 4],
    ) -> Result<[f32; 4], FirmwareError> {
        let mut req = vec![STEP];
        let mut v = [0.0f32; 8];
        v[..4].copy_from_slice(&setpoint);
        v[4..].copy_from_slice(&measurement);
        let r = write_f32s(&mut req, &v)
            .and_then(|_| self.exchange(&req))
            .and_then(|_| read_f32s::<4>(&mut self.from));
        r.map_err(|e| self.died(e))
    }
}

impl Drop for Hosted {
    fn drop(&mut self) {
        let _ = self.to.flush();
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
