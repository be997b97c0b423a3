//! `opof-host planner-process`: the child process of `--isolate` (hidden; started by
//! opof-host itself).

use std::path::PathBuf;

use opof_sdk::Result;

/// A planner worker process of `--isolate`.
#[derive(clap::Args, Debug)]
pub struct PlannerProcessArgs {
    /// The domain's plugin library.
    #[arg(long)]
    pub library: PathBuf,
    /// The domain's spec.
    #[arg(long)]
    pub domain: String,
}

impl PlannerProcessArgs {
    /// Serves planner calls on stdin and stdout until the parent closes them.
    pub fn run(self) -> Result<String> {
        crate::isolate::worker::serve(&self.library, &self.domain)
    }
}
