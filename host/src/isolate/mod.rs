//! Crash-isolated planners (`--isolate`): each worker's planner runs in a child
//! process of `opof-host` (the same executable, in worker mode), and the engine talks
//! to it through an [`IsolatedPlanner`], an ordinary [`Planner`]. A planner that
//! segfaults, aborts, exits, runs out of memory or outlives `--call-timeout` costs
//! that one call: it fails with the reason, and the worker process starts again
//! before the next call.

pub mod protocol;
pub mod worker;

use std::{
    io::{BufReader, BufWriter},
    path::PathBuf,
    process::{Child, ChildStdin, Command, ExitStatus, Stdio},
    sync::mpsc::{channel, Receiver, RecvTimeoutError},
    time::Duration,
};

use opof_sdk::{Error, Outcome, Parameters, Planner, Problem, Result};

use protocol::{read_frame, write_frame, Request, Response};

/// The hidden subcommand a worker process runs.
pub const WORKER_COMMAND: &str = "planner-process";

/// How long a worker process may take to load its plugin and create its planner.
const START_TIMEOUT: Duration = Duration::from_secs(300);

/// How isolated planners are started.
#[derive(Clone, Debug)]
pub struct Isolation {
    /// The `opof-host` executable.
    pub exe: PathBuf,
    /// The domain's plugin library.
    pub library: PathBuf,
    /// The domain's spec.
    pub spec: String,
    /// The longest a call may take; `None` waits for ever.
    pub call_timeout: Option<Duration>,
}

impl Isolation {
    /// Isolation for the domain `spec` of `library`, run by this executable.
    pub fn new(library: PathBuf, spec: String, call_timeout: Option<Duration>) -> Result<Self> {
        let exe = std::env::current_exe().map_err(|e| {
            Error::new(format!(
                "--isolate needs the opof-host executable's path: {e}"
            ))
        })?;
        Ok(Isolation {
            exe,
            library,
            spec,
            call_timeout,
        })
    }

    /// A planner in a new worker process.
    pub fn planner(&self) -> Result<Box<dyn Planner>> {
        let mut planner = IsolatedPlanner {
            isolation: self.clone(),
            process: None,
        };
        // Start now, so that a plugin that cannot start is an error before training.
        planner.process()?;
        Ok(Box::new(planner))
    }
}

impl crate::engine::PlannerSource for Isolation {
    fn planner(&self, _: &dyn opof_sdk::Domain) -> Result<Box<dyn Planner>> {
        Isolation::planner(self)
    }
}

/// A running worker process: its stdin and a channel fed from its stdout.
struct Process {
    child: Child,
    requests: BufWriter<ChildStdin>,
    responses: Receiver<std::io::Result<Response>>,
}

impl Process {
    fn start(isolation: &Isolation) -> Result<Process> {
        let mut command = Command::new(&isolation.exe);
        command
            .arg(WORKER_COMMAND)
            .arg("--library")
            .arg(&isolation.library)
            .arg("--domain")
            .arg(&isolation.spec)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit());
        // Killed by the kernel when this process ends, even in a call that never
        // returns: a worker has no use without the process that sends it calls.
        let mut child = opof_sdk::util::child::spawn_tied(command).map_err(|e| {
            Error::new(format!(
                "cannot start a worker process ({}): {e}",
                isolation.exe.display()
            ))
        })?;
        let stdin = child.stdin.take().expect("piped");
        let mut stdout = BufReader::new(child.stdout.take().expect("piped"));
        let (send, responses) = channel();
        std::thread::Builder::new()
            .name("opof-isolated-reader".into())
            .spawn(move || loop {
                match read_frame::<Response>(&mut stdout) {
                    Ok(Some(response)) => {
                        if send.send(Ok(response)).is_err() {
                            return;
                        }
                    }
                    Ok(None) => return,
                    Err(e) => {
                        let _ = send.send(Err(e));
                        return;
                    }
                }
            })
            .map_err(|e| Error::new(format!("cannot start a reader thread: {e}")))?;
        let mut process = Process {
            child,
            requests: BufWriter::new(stdin),
            responses,
        };
        match process.responses.recv_timeout(START_TIMEOUT) {
            Ok(Ok(Response::Ready)) => Ok(process),
            Ok(Ok(Response::Failed(message))) => {
                process.stop();
                Err(Error::new(message))
            }
            Ok(Ok(Response::Planned(_))) | Ok(Err(_)) => {
                process.stop();
                Err(Error::new(
                    "a worker process answered out of turn: is opof-host a different version from its worker?",
                ))
            }
            Err(_) => {
                let status = process.stop();
                Err(Error::new(format!(
                    "a worker process for {} did not start: {}",
                    isolation.spec,
                    describe(status)
                )))
            }
        }
    }

    /// Kills the process (if it still runs) and reaps it.
    fn stop(&mut self) -> Option<ExitStatus> {
        if let Ok(Some(status)) = self.child.try_wait() {
            return Some(status);
        }
        let _ = self.child.kill();
        self.child.wait().ok()
    }

    /// Waits a little for a process whose pipe closed to report how it ended.
    fn ended(&mut self) -> Option<ExitStatus> {
        for _ in 0..100 {
            if let Ok(Some(status)) = self.child.try_wait() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        self.stop()
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        self.stop();
    }
}

