//! The configurators through the real binary and plugins: the unconditional ones
//! (`smac`, `cmaes`, `mmes`, `random`) each find the known optimum of the `Bowl` fixture
//! in every kind of parameter space, improve on uniform parameters on `Maze2D[5]`, and
//! resume from a checkpoint exactly; `smac_conditional` learns a conditional bowl.

mod support;

use std::path::Path;

use opof_fixture_bowl::Bowl;
use opof_sdk::DomainFactory;
use support::{arg, json, objectives, ok};

fn train(dir: &Path, domain: &str, algo: &str, calls: &str, workers: &str) -> serde_json::Value {
    ok(&[
        "train",
        "--domain",
        domain,
        "--algo",
        algo,
        "--calls",
        calls,
        "--eval-every",
        "2000",
        "--workers",
        workers,
        "--out",
        arg(dir),
    ]);
    json(&dir.join("summary.json"))
}

fn optimum(domain: &str) -> f64 {
    Bowl::create(&Bowl::signature().parse(domain).unwrap())
        .unwrap()
        .optimum()
}

/// (algorithm, planner calls, tolerance on the final objective). The model-based and
/// covariance-adapting searches get close; random search is the floor that picks the
/// best single noisy trial; MMES runs as OPOF ran it (σ₀ = 3 on the unit cube, so most
/// early samples are clipped to the cube's faces, and the generator is the best single
/// trial). Each tolerance is about 1.5 times the largest error measured.
const BUDGETS: [(&str, &str, f64); 4] = [
    ("smac[batch=10]", "10000", 0.025),
    ("cmaes[batch=10]", "20000", 0.025),
    ("random[batch=20]", "20000", 0.15),
    ("mmes", "50000", 0.1),
];

#[test]
fn every_algorithm_finds_the_bowl_optimum_in_each_kind_of_space() {
    for space in ["interval", "simplex", "sphere"] {
        let domain = format!("Bowl[space={space}]");
        let best = optimum(&domain);
        for (algo, calls, tolerance) in BUDGETS {
            let dir = tempfile::tempdir().unwrap();
            // One worker: algorithms that take the workers' problems are then
            // deterministic too.
            let summary = train(dir.path(), &domain, algo, calls, "1");
            let found = summary["final"]["objective"].as_f64().unwrap();
            let baseline = summary["baseline"]["objective"].as_f64().unwrap();
            assert!(
                (found - best).abs() < tolerance,
                "{algo} on {domain}: {found:.4}, the optimum is {best:.4}, uniform {baseline:.4}"
            );
        }
    }
}

#[test]
fn unconditional_algorithms_improve_on_uniform_parameters_on_maze5() {
    for algo in ["smac", "cmaes", "mmes", "random"] {
        let dir = tempfile::tempdir().unwrap();
        let summary = train(dir.path(), "Maze2D[5]", algo, "60000", "1");
        let found = summary["final"]["objective"].as_f64().unwrap();
        let baseline = summary["baseline"]["objective"].as_f64().unwrap();
        assert!(
            found > baseline + 0.002,
            "{algo}: {found:.4} against uniform parameters' {baseline:.4}"
        );
    }
}

#[test]
fn a_resumed_run_continues_exactly_as_an_uninterrupted_one() {
    for algo in ["smac[batch=10]", "cmaes[batch=10]", "mmes[batch=10]"] {
        let (whole, split) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let domain = "Bowl[space=simplex]";
        let uninterrupted = train(whole.path(), domain, algo, "8000", "1");
        train(split.path(), domain, algo, "4000", "1");
        ok(&["resume", arg(split.path()), "--calls", "8000"]);
        let resumed = json(&split.path().join("summary.json"));
        assert_eq!(
            objectives(&uninterrupted),
            objectives(&resumed),
            "{algo} resumed differently"
        );
        assert_eq!(resumed["calls"], 8000);
    }
}

/// `defaults=true` starts each optimizer at the domain's declared defaults (here the
/// Bowl's optimum, without noise): one trial of SMAC, or one candidate of an evolution
/// strategy whose generator is its mean, already generates them; so does GC's untrained
/// generator, whose distributions start centred there. A domain without defaults
/// refuses the option in one line.
#[test]
fn defaults_true_starts_every_optimizer_at_the_declared_defaults() {
    for space in ["interval", "simplex", "sphere"] {
        let domain = format!("Bowl[space={space}, noise=0.0, defaults=true]");
        let best = optimum(&domain);
        for algo in [
            "smac[batch=10, defaults=true]",
            "cmaes[batch=10, defaults=true, report=mean]",
            "mmes[batch=10, defaults=true, report=mean]",
            // Untrained (10 results, below min_buffer): its distributions' means.
            "gc[latent=16, blocks=1, defaults=true, draw=mean]",
        ] {
            let dir = tempfile::tempdir().unwrap();
            let summary = train(dir.path(), &domain, algo, "10", "1");
            let found = summary["final"]["objective"].as_f64().unwrap();
            let defaults = summary["defaults"]["objective"].as_f64().unwrap();
            assert!(
                (defaults - best).abs() < 1e-6,
                "{domain}: defaults {defaults}"
            );
            assert!(
                (found - best).abs() < 1e-6,
                "{algo} on {domain}: {found:.7}, the defaults score {best:.7}"
            );
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let err = support::fails(&[
        "train",
        "--domain",
        "Bowl",
        "--algo",
        "smac[defaults=true]",
        "--calls",
        "10",
        "--out",
        arg(dir.path()),
    ]);
    assert!(
        err.contains("smac[defaults=true] starts from the domain's default parameters, but Bowl declares none"),
        "{err}"
    );
}

/// The conditional configurator, `smac_conditional`, learns a map from problems to
/// parameters: on a bowl whose optimum moves with the problem it ends well above
/// uniform random parameters.
#[test]
fn smac_conditional_learns_a_conditional_bowl() {
    let tmp = tempfile::tempdir().unwrap();
    let summary = train(
        tmp.path(),
        "Bowl[conditional=true, noise=0.05]",
        "smac_conditional",
        "1500",
        "1",
    );
    let (last, uniform) = (
        summary["final"]["objective"].as_f64().unwrap(),
        summary["baseline"]["objective"].as_f64().unwrap(),
    );
    // Uniform parameters lose about 4/12 of a unit to the optimum.
    assert!(
        last > uniform + 0.15,
        "smac_conditional {last} against uniform {uniform}"
    );
}
