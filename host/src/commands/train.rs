//! `opof-host train` and `opof-host resume`.

use std::path::{Path, PathBuf};

use opof_sdk::{util::seed, Algorithm, Diagnostics, Domain, Error, Result, Split};

use crate::{
    broker::{dispatch::Dispatcher, BrokerSettings},
    cli::{
        shared::{minutes_as_seconds, BrokerArgs, IsolateArgs, WORKERS_HELP},
        Context,
    },
    engine::{checked, Engine, RunSink, TrainSettings},
    plugins::discovery::{Kind, Plugins},
    progress,
    run::checkpoint::{Checkpoint, Header},
    run::dir::{path_safe, RunBroker, RunConfig, RunDir, Status, ThreadUse, Versions},
    run::record::{Call, Recorder},
    run::state::HostState,
};

/// Train an algorithm on a domain.
#[derive(clap::Args, Debug, Default)]
pub struct TrainArgs {
    /// The domain: Name[args], a library path, or path:Name[args].
    #[arg(long)]
    pub domain: Option<String>,
    /// The algorithm: name[args], a library path, or path:name[args].
    #[arg(long)]
    pub algo: Option<String>,
    /// Planner-call budget.
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    pub calls: u64,
    #[arg(long, value_name = "N", help = WORKERS_HELP)]
    pub workers: Option<usize>,
    /// Seed of the run (problem order, algorithm, planner calls).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Training calls between evaluations on the test problems.
    #[arg(long, value_name = "N", default_value_t = 1_000)]
    pub eval_every: u64,
    /// Also stop after this many minutes of wall time (evaluations included); the
    /// calls in flight finish and a last evaluation follows.
    #[arg(long = "minutes", value_name = "MINUTES", value_parser = minutes_as_seconds)]
    pub time_limit_s: Option<f64>,
    /// The run directory [default: runs/<domain>-<algo>-s<seed>-<time>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub isolate: IsolateArgs,
    #[command(flatten)]
    pub broker: BrokerArgs,
}

impl TrainArgs {
    /// Starts the run.
    pub fn run(self, context: &Context) -> Result<String> {
        let domain = self.domain.ok_or_else(|| {
            Error::new("train needs --domain, e.g. --domain 'RandomWalk2D[5]' (see opof-host list)")
        })?;
        let algorithm = self.algo.ok_or_else(|| {
            Error::new("train needs --algo, e.g. --algo random (see opof-host list)")
        })?;
        train(
            &context.plugins(),
            NewRun {
                domain: &domain,
                algorithm: &algorithm,
                calls: self.calls,
                workers: self.workers,
                seed: self.seed,
                eval_every: self.eval_every,
                time_limit_s: self.time_limit_s,
                out: self.out,
                command: crate::secrets::redact_argv(&context.argv),
                isolate: self.isolate.into(),
                broker: self.broker.settings()?,
            },
            context.quiet,
        )
    }
}

/// Continue a run from its newest checkpoint.
#[derive(clap::Args, Debug)]
pub struct ResumeArgs {
    /// The run directory.
    pub dir: PathBuf,
    /// Total planner calls to reach [default: the run's budget].
    #[arg(long, value_name = "N")]
    pub calls: Option<u64>,
    /// Total minutes of wall time over every session of the run [default: the run's
    /// limit, if it has one].
    #[arg(long = "minutes", value_name = "MINUTES", value_parser = minutes_as_seconds)]
    pub time_limit_s: Option<f64>,
    /// The algorithm's spec to continue with [default: the run's]: the same algorithm,
    /// with arguments that do not change its saved state; keyword arguments alone
    /// change the run's spec (gc[device=cpu]).
    #[arg(long)]
    pub algo: Option<String>,
    /// The run's domain, as recorded: needed to resume a run whose domain runs code
    /// that its run directory names (a Python domain, py[MODULE:CLASS, ...]).
    #[arg(long)]
    pub domain: Option<String>,
    /// For a brokered run: the broker to connect to. A run directory may come from
    /// anyone and name any server, so the broker in its config.json is used only with
    /// this flag or --recorded-broker.
    #[arg(long, value_name = "URL")]
    pub broker: Option<String>,
    /// For a brokered run: connect to the broker (URL, user, credentials file)
    /// recorded in the run's config.json.
    #[arg(long, conflicts_with = "broker")]
    pub recorded_broker: bool,
    /// For a brokered run: the broker's password, if it has one [default:
    /// OPOF_BROKER_PASSWORD].
    #[arg(long)]
    pub password: Option<String>,
}