/// How a worker process ended, in words.
fn describe(status: Option<ExitStatus>) -> String {
    use std::os::unix::process::ExitStatusExt;
    let Some(status) = status else {
        return "it could not be waited for".into();
    };
    if let Some(signal) = status.signal() {
        let name = match signal {
            libc::SIGSEGV => "SIGSEGV, a segmentation fault",
            libc::SIGABRT => "SIGABRT, an abort",
            libc::SIGBUS => "SIGBUS, a bus error",
            libc::SIGFPE => "SIGFPE, an arithmetic fault",
            libc::SIGILL => "SIGILL, an illegal instruction",
            libc::SIGKILL => "SIGKILL, perhaps out of memory",
            _ => "a signal",
        };
        return format!("it was killed by signal {signal} ({name})");
    }
    match status.code() {
        Some(code) => format!("it exited with status {code}"),
        None => "it ended".into(),
    }
}

/// A planner in a worker process, restarted after every crash or timeout.
pub struct IsolatedPlanner {
    isolation: Isolation,
    process: Option<Process>,
}

impl IsolatedPlanner {
    fn process(&mut self) -> Result<&mut Process> {
        if self.process.is_none() {
            self.process = Some(Process::start(&self.isolation)?);
        }
        Ok(self.process.as_mut().expect("started"))
    }

    /// Ends the current process after a failed call; the next call starts another.
    fn lost(&mut self, what: String) -> Error {
        let status = self.process.as_mut().and_then(Process::ended);
        self.process = None;
        Error::new(format!(
            "{what}: {}; the worker process is restarted",
            describe(status)
        ))
    }
}

impl Planner for IsolatedPlanner {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        let timeout = self.isolation.call_timeout;
        let process = self.process()?;
        let request = Request::Plan {
            problem: problem.clone(),
            parameters: parameters.clone(),
            seed,
        };
        if write_frame(&mut process.requests, &request).is_err() {
            return Err(self.lost("the planner's worker process is gone".into()));
        }
        let response = match timeout {
            Some(limit) => process.responses.recv_timeout(limit),
            None => process
                .responses
                .recv()
                .map_err(|_| RecvTimeoutError::Disconnected),
        };
        match response {
            Ok(Ok(Response::Planned(outcome))) => outcome.map_err(Error::new),
            Ok(Ok(_)) => Err(self.lost("the planner's worker process answered out of turn".into())),
            Ok(Err(e)) => Err(self.lost(format!(
                "the planner's worker process sent a broken frame ({e})"
            ))),
            Err(RecvTimeoutError::Disconnected) => {
                Err(self.lost("the planner's worker process died during the call".into()))
            }
            Err(RecvTimeoutError::Timeout) => {
                // Dropping the process kills it.
                self.process = None;
                let limit = timeout.map_or(0.0, |t| t.as_secs_f64());
                Err(Error::new(format!(
                    "the planner took longer than the call timeout of {limit} s: its worker process was killed and is restarted"
                )))
            }
        }
    }
}
