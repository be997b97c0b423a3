//! Child processes that end with the process that started them.
//!
//! A planner process (an isolated worker, a Python interpreter) is of no use without
//! the process that sends it calls, and a planner stuck in a call never reads the pipe
//! that would tell it so. [`spawn_tied`] asks the kernel to kill the child (SIGKILL)
//! when its parent ends, however it ends. Linux ties that signal to the parent's
//! *thread* that forked the child, so every child is forked by one thread that lives
//! as long as the process: a child started from a short-lived thread (a pool's) would
//! otherwise die with that thread.

use std::{
    io,
    os::unix::process::CommandExt,
    process::{Child, Command},
    sync::{mpsc, Mutex, OnceLock},
};

/// A command to start, and where its child goes.
type Job = (Command, mpsc::Sender<io::Result<Child>>);

/// The thread that forks every tied child, started on first use.
fn spawner() -> io::Result<&'static Mutex<mpsc::Sender<Job>>> {
    static SPAWNER: OnceLock<Mutex<mpsc::Sender<Job>>> = OnceLock::new();
    if let Some(spawner) = SPAWNER.get() {
        return Ok(spawner);
    }
    let (send, jobs) = mpsc::channel::<Job>();
    std::thread::Builder::new()
        .name("opof-child-spawner".into())
        .spawn(move || {
            for (mut command, reply) in jobs {
                let _ = reply.send(spawn_here(&mut command));
            }
        })?;
    // Two first uses at once start two threads; the one stored serves, the other
    // ends when its sender is dropped.
    Ok(SPAWNER.get_or_init(|| Mutex::new(send)))
}

/// Forks `command` on this thread, with the parent-death signal set in the child.
fn spawn_here(command: &mut Command) -> io::Result<Child> {
    let parent = std::process::id() as libc::pid_t;
    // SAFETY: the closure runs in the forked child before exec and calls only
    // async-signal-safe functions (prctl, getppid, _exit); it touches no memory the
    // parent's other threads may have locked.
    unsafe {
        command.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(io::Error::last_os_error());
            }
            // The parent ended before the signal was set: end now.
            if libc::getppid() != parent {
                libc::_exit(3);
            }
            Ok(())
        });
    }
    command.spawn()
}

/// Starts `command` as a child that the kernel kills when this process ends (see the
/// module documentation).
pub fn spawn_tied(command: Command) -> io::Result<Child> {
    let (reply, child) = mpsc::channel();
    spawner()?
        .lock()
        .map_err(|_| io::Error::other("the child spawner's lock is poisoned"))?
        .send((command, reply))
        .map_err(|_| io::Error::other("the child spawner thread has ended"))?;
    child
        .recv()
        .map_err(|_| io::Error::other("the child spawner thread has ended"))?
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tied_child_outlives_the_thread_that_asked_for_it() {
        let child = std::thread::spawn(|| {
            let mut sleep = Command::new("sleep");
            sleep.arg("30");
            spawn_tied(sleep).unwrap()
        })
        .join()
        .unwrap();
        let mut child = child;
        // The asking thread has ended; the child still runs.
        std::thread::sleep(std::time::Duration::from_millis(200));
        assert!(child.try_wait().unwrap().is_none());
        child.kill().unwrap();
        child.wait().unwrap();
    }

    /// Set in the test binary started as a parent by the test below.
    const AS_PARENT: &str = "OPOF_CHILD_TEST_AS_PARENT";

    #[test]
    fn a_tied_child_ends_when_its_parent_is_killed() {
        if std::env::var_os(AS_PARENT).is_some() {
            // The parent: start a child, say its pid, and wait to be killed.
            let mut sleep = Command::new("sleep");
            sleep.arg("60");
            let mut child = spawn_tied(sleep).unwrap();
            println!("\ntied-pid={}", child.id());
            // Killed before the child ends.
            child.wait().unwrap();
            return;
        }
        let mut parent = Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "util::child::tests::a_tied_child_ends_when_its_parent_is_killed",
            ])
            .args(["--nocapture", "--test-threads=1"])
            .env(AS_PARENT, "1")
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let out = std::io::BufReader::new(parent.stdout.take().unwrap());
        let pid: i32 = std::io::BufRead::lines(out)
            .map_while(|l| l.ok())
            .find_map(|l| {
                l.split("tied-pid=")
                    .nth(1)
                    .map(|p| p.trim().parse().unwrap())
            })
            .expect("the parent started its child");
        parent.kill().unwrap();
        parent.wait().unwrap();
        // The child is killed with its parent (and reaped by init): within a few
        // seconds, no process has its pid (or one that is not a sleep of ours).
        let gone = (0..100).any(|_| {
            std::thread::sleep(std::time::Duration::from_millis(50));
            std::fs::read_to_string(format!("/proc/{pid}/cmdline"))
                .map_or(true, |cmdline| !cmdline.starts_with("sleep\0"))
        });
        assert!(gone, "the child {pid} outlived its parent");
    }

    #[test]
    fn a_command_that_cannot_start_is_an_error() {
        let err = spawn_tied(Command::new("/nonexistent/opof-child")).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::NotFound);
    }
}