impl ResumeArgs {
    /// Continues the run.
    pub fn run(self, context: &Context) -> Result<String> {
        let extension = Extension {
            calls: self.calls,
            time_limit_s: self.time_limit_s,
            algorithm: self.algo,
            broker: match (self.broker, self.recorded_broker) {
                (Some(url), _) => BrokerConsent::Url(url),
                (None, true) => BrokerConsent::Recorded,
                (None, false) => BrokerConsent::None,
            },
            password: self.password,
        };
        let mut plugins = context.plugins();
        plugins.trust(self.domain.as_deref());
        resume(&plugins, &self.dir, extension, context.quiet)
    }
}

/// The arguments of a new training run, from `train` or from `bench`.
pub struct NewRun<'a> {
    /// `--domain`.
    pub domain: &'a str,
    /// `--algo`.
    pub algorithm: &'a str,
    /// `--calls`.
    pub calls: u64,
    /// `--workers` [default: the CPUs, or with `--broker` the workers' slots].
    pub workers: Option<usize>,
    /// `--seed`.
    pub seed: u64,
    /// `--eval-every`.
    pub eval_every: u64,
    /// `--minutes`, in seconds.
    pub time_limit_s: Option<f64>,
    /// `--out`, or a fresh folder under `runs/`.
    pub out: Option<PathBuf>,
    /// The command line, for `config.json`.
    pub command: Vec<String>,
    /// `--isolate` and `--call-timeout`.
    pub isolate: super::Isolate,
    /// `--broker`.
    pub broker: Option<BrokerSettings>,
}

/// Starts a run.
pub fn train(plugins: &Plugins, args: NewRun<'_>, quiet: bool) -> Result<String> {
    let (domain, domain_library, domain_version) = super::open_domain(plugins, args.domain)?;
    let (algorithm, algorithm_library, algorithm_version) =
        super::open_algorithm(plugins, args.algorithm, domain.as_ref(), args.seed)?;
    let broker = match &args.broker {
        Some(settings) => Some(RunBroker {
            url: settings.shown_url(),
            run: super::new_run_id(),
            plugin: super::plugin_name(&domain_library)?,
            creds: settings.creds.clone(),
            user: settings.user.clone(),
            tls_ca: settings.tls_ca.clone(),
            timeout_s: settings.timeout.as_secs_f64(),
        }),
        None => None,
    };
    let placement = super::place(
        args.isolate,
        &domain_library,
        &domain.info().spec,
        match (&args.broker, &broker) {
            (Some(settings), Some(b)) => Some(super::BrokeredRun {
                settings,
                run: &b.run,
                plugin: &b.plugin,
                version: &domain_version,
            }),
            _ => None,
        },
    )?;
    let learner_threads = algorithm.info().threads;
    let workers = super::window(
        args.workers,
        placement.dispatcher.as_deref(),
        learner_threads,
    )?;
    let config = RunConfig {
        domain: domain.info().spec,
        algorithm: algorithm.info().spec,
        domain_library,
        algorithm_library,
        seed: args.seed,
        workers,
        learner_threads,
        calls: args.calls,
        eval_every: args.eval_every,
        time_limit_s: args.time_limit_s,
        versions: Versions::current(domain_version, algorithm_version),
        command: args.command,
        isolate: args.isolate.isolate,
        call_timeout_s: args.isolate.call_timeout_s,
        references: domain.info().references,
        broker,
    };
    config.validate()?;
    let out = args.out.unwrap_or_else(|| default_out(&config));
    let run = RunDir::create(&out)?;
    let _lock = run.lock()?;
    run.write_config(&config)?;
    execute(
        &run,
        &config,
        domain.as_ref(),
        algorithm,
        HostState::default(),
        placement,
        quiet,
    )
}

