//! A broker and its workers for the brokered tests: a `nats-server` of the test's own
//! (JetStream under a temporary folder, on a free port) and `opof-host worker`
//! processes with their logs.

use std::{
    io::{BufRead, BufReader},
    path::{Path, PathBuf},
    process::{Child, Command, Stdio},
    time::{Duration, Instant},
};

use super::command;

/// A nats-server of the test's own, with JetStream storing under a temporary folder.
pub struct Nats {
    child: Child,
    dir: tempfile::TempDir,
    port: u16,
    extra: Vec<String>,
}

/// Debian's nats-server, or the one on the PATH.
fn nats_server() -> PathBuf {
    let debian = PathBuf::from("/usr/sbin/nats-server");
    if debian.is_file() {
        return debian;
    }
    PathBuf::from("nats-server")
}

impl Nats {
    /// Starts a server on a free port, with `extra` arguments (authentication).
    pub fn start(extra: &[&str]) -> Nats {
        let dir = tempfile::tempdir().unwrap();
        let extra: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
        let child = Self::spawn(dir.path(), "-1", &extra);
        let deadline = Instant::now() + Duration::from_secs(20);
        let port = loop {
            let ports = std::fs::read_dir(dir.path())
                .unwrap()
                .filter_map(|e| e.ok().map(|e| e.path()))
                .find(|p| p.extension().is_some_and(|x| x == "ports"));
            if let Some(text) = ports.and_then(|p| std::fs::read_to_string(p).ok()) {
                if let Ok(parsed) = serde_json::from_str::<serde_json::Value>(&text) {
                    let url = parsed["nats"][0].as_str().unwrap().to_string();
                    break url.rsplit(':').next().unwrap().parse().unwrap();
                }
            }
            assert!(Instant::now() < deadline, "nats-server did not start");
            std::thread::sleep(Duration::from_millis(20));
        };
        Nats {
            child,
            dir,
            port,
            extra,
        }
    }

    fn spawn(dir: &Path, port: &str, extra: &[String]) -> Child {
        Command::new(nats_server())
            // The passwords the documented configuration reads.
            .env("OPOF_HOST_PASSWORD", "host-secret")
            .env("OPOF_WORKER_PASSWORD", "worker-secret")
            .args(["-a", "127.0.0.1", "-p", port, "-js", "-sd"])
            .arg(dir.join("store"))
            .arg("--ports_file_dir")
            .arg(dir)
            .arg("-P")
            .arg(dir.join("pid"))
            .args(extra)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("nats-server runs (apt-get install nats-server)")
    }

    pub fn url(&self) -> String {
        format!("nats://127.0.0.1:{}", self.port)
    }

    /// Stops the server by its process id.
    pub fn stop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Starts it again on the same port with the same store.
    pub fn restart(&mut self) {
        self.child = Self::spawn(self.dir.path(), &self.port.to_string(), &self.extra);
        let deadline = Instant::now() + Duration::from_secs(20);
        while std::net::TcpStream::connect(("127.0.0.1", self.port)).is_err() {
            assert!(Instant::now() < deadline, "nats-server did not restart");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Nats {
    fn drop(&mut self) {
        self.stop();
    }
}

/// A running `opof-host worker`, and the lines of its log.
pub struct Worker(Child, std::sync::mpsc::Receiver<String>);

impl Worker {
    /// Starts a worker with `slots` slots on the test plugins, and waits until it serves.
    pub fn start(url: &str, slots: usize, extra: &[&str]) -> Worker {
        Self::start_with(command(&[]), url, slots, extra)
    }

    /// Starts `command` as a worker; a lease of a second unless `extra` sets one.
    pub fn start_with(mut command: Command, url: &str, slots: usize, extra: &[&str]) -> Worker {
        command.args(["worker", "--connect", url, "--slots", &slots.to_string()]);
        if !extra.contains(&"--lease") {
            command.args(["--lease", "1"]);
        }
        let mut child = command
            .args(extra)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
        let mut printed = Vec::new();
        loop {
            let Some(line) = lines.next().map(|l| l.unwrap()) else {
                panic!("the worker stopped before serving:\n{}", printed.join("\n"));
            };
            if line.contains("slot(s) for") {
                break;
            }
            printed.push(line);
        }
        // Keep draining its log so that it never blocks on a full pipe; what it said
        // before serving comes first.
        let (send, log) = std::sync::mpsc::channel();
        for line in printed {
            let _ = send.send(line);
        }
        std::thread::spawn(move || {
            for line in lines.map_while(|l| l.ok()) {
                let _ = send.send(line);
            }
        });
        Worker(child, log)
    }

    /// Waits for a line of its log that contains `text`.
    pub fn wait_for(&self, text: &str) {
        let deadline = Instant::now() + Duration::from_secs(30);
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.1.recv_timeout(left) {
                Ok(line) if line.contains(text) => return,
                Ok(_) => {}
                Err(_) => panic!("the worker never logged '{text}'"),
            }
        }
    }

    /// Sends SIGTERM; returns whether the worker exited within `within`.
    pub fn terminate(&mut self, within: Duration) -> bool {
        let pid = self.0.id().to_string();
        let sent = Command::new("kill").args(["-TERM", &pid]).status();
        assert!(sent.is_ok_and(|s| s.success()), "kill -TERM {pid}");
        let deadline = Instant::now() + within;
        while Instant::now() < deadline {
            if self.0.try_wait().unwrap().is_some() {
                return true;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        false
    }

    pub fn kill(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.kill();
    }
}
