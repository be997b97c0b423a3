//! A fault-injecting TCP proxy on loopback, between clients and a server: it forwards
//! bytes both ways until told to go silent, when it holds them (as a network partition
//! that drops packets does: no reset, no error, nothing arrives) until told to pass
//! them again. These machines' kernels have no netem, and CI cannot rely on network
//! namespaces.

use std::{
    io::{Read, Write},
    net::{SocketAddr, TcpListener, TcpStream},
    sync::{
        atomic::{AtomicBool, Ordering},
        Arc,
    },
    time::Duration,
};

/// A running proxy; it stops forwarding when dropped.
pub struct Proxy {
    address: SocketAddr,
    silent: Arc<AtomicBool>,
    stopped: Arc<AtomicBool>,
}

impl Proxy {
    /// Listens on a free loopback port and forwards each connection to `target`
    /// (`nats://HOST:PORT` or `HOST:PORT`).
    pub fn start(target: &str) -> Proxy {
        let target: SocketAddr = target.trim_start_matches("nats://").parse().unwrap();
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let address = listener.local_addr().unwrap();
        let silent = Arc::new(AtomicBool::new(false));
        let stopped = Arc::new(AtomicBool::new(false));
        let (s, t) = (silent.clone(), stopped.clone());
        std::thread::spawn(move || {
            for client in listener.incoming() {
                if t.load(Ordering::SeqCst) {
                    return;
                }
                let Ok(client) = client else { continue };
                let Ok(server) = TcpStream::connect(target) else {
                    continue;
                };
                for (from, to) in [
                    (client.try_clone().unwrap(), server.try_clone().unwrap()),
                    (server, client),
                ] {
                    let (s, t) = (s.clone(), t.clone());
                    std::thread::spawn(move || forward(from, to, &s, &t));
                }
            }
        });
        Proxy {
            address,
            silent,
            stopped,
        }
    }

    /// The URL clients connect to.
    pub fn url(&self) -> String {
        format!("nats://{}", self.address)
    }

    /// From now on nothing passes, in either direction.
    pub fn silence(&self) {
        self.silent.store(true, Ordering::SeqCst);
    }

    /// From now on everything passes again, what was held first.
    pub fn restore(&self) {
        self.silent.store(false, Ordering::SeqCst);
    }
}

impl Drop for Proxy {
    fn drop(&mut self) {
        self.stopped.store(true, Ordering::SeqCst);
        // Wakes the accepting thread so that it sees the flag.
        let _ = TcpStream::connect(self.address);
    }
}

/// Copies `from` to `to`, holding each block while the proxy is silent.
fn forward(mut from: TcpStream, mut to: TcpStream, silent: &AtomicBool, stopped: &AtomicBool) {
    let mut buffer = [0u8; 16 << 10];
    loop {
        let n = match from.read(&mut buffer) {
            Ok(0) | Err(_) => break,
            Ok(n) => n,
        };
        while silent.load(Ordering::SeqCst) {
            if stopped.load(Ordering::SeqCst) {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        if to.write_all(&buffer[..n]).is_err() {
            break;
        }
    }
    let _ = to.shutdown(std::net::Shutdown::Both);
}