/// A new budget for a resumed run: `resume --calls` and `--minutes`.
#[derive(Clone, Debug, Default)]
pub struct Extension {
    /// Total training calls to reach.
    pub calls: Option<u64>,
    /// Total wall-clock seconds over every session of the run.
    pub time_limit_s: Option<f64>,
    /// Another spec of the run's algorithm (`resume --algo`), whose `load` decides
    /// whether the saved state fits it.
    pub algorithm: Option<String>,
    /// Which broker the user agrees to connect to (`resume --broker`,
    /// `--recorded-broker`).
    pub broker: BrokerConsent,
    /// A brokered run's password (`resume --password`).
    pub password: Option<String>,
}

/// The user's word on a resumed run's broker: a run directory is a file anyone may
/// hand over, and connecting to the server it names sends that server the user's
/// credentials.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum BrokerConsent {
    /// Not given: a brokered run does not resume.
    #[default]
    None,
    /// `--broker URL`: this server, whatever the run recorded.
    Url(String),
    /// `--recorded-broker`: the server, user and credentials file of `config.json`.
    Recorded,
}

impl BrokerConsent {
    /// Applies the user's word to the run's recorded broker: the URL to use, written
    /// back to the config, or an error saying what to give.
    fn apply(&self, run: &RunDir, config: &mut RunConfig) -> Result<()> {
        match (self, &mut config.broker) {
            (BrokerConsent::None, None) | (BrokerConsent::Recorded, None) => Ok(()),
            (BrokerConsent::Url(url), None) => Err(Error::new(format!(
                "the run in {} calls its planners locally, not on a broker: resume it without --broker {url}",
                run.path().display()
            ))),
            (BrokerConsent::None, Some(broker)) => Err(Error::new(format!(
                "the run in {} used the broker at {}{}: give --broker URL to connect to a broker you trust, or --recorded-broker to use the recorded one",
                run.path().display(),
                broker.url,
                broker.user.as_ref().map(|u| format!(" as user {u}")).unwrap_or_default(),
            ))),
            (BrokerConsent::Recorded, Some(_)) => Ok(()),
            (BrokerConsent::Url(url), Some(broker)) => {
                broker.url = crate::secrets::redact_url(url);
                run.write_config(config)?;
                Ok(())
            }
        }
    }

    /// The URL to connect to: the one given, with its password if it has one.
    fn url(&self, recorded: &str) -> String {
        match self {
            BrokerConsent::Url(url) => url.clone(),
            _ => recorded.to_string(),
        }
    }
}

