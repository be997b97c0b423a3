//! Using a trained generator from your own code: load the plugins a run used, restore
//! the algorithm from the run's newest checkpoint, and ask it for parameters for a
//! problem of your own choosing.
//!
//! ```text
//! opof-host train --domain 'Maze2D[5]' --algo random --calls 2000 --out runs/demo
//! cargo run -p opof-example-use-generator -- runs/demo
//! ```

use std::path::PathBuf;

use opof_host::{run::checkpoint::Checkpoint, run::dir::RunDir};
use opof_sdk::{abi::PluginLibrary, Result, Split};

fn main() {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "runs/demo".into()),
    );
    if let Err(e) = run(&dir) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run(dir: &std::path::Path) -> Result<()> {
    let run = RunDir::open(dir)?;
    let config = run.read_config()?;
    let newest = run
        .checkpoints()
        .pop()
        .ok_or_else(|| opof_sdk::Error::new("the run has no checkpoint"))?;
    let checkpoint = Checkpoint::read(&newest)?;

    // The run's plugins, opened directly: no host engine involved.
    let domain = PluginLibrary::open(&config.domain_library)?.create_domain(&config.domain)?;
    let mut algorithm = PluginLibrary::open(&config.algorithm_library)?.create_algorithm(
        &config.algorithm,
        &domain.info(),
        0,
    )?;
    algorithm.load(&checkpoint.algorithm_state)?;

    // A problem of our own: here the first test problem, planned with the generator.
    let problem = domain.problem_set(Split::Test, 0)?.next(None)?;
    let parameters = algorithm
        .generate(std::slice::from_ref(&problem), 0)?
        .remove(0);
    let outcome = domain.planner()?.plan(&problem, &parameters, 0)?;
    println!(
        "{} with the generator of {} (after {} calls): objective {:.4} on test problem {}",
        config.domain,
        config.algorithm,
        checkpoint.header.host.calls,
        outcome.objective,
        problem.id
    );
    Ok(())
}
