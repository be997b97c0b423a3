//! One Python worker process: started with the bundled `opof_rs` package on its path,
//! spoken to in [`Frame`]s, killed when dropped.

use std::{
    io::{BufRead, BufReader, BufWriter, Write},
    path::PathBuf,
    process::{Child, ChildStdin, ChildStdout, Command, Stdio},
    sync::{mpsc, Arc, Mutex},
    time::Duration,
};

use opof_sdk::{Error, Result};

use crate::{
    package,
    wire::{Frame, Outgoing},
};

/// The interpreter the workers run: `OPOF_PYTHON` (the `python` of a virtual
/// environment, say), else `python3` on the `PATH`.
pub fn interpreter() -> PathBuf {
    std::env::var_os("OPOF_PYTHON")
        .filter(|v| !v.is_empty())
        .map_or_else(|| PathBuf::from("python3"), PathBuf::from)
}

/// What the isolated interpreter runs first. `-I` keeps the current folder from the
/// front of `sys.path` (where a `numpy.py` in a handed folder would shadow NumPy) and
/// ignores `PYTHON*` variables; this puts back what the user configured, explicitly:
/// the bundled package and `PYTHONPATH`'s folders (`argv[1]`) in front, the user's
/// site-packages outside a virtual environment, and the current folder last, so that
/// a domain module there still imports but shadows nothing installed.
const BOOTSTRAP: &str = "import os, runpy, site, sys
sys.path[:0] = [p for p in sys.argv[1].split(os.pathsep) if p]
if sys.prefix == sys.base_prefix and os.path.isdir(site.getusersitepackages()):
    site.addsitedir(site.getusersitepackages())
sys.path.append(os.getcwd())
del sys.argv[1:]
runpy.run_module('opof_rs._worker', run_name='__main__', alter_sys=True)
";

/// The environment variable that bounds, in seconds, each step of a domain's start in
/// a worker (import, creation, problem lists, `create_planner()`).
pub const START_TIMEOUT_VAR: &str = "OPOF_PYTHON_START_TIMEOUT";

/// How long each step of a worker's start may take: [`START_TIMEOUT_VAR`], else two
/// minutes.
pub fn start_timeout() -> Duration {
    std::env::var(START_TIMEOUT_VAR)
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0 && *s < 1e7)
        .map_or(Duration::from_secs(120), Duration::from_secs_f64)
}

/// A running worker.
/// Why [`PythonProcess::call_killed_after`] gave no reply.
pub enum Late {
    /// No reply within the limit: the process was killed.
    Stopped,
    /// The call failed before the limit.
    Failed(Error),
}

pub struct PythonProcess {
    child: Child,
    input: BufWriter<ChildStdin>,
    output: BufReader<ChildStdout>,
    /// What the process wrote to standard error.
    stderr: Arc<Mutex<Stderr>>,
    stderr_done: mpsc::Receiver<()>,
    alive: bool,
}

impl PythonProcess {
    /// Starts the worker module `opof_rs._worker` in an isolated interpreter
    /// ([`BOOTSTRAP`]).
    pub fn start() -> Result<Self> {
        let python = interpreter();
        let package = package::bundled()?;
        let mut path = std::ffi::OsString::from(package);
        if let Some(user) = std::env::var_os("PYTHONPATH").filter(|p| !p.is_empty()) {
            path.push(":");
            path.push(user);
        }
        let mut command = Command::new(&python);
        command
            .args(["-I", "-c", BOOTSTRAP])
            .arg(path)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        // Killed by the kernel when the host ends, so that a planner stuck in Python
        // never outlives the run.
        let mut child = opof_sdk::util::child::spawn_tied(command).map_err(|e| {
            Error::new(format!(
                "cannot start the Python interpreter {} ({e}): install python3 with NumPy, or set OPOF_PYTHON to your environment's python",
                python.display()
            ))
        })?;
        let (stderr, stderr_done) = pass_on_stderr(&mut child);
        Ok(PythonProcess {
            input: BufWriter::new(child.stdin.take().expect("piped")),
            output: BufReader::new(child.stdout.take().expect("piped")),
            child,
            stderr,
            stderr_done,
            alive: true,
        })
    }

    /// [`call`](Self::call), with the process killed if the reply has not come within
    /// `limit`: a worker that hangs fails in one line instead of holding the host. The
    /// line names the start-up's limit.
    pub fn call_within(&mut self, request: &dyn Outgoing, limit: Duration) -> Result<Frame> {
        self.call_killed_after(request, limit).map_err(|late| match late {
            Late::Stopped => Error::new(format!(
                "the Python worker did not answer within {} s and was stopped (set {START_TIMEOUT_VAR} to allow more)",
                limit.as_secs_f64()
            )),
            Late::Failed(e) => e,
        })
    }