/// Continues the run in `dir` from its newest checkpoint, to the budget of `extension`
/// where it gives one. A run that stopped before its first checkpoint starts again
/// from its config.
pub fn resume(plugins: &Plugins, dir: &Path, extension: Extension, quiet: bool) -> Result<String> {
    let run = RunDir::open(dir)?;
    let _lock = run.lock()?;
    let mut config = run.read_config()?;
    extension.broker.apply(&run, &mut config)?;
    if let Some(algorithm) = &extension.algorithm {
        config.algorithm = super::on_recorded(&config.algorithm, algorithm);
    }
    if let Some(limit) = extension.time_limit_s {
        config.time_limit_s = Some(limit);
        run.write_config(&config)?;
    }
    let calls = extension.calls;
    if run.checkpoints().is_empty() {
        if let Some(calls) = calls {
            config.calls = calls;
            run.write_config(&config)?;
        }
        let OpenRun {
            domain,
            algorithm,
            versions,
        } = open_run(plugins, &config)?;
        config.versions = versions;
        config.algorithm = algorithm.info().spec;
        run.write_config(&config)?;
        let placement = placement(&config, &extension)?;
        return execute(
            &run,
            &config,
            domain.as_ref(),
            algorithm,
            HostState::default(),
            placement,
            quiet,
        );
    }
    let Restored {
        domain,
        algorithm,
        checkpoint,
        versions,
        ..
    } = restore(plugins, &run, &config)?;
    // What writes the checkpoints from now on.
    config.versions = versions;
    config.algorithm = algorithm.info().spec;
    run.write_config(&config)?;
    if let Some(calls) = calls {
        if calls < checkpoint.header.host.calls {
            return Err(Error::new(format!(
                "the run has already done {} calls: give --calls of at least that",
                checkpoint.header.host.calls
            )));
        }
        config.calls = calls;
        run.write_config(&config)?;
    }
    let placement = placement(&config, &extension)?;
    execute(
        &run,
        &config,
        domain.as_ref(),
        algorithm,
        checkpoint.header.host,
        placement,
        quiet,
    )
}

/// The planners a run's config asks for: local, isolated, or on its broker (whose
/// earlier session's calls are cleared, to be issued again).
fn placement(config: &RunConfig, extension: &Extension) -> Result<super::Placement> {
    let settings = config.broker.as_ref().map(|b| BrokerSettings {
        url: extension.broker.url(&b.url),
        creds: b.creds.clone(),
        user: b.user.clone(),
        password: extension.password.clone(),
        tls_ca: b.tls_ca.clone(),
        timeout: std::time::Duration::from_secs_f64(b.timeout_s),
    });
    super::place(
        super::Isolate {
            isolate: config.isolate,
            call_timeout_s: config.call_timeout_s,
        },
        &config.domain_library,
        &config.domain,
        match (&settings, &config.broker) {
            (Some(settings), Some(b)) => Some(super::BrokeredRun {
                settings,
                run: &b.run,
                plugin: &b.plugin,
                version: &config.versions.domain_plugin,
            }),
            _ => None,
        },
    )
}

/// A run brought back from its newest checkpoint.
pub struct Restored {
    /// The domain.
    pub domain: Box<dyn Domain>,
    /// The algorithm, with the checkpoint's state loaded.
    pub algorithm: Box<dyn Algorithm>,
    /// The checkpoint.
    pub checkpoint: Checkpoint,
    /// Its file.
    pub path: PathBuf,
    /// The versions of what was loaded to restore it.
    pub versions: Versions,
}

/// The domain, and the algorithm restored from the run's newest checkpoint.
pub fn restore(plugins: &Plugins, run: &RunDir, config: &RunConfig) -> Result<Restored> {
    let newest = run.newest_checkpoint()?;
    let checkpoint = Checkpoint::read(&newest)?;
    // The algorithm's arguments may differ (`resume --algo`): its `load` refuses a state
    // that does not fit them.
    let name = |spec: &str| opof_sdk::Spec::parse(spec).map(|s| s.name).ok();
    if checkpoint.header.domain != config.domain
        || name(&checkpoint.header.algorithm) != name(&config.algorithm)
    {
        return Err(Error::new(format!(
            "checkpoint {} is of {} with {}, but the run is {} with {}: it does not belong to this run",
            newest.display(),
            checkpoint.header.domain,
            checkpoint.header.algorithm,
            config.domain,
            config.algorithm
        )));
    }
    let OpenRun {
        domain,
        mut algorithm,
        versions,
    } = open_run(plugins, config)?;
    checkpoint.header.check_versions(&versions).map_err(|why| {
        Error::new(format!(
            "checkpoint {} is unusable: {why}",
            newest.display()
        ))
    })?;
    algorithm.load(&checkpoint.algorithm_state).map_err(|e| {
        e.context(format!(
            "cannot restore the algorithm from {}",
            newest.display()
        ))
    })?;
    Ok(Restored {
        domain,
        algorithm,
        checkpoint,
        path: newest,
        versions,
    })
}

