//! `opof-host`: see the `opof_host` library.

fn main() {
    match opof_host::cli::run(std::env::args().collect()) {
        Ok(out) => print!("{out}"),
        Err(e) => {
            eprintln!(
                "error: {}",
                e.message().split_whitespace().collect::<Vec<_>>().join(" ")
            );
            std::process::exit(1);
        }
    }
}