    /// [`call`](Self::call), with the process killed if the reply has not come within
    /// `limit`, the error then [`Late::Stopped`].
    pub fn call_killed_after(
        &mut self,
        request: &dyn Outgoing,
        limit: Duration,
    ) -> std::result::Result<Frame, Late> {
        let pid = self.child.id() as libc::pid_t;
        let (cancel, cancelled) = mpsc::channel::<()>();
        let watchdog = std::thread::spawn(move || {
            let late = cancelled.recv_timeout(limit) == Err(mpsc::RecvTimeoutError::Timeout);
            if late {
                // SAFETY: kill touches no memory. `pid` is this process's child, which
                // is reaped only by `wait` in `death` or `drop`, after the reply it
                // waits for fails (once killed) or comes (and cancels this first).
                unsafe { libc::kill(pid, libc::SIGKILL) };
            }
            late
        });
        let reply = self.call(request);
        let _ = cancel.send(());
        let killed = watchdog.join().unwrap_or(false);
        match reply {
            Err(_) if killed => Err(Late::Stopped),
            reply => reply.map_err(Late::Failed),
        }
    }

    /// Passes what the process writes to standard error on to ours from now on, with
    /// what it held back so far. Until then it is held: a worker that fails to start
    /// is reported in one line, not with its traceback.
    pub fn pass_on_stderr(&self) {
        if let Ok(mut stderr) = self.stderr.lock() {
            stderr.passing = true;
            for line in stderr.held.drain(..) {
                let _ = writeln!(std::io::stderr(), "{line}");
            }
        }
    }

    /// Whether the process still answers: false once it died or broke the protocol.
    pub fn is_alive(&self) -> bool {
        self.alive
    }

    /// Sends a request and reads the reply. A reply that reports a Python error is an
    /// `Err` with that error and leaves the process usable; a process that died or
    /// sent garbage is an `Err` saying so, and [`is_alive`](Self::is_alive) turns false.
    pub fn call(&mut self, request: &dyn Outgoing) -> Result<Frame> {
        if !self.alive {
            return Err(Error::new("the Python worker process is gone"));
        }
        let reply = match request.write_to(&mut self.input) {
            Ok(()) => Frame::read(&mut self.output),
            Err(_) => Ok(None),
        };
        match reply {
            Ok(Some(frame)) => frame.check(),
            Ok(None) => {
                self.alive = false;
                Err(self.death())
            }
            Err(e) => {
                self.alive = false;
                let _ = self.child.kill();
                Err(e)
            }
        }
    }

    /// Why the process ended: its exit status and the last line it wrote to standard
    /// error (the Python traceback's, if it raised).
    fn death(&mut self) -> Error {
        let status = self.child.wait();
        let _ = self.stderr_done.recv_timeout(Duration::from_secs(2));
        let last = (self.stderr.lock())
            .map(|s| s.last.clone())
            .unwrap_or_default();
        let status = match status {
            Ok(s) => s.to_string(),
            Err(e) => format!("its status is unknown: {e}"),
        };
        if last.is_empty() {
            Error::new(format!("the Python worker process ended ({status})"))
        } else {
            Error::new(format!(
                "the Python worker process ended ({status}): {last}"
            ))
        }
    }
}

impl Drop for PythonProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A worker's standard error: its last line, and the lines held back until the worker
/// is ready ([`PythonProcess::pass_on_stderr`]).
#[derive(Default)]
struct Stderr {
    last: String,
    held: Vec<String>,
    passing: bool,
}

/// The most lines held back from a worker that is not ready yet.
const MAX_HELD_LINES: usize = 1000;

/// Reads the child's standard error line by line on a thread of its own.
fn pass_on_stderr(child: &mut Child) -> (Arc<Mutex<Stderr>>, mpsc::Receiver<()>) {
    let state = Arc::new(Mutex::new(Stderr::default()));
    let (done, finished) = mpsc::channel();
    if let Some(stderr) = child.stderr.take() {
        let state = Arc::clone(&state);
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(|l| l.ok()) {
                let Ok(mut s) = state.lock() else { break };
                if !line.trim().is_empty() {
                    s.last = line.trim().to_string();
                }
                if s.passing {
                    let _ = writeln!(std::io::stderr(), "{line}");
                } else if s.held.len() < MAX_HELD_LINES {
                    s.held.push(line);
                }
            }
            let _ = done.send(());
        });
    }
    (state, finished)
}
