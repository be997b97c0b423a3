//! `opof-host`: see the `opof_host` library.

use std::io::Write;

fn main() {
    match opof_host::cli::run(std::env::args().collect()) {
        // A reader that went away (`opof-host list | head`) is not an error of ours.
        Ok(out) => {
            let out = opof_host::terminal::printable(&out);
            let _ = std::io::stdout().lock().write_all(out.as_bytes());
        }
        Err(e) => {
            let line = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
            eprintln!("error: {}", opof_host::terminal::printable(&line));
            std::process::exit(1);
        }
    }
}