/// A run's domain and a fresh algorithm, with the versions of what was loaded.
struct OpenRun {
    domain: Box<dyn Domain>,
    algorithm: Box<dyn Algorithm>,
    versions: Versions,
}

/// The run's domain and a fresh algorithm, from the libraries and specs of its config.
fn open_run(plugins: &Plugins, config: &RunConfig) -> Result<OpenRun> {
    let (domain, _, domain_plugin) = super::create_domain(plugins.reopen(
        Kind::Domain,
        Some(&config.domain_library),
        &config.domain,
    )?)?;
    let (algorithm, _, algorithm_plugin) = super::create_algorithm(
        plugins.reopen(
            Kind::Algorithm,
            Some(&config.algorithm_library),
            &config.algorithm,
        )?,
        domain.as_ref(),
        config.seed,
    )?;
    let versions = Versions::current(domain_plugin, algorithm_plugin);
    Ok(OpenRun {
        domain,
        algorithm,
        versions,
    })
}

fn default_out(config: &RunConfig) -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    PathBuf::from("runs").join(format!(
        "{}-{}-s{}-{stamp}",
        path_safe(&config.domain),
        path_safe(&config.algorithm),
        config.seed
    ))
}

/// Test problems the run record holds pictures of, with the final generator's
/// parameters.
const RENDERED: usize = 3;

/// Writes the run record as the run goes, and a checkpoint and the results after every
/// evaluation.
struct DirSink<'a> {
    run: &'a RunDir,
    config: &'a RunConfig,
    domain: &'a dyn Domain,
    recorder: Recorder,
    /// Evaluations already in the record.
    recorded: usize,
    /// The broker client of a brokered run, for its figures in the summary.
    dispatcher: Option<std::sync::Arc<Dispatcher>>,
}

impl DirSink<'_> {
    /// Attaches the domain's pictures of the first test problems, each planned once
    /// with the generator's parameters: the SVG renders as attachments and the 3-D
    /// scenes on the `/scene` channel, one second of log time apart. A domain that does
    /// not draw, or fails to (or a planner that fails on them), leaves them out: the
    /// pictures are an illustration, not worth a finished run; failing to write the
    /// record is an error.
    fn attach_renders(&mut self, algorithm: &dyn Algorithm) -> Result<()> {
        let Ok(mut set) = self.domain.problem_set(Split::Test, 0) else {
            return Ok(());
        };
        let count = set.len().unwrap_or(RENDERED).min(RENDERED);
        let Ok(problems) = (0..count)
            .map(|_| set.next(None))
            .collect::<Result<Vec<_>>>()
        else {
            return Ok(());
        };
        let Ok(parameters) = algorithm.generate(&problems, self.config.seed) else {
            return Ok(());
        };
        let mut planner = self.domain.planner().ok();
        let info = self.domain.info();
        let start = Recorder::now_ns();
        for (i, (problem, params)) in problems.iter().zip(&parameters).enumerate() {
            let outcome = match (&mut planner, params.validate(&info.parameters)) {
                (Some(planner), Ok(())) => checked(planner.plan(
                    problem,
                    params,
                    seed::derive(self.config.seed, "render/call", i as u64),
                ))
                .ok(),
                _ => None,
            };
            if let Ok(Some(svg)) = self.domain.render(problem, Some(params), outcome.as_ref()) {
                self.recorder
                    .attach_svg(&format!("render/test-{i}.svg"), &svg)?;
            }
            if let Ok(Some(scene)) = self.domain.scene(problem, Some(params), outcome.as_ref()) {
                self.recorder
                    .scene(&scene, start + i as u64 * 1_000_000_000)?;
            }
        }
        Ok(())
    }
}

