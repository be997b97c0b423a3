//! A small HTTP/1.1 file server for the index tests: serves a directory on 127.0.0.1,
//! honours `Range: bytes=N-`, and can be told to cut a file short or to stop.

use std::{
    io::{BufRead, BufReader, Write},
    net::{SocketAddr, TcpListener, TcpStream},
    path::{Path, PathBuf},
    sync::{
        atomic::{AtomicBool, AtomicU64, Ordering},
        Arc,
    },
    thread::JoinHandle,
};

/// A running server.
pub struct Server {
    address: SocketAddr,
    state: Arc<State>,
    thread: Option<JoinHandle<()>>,
}

struct State {
    root: PathBuf,
    /// Send at most this many body bytes of a response, then close (u64::MAX: all).
    cut_after: AtomicU64,
    stopping: AtomicBool,
}

impl Server {
    /// Serves `root` on a free port of 127.0.0.1.
    pub fn start(root: &Path) -> Server {
        Server::start_at(root, "127.0.0.1:0".parse().unwrap())
    }

    /// Serves `root` at `address` (to come back on the port of a stopped server).
    pub fn start_at(root: &Path, address: SocketAddr) -> Server {
        let listener = TcpListener::bind(address).expect("a free port");
        let address = listener.local_addr().unwrap();
        let state = Arc::new(State {
            root: root.to_path_buf(),
            cut_after: AtomicU64::new(u64::MAX),
            stopping: AtomicBool::new(false),
        });
        let shared = state.clone();
        let thread = std::thread::spawn(move || {
            for stream in listener.incoming() {
                if shared.stopping.load(Ordering::SeqCst) {
                    break;
                }
                if let Ok(stream) = stream {
                    let _ = serve(&shared, stream);
                }
            }
        });
        Server {
            address,
            state,
            thread: Some(thread),
        }
    }

    /// `http://127.0.0.1:PORT`.
    pub fn url(&self) -> String {
        format!("http://{}", self.address)
    }

    /// Its address.
    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// From now on, every response stops after `bytes` bytes of its body and the
    /// connection closes, though its headers announce the whole length.
    pub fn cut_after(&self, bytes: u64) {
        self.state.cut_after.store(bytes, Ordering::SeqCst);
    }

    /// Stops serving and frees the port.
    pub fn stop(mut self) {
        self.shut_down();
    }

    fn shut_down(&mut self) {
        self.state.stopping.store(true, Ordering::SeqCst);
        // Wake the accept loop so that it sees the flag.
        let _ = TcpStream::connect(self.address);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.shut_down();
    }
}

fn serve(state: &State, mut stream: TcpStream) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request = String::new();
    reader.read_line(&mut request)?;
    let mut start = 0u64;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line)? == 0 || line.trim().is_empty() {
            break;
        }
        let lower = line.to_ascii_lowercase();
        if let Some(range) = lower.strip_prefix("range: bytes=") {
            start = range
                .trim()
                .trim_end_matches('-')
                .parse()
                .unwrap_or_default();
        }
    }
    let path = request.split_whitespace().nth(1).unwrap_or("/");
    let file = state.root.join(path.trim_start_matches('/'));
    let Ok(body) = std::fs::read(&file) else {
        return stream.write_all(
            b"HTTP/1.1 404 Not Found\r\ncontent-length: 0\r\nconnection: close\r\n\r\n",
        );
    };
    let total = body.len() as u64;
    let start = start.min(total);
    let head = match start {
        0 => format!("HTTP/1.1 200 OK\r\ncontent-length: {total}\r\n"),
        _ => format!(
            "HTTP/1.1 206 Partial Content\r\ncontent-length: {}\r\ncontent-range: bytes {start}-{}/{total}\r\n",
            total - start,
            total - 1
        ),
    };
    stream.write_all(format!("{head}connection: close\r\n\r\n").as_bytes())?;
    let rest = &body[start as usize..];
    let cut = state
        .cut_after
        .load(Ordering::SeqCst)
        .min(rest.len() as u64);
    stream.write_all(&rest[..cut as usize])?;
    stream.flush()?;
    stream.shutdown(std::net::Shutdown::Both)
}
