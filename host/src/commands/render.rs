//! `opof-host render`: one problem as SVG, planned with random parameters or with a
//! run's generator; to an `.mcap` file, its 3-D scene (for Foxglove) and the SVG.

use std::path::PathBuf;

use opof_sdk::{
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
    Error, Parameters, Result, Split,
};

use crate::{
    cli::Context, engine::checked, plugins::discovery::Plugins, run::dir::RunDir,
    run::record::Recorder,
};

/// Draw one problem, planned with random parameters or a run's generator: as SVG, or
/// as an MCAP file with its 3-D scene for Foxglove.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The domain [default: the run's, with --run].
    #[arg(long)]
    pub domain: Option<String>,
    /// Use this run's trained generator.
    #[arg(long, value_name = "DIR")]
    pub run: Option<PathBuf>,
    /// The split to take the problem from: test or train.
    #[arg(long, value_name = "test|train", default_value = "test", value_parser = split)]
    pub split: Split,
    /// Which problem of the split (in order for test).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub index: usize,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The file to write: an SVG, or an MCAP (`.mcap`) with the domain's 3-D scene for
    /// Foxglove and the SVG attached.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// `--split`'s value parser.
fn split(text: &str) -> std::result::Result<Split, String> {
    Split::parse(text).ok_or_else(|| format!("unknown split '{text}': use test or train"))
}

impl RenderArgs {
    /// Renders and writes the file; returns a one-line report.
    pub fn run(self, context: &Context) -> Result<String> {
        run(&context.plugins(), &self)
    }
}

/// Renders and writes the SVG; returns a one-line report.
fn run(plugins: &Plugins, args: &RenderArgs) -> Result<String> {
    let (domain, algorithm) = match (args.run.as_deref(), args.domain.as_deref()) {
        (Some(dir), _) => {
            let run = RunDir::open(dir)?;
            let config = run.read_config()?;
            let restored = super::train::restore(plugins, &run, &config)?;
            (restored.domain, Some(restored.algorithm))
        }
        (None, Some(d)) => (super::open_domain(plugins, d)?.0, None),
        (None, None) => return Err(Error::new("render needs --domain or --run")),
    };
    let info = domain.info();
    let mut set = domain.problem_set(args.split, args.seed)?;
    if set.len().is_some_and(|n| args.index >= n) {
        return Err(Error::new(format!(
            "--index {} is past the {} problems of the {} split",
            args.index,
            set.len().unwrap_or(0),
            args.split.as_str()
        )));
    }
    let mut problem = set.next(None)?;
    for _ in 0..args.index {
        problem = set.next(None)?;
    }
    let parameters = match &algorithm {
        Some(a) => a
            .generate(
                std::slice::from_ref(&problem),
                seed::derive(args.seed, "render", 0),
            )?
            .remove(0),
        None => Parameters::sample(
            &info.parameters,
            &mut SmallRng::seed_from_u64(seed::derive(args.seed, "render", 0)),
        ),
    };
    parameters.validate(&info.parameters)?;
    let outcome = checked(domain.planner()?.plan(
        &problem,
        &parameters,
        seed::derive(args.seed, "render/call", 0),
    ))
    .map_err(|e| Error::new(format!("the planner failed on that problem: {e}")))?;
    let svg = domain.render(&problem, Some(&parameters), Some(&outcome))?;
    let wrote = if args.out.extension().is_some_and(|e| e == "mcap") {
        let scene = domain.scene(&problem, Some(&parameters), Some(&outcome))?;
        if svg.is_none() && scene.is_none() {
            return Err(Error::new(format!("domain {} does not render", info.spec)));
        }
        let mut record = Recorder::create(&args.out)?;
        if let Some(scene) = &scene {
            record.scene(scene, Recorder::now_ns())?;
        }
        if let Some(svg) = &svg {
            let name = format!("render/{}-{}.svg", args.split.as_str(), args.index);
            record.attach_svg(&name, svg)?;
        }
        record.finish()?;
        match (scene.is_some(), svg.is_some()) {
            (true, true) => "a 3-D scene and an SVG",
            (true, false) => "a 3-D scene",
            _ => "an SVG",
        }
    } else {
        let svg =
            svg.ok_or_else(|| Error::new(format!("domain {} does not render to SVG", info.spec)))?;
        std::fs::write(&args.out, svg)
            .map_err(|e| Error::new(format!("cannot write {}: {e}", args.out.display())))?;
        "an SVG"
    };
    Ok(format!(
        "{} problem {} ({}): objective {:.4}; wrote {wrote} to {}\n",
        info.spec,
        args.index,
        args.split.as_str(),
        outcome.objective,
        args.out.display()
    ))
}