impl RunSink for DirSink<'_> {
    fn called(&mut self, calls: &[Call<'_>]) -> Result<()> {
        self.recorder.calls(calls)
    }

    fn diagnosed(&mut self, calls: u64, diagnostics: &Diagnostics) -> Result<()> {
        self.recorder.diagnostics(calls, diagnostics)
    }

    fn evaluated(
        &mut self,
        state: &HostState,
        algorithm: &dyn Algorithm,
        last: bool,
    ) -> Result<()> {
        for evaluation in &state.evals[self.recorded.min(state.evals.len())..] {
            self.recorder.evaluation(evaluation)?;
        }
        self.recorded = state.evals.len();
        let checkpoint = Checkpoint {
            header: Header {
                domain: self.config.domain.clone(),
                algorithm: self.config.algorithm.clone(),
                versions: Some(self.config.versions.clone()),
                host: state.clone(),
                domain_info: Some(self.domain.info()),
            },
            algorithm_state: algorithm.save().map_err(|e| {
                e.context(format!(
                    "algorithm {} failed to save its state",
                    self.config.algorithm
                ))
            })?,
        };
        checkpoint.write(&self.run.checkpoint_path(state.calls))?;
        self.run.prune_checkpoints();
        if last {
            self.attach_renders(algorithm)?;
        }
        self.run.write_results(
            self.config,
            state,
            if last {
                &Status::Finished
            } else {
                &Status::Running
            },
            self.dispatcher.as_ref().map(|d| d.stats()),
        )
    }
}

fn execute(
    run: &RunDir,
    config: &RunConfig,
    domain: &dyn Domain,
    mut algorithm: Box<dyn Algorithm>,
    mut state: HostState,
    placement: super::Placement,
    quiet: bool,
) -> Result<String> {
    let settings = TrainSettings {
        calls: config.calls,
        eval_every: config.eval_every,
        time_limit_s: config.time_limit_s,
        seed: config.seed,
        // Brokered planners run elsewhere; local ones may not share their CPUs.
        idle_work: ThreadUse::of(config).is_none_or(|threads| threads.note.is_none()),
    };
    let bar = progress::calls_bar(quiet, "train");
    let recorder = Recorder::create(&Recorder::next_path(run.path()))?;
    let mut sink = DirSink {
        run,
        config,
        domain,
        recorder,
        // A resumed run's record starts after the evaluations it already has.
        recorded: state.evals.len(),
        dispatcher: placement.dispatcher.clone(),
    };
    let result = Engine::new(domain, config.workers, placement.source).and_then(|mut engine| {
        engine.train(algorithm.as_mut(), &mut state, &settings, &mut sink, &bar)
    });
    bar.finish_and_clear();
    let stats = placement.dispatcher.as_ref().map(|d| d.stats());
    let closed = sink.recorder.finish();
    let result = result.and(closed);
    match result {
        Ok(()) => {
            run.write_results(config, &state, &Status::Finished, stats.clone())?;
            let last = state.evals.last().map_or(f64::NAN, |e| e.objective);
            let baseline = state.baseline.as_ref().map_or(f64::NAN, |e| e.objective);
            let defaults = state
                .defaults
                .as_ref()
                .map_or(String::new(), |e| format!(", defaults {:.4}", e.objective));
            let failures = state
                .failure_report()
                .map_or(String::new(), |line| format!("  {line}\n"));
            Ok(format!(
                "{} with {}: objective {last:.4} (uniform random {baseline:.4}{defaults}) after {} calls in {:.1} s; results in {}\n{failures}",
                config.domain,
                config.algorithm,
                state.calls,
                state.wall_s,
                run.path().display()
            ))
        }
        Err(e) => {
            // Keep what was recorded: the checkpoints stay, the summary says why it stopped.
            let _ = run.write_results(config, &state, &Status::Failed(&e), stats);
            Err(e.context(format!(
                "run {} stopped after {} calls",
                run.path().display(),
                state.calls
            )))
        }
    }
}
