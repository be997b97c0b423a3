//! The worker side: `opof-host worker --library L --domain D`, started by the host
//! with `--isolate`. It loads the domain's plugin, creates one planner, and answers
//! `Plan` requests on stdin with results on stdout until stdin closes (the host is
//! gone). Whatever the plugin prints to stdout goes to stderr instead, so it cannot
//! corrupt the frames.

use std::{
    fs::File,
    io::{BufReader, BufWriter},
    path::Path,
};

use opof_sdk::{abi::PluginLibrary, Error, Planner, Result};

use super::protocol::{read_frame, write_frame, Request, Response};
use crate::engine::checked;

/// Takes over the process's stdout for the frames and points file descriptor 1 at
/// stderr.
fn protocol_output() -> Result<File> {
    use std::os::fd::FromRawFd;
    // SAFETY: dup and dup2 on the process's own standard descriptors; the duplicate is
    // owned by the returned File alone.
    unsafe {
        let frames = libc::dup(libc::STDOUT_FILENO);
        if frames < 0 || libc::dup2(libc::STDERR_FILENO, libc::STDOUT_FILENO) < 0 {
            return Err(Error::new("the worker cannot redirect its standard output"));
        }
        Ok(File::from_raw_fd(frames))
    }
}

fn create(library: &Path, spec: &str) -> Result<Box<dyn Planner>> {
    let library = PluginLibrary::open(library)?;
    library.create_domain(spec)?.planner()
}

/// Serves requests until the host closes the pipe. Returns the error that ended it
/// early, if any.
pub fn serve(library: &Path, spec: &str) -> Result<String> {
    let mut output = BufWriter::new(protocol_output()?);
    let mut input = BufReader::new(std::io::stdin().lock());
    let io = |e: std::io::Error| Error::new(format!("the worker's pipe to the host broke: {e}"));
    let mut planner = match create(library, spec) {
        Ok(planner) => {
            write_frame(&mut output, &Response::Ready).map_err(io)?;
            planner
        }
        Err(e) => {
            write_frame(&mut output, &Response::Failed(e.to_string())).map_err(io)?;
            return Err(e);
        }
    };
    while let Some(request) = read_frame::<Request>(&mut input).map_err(io)? {
        let Request::Plan {
            problem,
            parameters,
            seed,
        } = request;
        let outcome = checked(planner.plan(&problem, &parameters, seed));
        write_frame(&mut output, &Response::Planned(outcome)).map_err(io)?;
    }
    Ok(String::new())
}
