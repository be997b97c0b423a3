use super::{train::temperature_step, *};
use crate::config::LOG_ALPHA_MIN;
use opof_sdk::{Outcome, ParameterSpace};

fn domain() -> DomainInfo {
    opof_sdk::testing::toy_domain(
        vec![
            ParameterSpace::Interval { count: 2 },
            ParameterSpace::Simplex { count: 1, dim: 3 },
        ],
        [-1.0, 0.0],
    )
}

/// [`domain`] with declared defaults, and those defaults flattened.
fn domain_with_defaults() -> (DomainInfo, Vec<f32>) {
    let mut with = domain();
    let defaults = Parameters(vec![
        SdkTensor::new(vec![2, 1], vec![0.2, 0.9]).unwrap(),
        SdkTensor::new(vec![1, 3], vec![0.5, 0.3, 0.2]).unwrap(),
    ]);
    let known = flat_values(&defaults.0);
    with.defaults = Some(defaults);
    (with, known)
}

fn gc(spec: &str) -> Gc {
    Gc::create(&Gc::signature().parse(spec).unwrap(), &domain(), 5).unwrap()
}

/// Why `gc` refuses `spec`, which parses.
fn refusal(spec: &str) -> opof_sdk::Error {
    Gc::create(&Gc::signature().parse(spec).unwrap(), &domain(), 5)
        .err()
        .expect("refused")
}

fn problems(n: usize, offset: u64) -> Vec<Problem> {
    (0..n as u64)
        .map(|i| Problem {
            id: i + offset,
            features: vec![SdkTensor::vector(vec![((i + offset) % 2) as f32])],
            payload: vec![],
        })
        .collect()
}

/// One round of ask/tell; the objective rewards the first interval value near the
/// problem's feature (0 or 1).
fn round(alg: &mut Gc, n: usize, offset: u64) -> Diagnostics {
    round_on(alg, problems(n, offset), offset)
}

/// [`round`] on the problems given, numbering the proposals from `offset`.
fn round_on(alg: &mut Gc, ps: Vec<Problem>, offset: u64) -> Diagnostics {
    let params = alg.propose(&ps).unwrap();
    let records: Vec<Record> = ps
        .into_iter()
        .zip(params)
        .enumerate()
        .map(|(i, (problem, parameters))| {
            let target = problem.features[0].data[0];
            let objective = -((parameters.0[0].data[0] - target).abs() as f64);
            Record {
                proposal: offset + i as u64,
                problem,
                parameters,
                outcome: Ok(Outcome::new(objective)),
            }
        })
        .collect();
    alg.observe(&records).unwrap()
}

fn value(d: &Diagnostics, name: &str) -> f64 {
    d.iter().find(|(n, _)| n == name).map(|(_, v)| *v).unwrap()
}

#[test]
fn proposals_fit_the_spaces() {
    let mut alg = gc("gc[latent=16, blocks=1, min_buffer=8, replay_batch=4]");
    let params = alg.propose(&problems(5, 0)).unwrap();
    for p in &params {
        p.validate(&domain().parameters).unwrap();
    }
}

#[test]
fn training_steps_start_at_min_buffer_and_learn_a_conditional_generator() {
    let mut alg = gc("gc[latent=32, blocks=1, lr=0.003, min_buffer=64, replay_batch=32]");
    assert!(!alg.idle().unwrap(), "nothing to train on yet");
    let d = round(&mut alg, 63, 0);
    assert_eq!(value(&d, "steps"), 0.0);
    let d = round(&mut alg, 1, 63);
    assert_eq!(value(&d, "steps"), 1.0);
    assert_eq!(value(&d, "steps_per_result"), 1.0);
    for r in 0..150 {
        round(&mut alg, 8, 64 + 8 * r);
    }
    let d = alg.diagnostics();
    assert_eq!(value(&d, "steps_per_result"), 1.0, "one step per result");
    let mut half = gc("gc[latent=8, blocks=1, min_buffer=10, updates=0.5]");
    let d = round(&mut half, 110, 0);
    assert_eq!(value(&d, "steps"), 50.0);
    assert!((value(&d, "steps_per_result") - 50.0 / 101.0).abs() < 1e-12);
    // The generator's first interval value now follows the feature.
    let ps = problems(200, 0);
    let generated = alg.generate(&ps, 0).unwrap();
    let error: f64 = ps
        .iter()
        .zip(&generated)
        .map(|(p, g)| (g.0[0].data[0] - p.features[0].data[0]).abs() as f64)
        .sum::<f64>()
        / 200.0;
    assert!(error < 0.3, "mean distance to the target {error}");
}

#[test]
fn save_and_load_continue_exactly() {
    let mut a = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8]");
    for r in 0..5 {
        round(&mut a, 8, 8 * r);
    }
    let mut b = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8]");
    b.load(&a.save().unwrap()).unwrap();
    let (da, db) = (round(&mut a, 8, 40), round(&mut b, 8, 40));
    assert_eq!(da, db);
    assert_eq!(
        a.generate(&problems(4, 0), 1).unwrap(),
        b.generate(&problems(4, 0), 1).unwrap()
    );
    // The state of a sampling generator evaluates as a deterministic one.
    let mut mean = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, draw=mean]");
    mean.load(&a.save().unwrap()).unwrap();
    let (once, again) = (
        mean.generate(&problems(4, 0), 1).unwrap(),
        mean.generate(&problems(4, 0), 2).unwrap(),
    );
    assert_eq!(once, again, "the mean does not depend on the seed");
    let mut other = gc("gc[latent=32, blocks=1, min_buffer=16, replay_batch=8]");
    let refused = other.load(&a.save().unwrap()).unwrap_err();
    assert!(
        refused.message().contains("(latent=16 there, 32 here)"),
        "{}",
        refused.message()
    );
    assert!(other.load(b"junk").is_err());
}

#[test]
fn a_checkpoint_does_not_depend_on_the_device_that_wrote_it() {
    // A GPU's state is saved from the CPU, under a spec whose device the load ignores:
    // what a device=cuda run writes, a device=cpu one reads (and the other way).
    let same = |a: &str, b: &str| {
        super::checkpoint::state_spec(a, Preset::Default)
            == super::checkpoint::state_spec(b, Preset::Default)
    };
    assert!(same(
        "gc[latent=16, device=cuda:1]",
        "gc[latent=16, device=cpu]"
    ));
    assert!(same("gc[latent=16, device=cuda]", "gc[latent=16]"));
    assert!(!same("gc[latent=16, device=cuda]", "gc[latent=32]"));
    let mut a = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8]");
    for r in 0..3 {
        round(&mut a, 8, 8 * r);
    }
    let mut b = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, device=cpu]");
    b.load(&a.save().unwrap()).unwrap();
    assert_eq!(round(&mut a, 8, 24), round(&mut b, 8, 24));
}

#[test]
fn temperatures_follow_the_entropy_and_ignore_non_finite_entropy() {
    let target = Tensor::from_slice(&[-3.0f32, -3.0]);
    let mut log_alpha = Tensor::from_slice(&[-1.0f32, -1.0]);
    let mut adam = Adam::new(0.1, &log_alpha);
    // Entropy above target on the first, below on the second.
    let entropy = Tensor::from_slice(&[0.0f32, -5.0, 0.0, -5.0]).view([2, 2]);
    assert!(temperature_step(
        &mut log_alpha,
        &mut adam,
        &entropy,
        &target,
        false
    ));
    let (a, b) = (log_alpha.double_value(&[0]), log_alpha.double_value(&[1]));
    assert!(a < -1.0 && b > -1.0, "{a} {b}");
    let nan = Tensor::from_slice(&[f32::NAN, 0.0, 0.0, 0.0]).view([2, 2]);
    assert!(!temperature_step(
        &mut log_alpha,
        &mut adam,
        &nan,
        &target,
        false
    ));
    assert_eq!(log_alpha.double_value(&[0]), a, "unchanged, and not NaN");
}

#[test]
fn temperature_bounds_are_soft_unless_clamped() {
    let target = Tensor::from_slice(&[-3.0f32]);
    let entropy = Tensor::from_slice(&[10.0f32]).view([1, 1]);
    // Below the lower bound, a downward gradient is dropped...
    let mut low = Tensor::from_slice(&[-60.0f32]);
    let mut adam = Adam::new(0.1, &low);
    temperature_step(&mut low, &mut adam, &entropy, &target, false);
    assert_eq!(low.double_value(&[0]), -60.0);
    // ...and a hard clamp brings it back inside.
    temperature_step(&mut low, &mut adam, &entropy, &target, true);
    assert_eq!(low.double_value(&[0]), LOG_ALPHA_MIN);
}

#[test]
fn defaults_true_centres_the_untrained_generator_on_the_defaults_or_the_space() {
    let mut with = domain();
    with.parameters
        .push(ParameterSpace::Sphere { count: 1, dim: 3 });
    let defaults = Parameters(vec![
        SdkTensor::new(vec![2, 1], vec![0.2, 0.9]).unwrap(),
        SdkTensor::new(vec![1, 3], vec![0.5, 0.3, 0.2]).unwrap(),
        SdkTensor::new(vec![1, 3], vec![0.0, 0.6, -0.8]).unwrap(),
    ]);
    with.defaults = Some(defaults.clone());
    let spec = "gc[latent=16, blocks=1, defaults=true, draw=mean, explore=0]";
    let mut alg = Gc::create(&Gc::signature().parse(spec).unwrap(), &with, 5).unwrap();
    // Whatever the features, the means are the defaults.
    for generated in alg.generate(&problems(4, 0), 0).unwrap() {
        for (got, want) in generated.0.iter().zip(&defaults.0) {
            for (g, w) in got.data.iter().zip(&want.data) {
                assert!((g - w).abs() < 1e-5, "{generated:?} vs {defaults:?}");
            }
        }
    }
    // Proposals are samples around them.
    let proposals = alg.propose(&problems(400, 0)).unwrap();
    let mean =
        |space: usize, i: usize| proposals.iter().map(|p| p.0[space].data[i]).sum::<f32>() / 400.0;
    assert!((mean(0, 0) - 0.2).abs() < 0.03 && (mean(0, 1) - 0.9).abs() < 0.03);
    assert!((mean(1, 0) - 0.5).abs() < 0.03 && (mean(1, 2) - 0.2).abs() < 0.03);
    assert!(mean(2, 2) < -0.6, "samples near the default direction");
    let spread = proposals
        .iter()
        .map(|p| (p.0[0].data[0] - 0.2).powi(2))
        .sum::<f32>()
        / 400.0;
    assert!(spread.sqrt() > 0.03, "samples, not the mean: {spread}");

    // Without declared defaults, every space starts uniform: Beta(1, 1), whose values
    // have the standard deviation 1/√12 and the mean 1/2, for every problem.
    let mut alg = gc("gc[latent=16, blocks=1, defaults=true, explore=0]");
    let proposals = alg.propose(&problems(2000, 0)).unwrap();
    let values: Vec<f32> = proposals.iter().map(|p| p.0[0].data[1]).collect();
    let mean = values.iter().sum::<f32>() / 2000.0;
    let std = (values.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / 2000.0).sqrt();
    assert!((mean - 0.5).abs() < 0.03, "{mean}");
    assert!((std - 12f32.sqrt().recip()).abs() < 0.02, "{std}");
}

#[test]
fn idle_steps_fill_up_to_max_updates_and_count_towards_updates() {
    let mut alg = gc("gc[latent=8, blocks=1, min_buffer=10, replay_batch=4, max_updates=3]");
    // No idle work before training starts.
    round(&mut alg, 9, 0);
    assert!(!alg.idle().unwrap());
    let d = round(&mut alg, 1, 9);
    assert_eq!(value(&d, "steps"), 1.0);
    // One result trained on allows three steps: two more while calls run.
    assert!(alg.idle().unwrap() && alg.idle().unwrap());
    assert!(!alg.idle().unwrap());
    // The next result's step was taken ahead: observe takes none, idle three more.
    let d = round(&mut alg, 1, 10);
    assert_eq!(value(&d, "steps"), 3.0);
    assert!((0..3).all(|_| alg.idle().unwrap()) && !alg.idle().unwrap());
    let d = alg.diagnostics();
    assert_eq!((value(&d, "steps"), value(&d, "idle_steps")), (6.0, 5.0));
    assert_eq!(value(&d, "steps_per_result"), 3.0);
    // At max_updates = updates there is never idle work: the original's schedule.
    let mut paper = gc("gc[latent=8, blocks=1, min_buffer=10, max_updates=1]");
    round(&mut paper, 20, 0);
    assert!(!paper.idle().unwrap());
    let err = refusal("gc[updates=2, max_updates=1]");
    assert!(
        err.message()
            .contains("gc needs max_updates >= updates (2), got 1"),
        "{err}"
    );
}

#[test]
fn normalize_standardises_the_critics_targets_and_reports_raw_units() {
    // The same objectives shifted and scaled: with normalize the critic sees the same
    // targets, so the two runs' losses agree and only the reported units differ.
    let run = |spec: &str, shift: f64, scale: f64| {
        let mut alg = gc(spec);
        for r in 0..8 {
            let ps = problems(8, 8 * r);
            let params = alg.propose(&ps).unwrap();
            let records: Vec<Record> = ps
                .into_iter()
                .zip(params)
                .map(|(problem, parameters)| {
                    let objective = -(parameters.0[0].data[0] as f64) * scale + shift;
                    Record {
                        proposal: 0,
                        problem,
                        parameters,
                        outcome: Ok(Outcome::new(objective)),
                    }
                })
                .collect();
            alg.observe(&records).unwrap();
        }
        alg.diagnostics()
    };
    let spec = "gc[latent=8, blocks=1, min_buffer=16, replay_batch=8, normalize=true]";
    let (a, b) = (run(spec, 0.0, 1.0), run(spec, 50.0, 100.0));
    let ll = |d: &Diagnostics| value(d, "critic_log_likelihood");
    assert!((ll(&a) - ll(&b)).abs() < 1e-3, "{} vs {}", ll(&a), ll(&b));
    let (pa, pb) = (
        value(&a, "predicted_objective"),
        value(&b, "predicted_objective"),
    );
    assert!((pb - (pa * 100.0 + 50.0)).abs() < 0.1 * 100.0, "{pa} {pb}");
    assert!((value(&b, "objective_std") / value(&a, "objective_std") - 100.0).abs() < 1e-3);
    // Without it, the raw targets make the scaled run's likelihood much lower.
    let raw = "gc[latent=8, blocks=1, min_buffer=16, replay_batch=8, normalize=false]";
    assert!(ll(&run(raw, 50.0, 100.0)) < ll(&run(raw, 0.0, 1.0)) - 2.0);
}

#[test]
fn the_unseen_error_and_the_spread_are_measured_once_training_runs() {
    let mut alg = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8]");
    let d = round(&mut alg, 15, 0);
    assert!(d.iter().all(|(n, _)| n != "critic_error_unseen"));
    for r in 0..30 {
        round(&mut alg, 8, 15 + 8 * r);
    }
    let d = alg.diagnostics();
    let error = value(&d, "critic_error_unseen");
    // Objectives lie in [-1, 0]: a finite error of at most that range.
    assert!(error.is_finite() && (0.0..=1.0).contains(&error), "{error}");
    let spread = value(&d, "spread");
    assert!(spread.is_finite() && spread >= 0.0, "{spread}");
}

#[test]
fn the_buffer_cap_in_memory_lowers_its_rows_but_never_below_min_buffer() {
    let config = |spec: &str| Config::from_args(&Gc::signature().parse(spec).unwrap()).unwrap();
    // 1 MiB of 1,024-float rows holds 256 of them.
    assert_eq!(config("gc[buffer_mib=1]").buffer_rows(1024), 256);
    assert_eq!(
        config("gc[buffer_mib=1, min_buffer=300]").buffer_rows(1024),
        300
    );
    assert_eq!(config("gc[buffer_mib=0]").buffer_rows(1 << 20), 100_000);
    assert_eq!(config("gc").buffer_rows(10), 100_000);
}

#[test]
fn gc_paper_carries_the_originals_configuration() {
    let paper = GcPaper::signature().to_string();
    for original in [
        "latent=512",
        "lr=0.0001",
        "min_buffer=1000",
        "max_updates=1.0",
        "log_alpha=-1.0",
        "defaults=false",
        "normalize=false",
        "set_items=0",
        "draw=sample",
        "buffer_mib=0",
        "elites=0",
        "exploit=0.0",
        "explore=0.0",
        "race=false",
    ] {
        assert!(paper.contains(original), "{original} in {paper}");
    }
    let alg = GcPaper::create(
        &GcPaper::signature().parse("gc_paper[latent=8]").unwrap(),
        &domain(),
        0,
    )
    .unwrap();
    assert_eq!(alg.info().spec, "gc_paper[latent=8]");
    assert!(alg.info().description.contains("paper"));
}

#[test]
fn a_minimum_above_the_capacity_is_refused() {
    let err = refusal("gc[min_buffer=10, max_buffer=5]");
    assert!(err.message().contains("would never train"));
}

#[test]
fn log_alpha_sets_the_initial_temperatures_within_the_bounds() {
    let alg = gc("gc[latent=16, blocks=1, log_alpha=-4.5]");
    let values = Vec::<f64>::try_from(alg.log_alpha.to_kind(Kind::Double)).unwrap();
    assert_eq!(
        values,
        vec![-4.5; 3],
        "one per distribution: 2 Betas, 1 Dirichlet"
    );
    let err = refusal("gc[log_alpha=30]");
    assert!(
        err.message()
            .contains("gc's log_alpha must lie in [-50, 20], got 30"),
        "{err}"
    );
}

#[test]
fn a_uniform_sphere_start_learns_a_conditional_direction() {
    // Started about an axis, the Power Spherical's reflection would pass no gradient
    // to the direction and the generator would stay unconditional (spread 0).
    let sphere = opof_sdk::testing::toy_domain(
        vec![ParameterSpace::Sphere { count: 2, dim: 3 }],
        [-1.0, 0.0],
    );
    let spec = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8]";
    let mut alg = Gc::create(&Gc::signature().parse(spec).unwrap(), &sphere, 5).unwrap();
    let first = value(&round(&mut alg, 16, 0), "spread");
    assert!(
        first < 1e-3,
        "after one step it is still nearly unconditional: {first}"
    );
    for r in 0..60 {
        round(&mut alg, 8, 16 + 8 * r);
    }
    let spread = value(&alg.diagnostics(), "spread");
    assert!(spread > 0.01, "{spread}");
}

#[test]
fn two_critics_train_save_and_load_and_the_generator_takes_their_lowest_prediction() {
    let spec = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, critics=2, judge=false]";
    let mut a = gc(spec);
    assert_eq!(a.critics.len(), 2);
    for r in 0..5 {
        round(&mut a, 8, 8 * r);
    }
    // The critics start apart and stay apart: their own random starts.
    let flat = |i: usize| a.critics[i].net.params.flat();
    let apart = (flat(0) - flat(1)).abs().max().double_value(&[]);
    assert!(apart > 1e-3, "{apart}");
    let mut b = gc(spec);
    b.load(&a.save().unwrap()).unwrap();
    assert_eq!(round(&mut a, 8, 40), round(&mut b, 8, 40));
    // One critic's checkpoint does not load into two.
    let one = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, judge=false]");
    assert!(b.load(&one.save().unwrap()).is_err());
    assert!(value(&a.diagnostics(), "predicted_objective").is_finite());
}

#[test]
fn a_judge_trains_beside_the_critic_leaves_the_generator_alone_and_rates_alone() {
    let base = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=0, exploit=0";
    let mut plain = gc(&format!("{base}, judge=false]"));
    let mut judged = gc(&format!("{base}, judge=true]"));
    assert_eq!((plain.critics.len(), judged.critics.len()), (1, 2));
    for r in 0..5 {
        round(&mut plain, 8, 8 * r);
        round(&mut judged, 8, 8 * r);
    }
    // The generator ascends the first critic alone, so it trains as without a judge.
    let gap = (plain.generator.params.flat() - judged.generator.params.flat())
        .abs()
        .max()
        .double_value(&[]);
    assert_eq!(gap, 0.0);
    // The judge trains too, from a start of its own.
    let flat = |i: usize| judged.critics[i].net.params.flat();
    assert!((flat(0) - flat(1)).abs().max().double_value(&[]) > 1e-3);
    // Only the judge rates candidates.
    let ps = problems(4, 0);
    let features = judged.features(ps.iter()).unwrap();
    let candidates = Gc::flatten(&judged.sample(&features, None, Draw::Mean).0, 4);
    let rated = judged
        .rate(&features, None, &candidates.unsqueeze(1))
        .view([4]);
    let own = Gc::criticise(&judged.critics[1].net, &features, None, &candidates).0;
    let first = Gc::criticise(&judged.critics[0].net, &features, None, &candidates).0;
    let diff = |t: &Tensor| (&rated - t.view([4])).abs().max().double_value(&[]);
    assert!(diff(&own) < 1e-5, "{}", diff(&own));
    assert!(diff(&first) > 1e-5);
    assert!(value(&judged.diagnostics(), "judged_objective").is_finite());
    assert!(!plain
        .diagnostics()
        .iter()
        .any(|(n, _)| n == "judged_objective"));
    // A checkpoint keeps the judge.
    let mut b = gc(&format!("{base}, judge=true]"));
    b.load(&judged.save().unwrap()).unwrap();
    assert_eq!(round(&mut judged, 8, 40), round(&mut b, 8, 40));
    // A checkpoint without a judge, written under a spec that names none, says how
    // to restore it.
    plain.spec = judged.spec.clone();
    let err = b.load(&plain.save().unwrap()).unwrap_err().to_string();
    assert!(
        err.contains("holds 1 critic, this gc trains 2 critics") && err.contains("judge=false"),
        "{err}"
    );
}

#[test]
fn average_evaluates_a_moving_average_of_the_generator_and_saves_it() {
    let spec = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, average=0.9]";
    let mut a = gc(spec);
    for r in 0..6 {
        round(&mut a, 8, 8 * r);
    }
    // The average trails the current generator: their means differ.
    let ps = problems(4, 0);
    let features = a.features(ps.iter()).unwrap();
    let current = a.sample(&features, None, Draw::Mean).0[0].copy();
    let averaged = a.sample_with(a.deployed(), &features, None, Draw::Mean).0[0].copy();
    let gap = (current - &averaged).abs().max().double_value(&[]);
    assert!(gap > 1e-6, "{gap}");
    // generate gives the average's means, and a checkpoint keeps it.
    let generated = a.generate(&ps, 0).unwrap();
    let first: Vec<f32> = Vec::try_from(averaged.view([-1])).unwrap();
    assert_eq!(generated[0].0[0].data, first[..2].to_vec());
    let mut b = gc(spec);
    b.load(&a.save().unwrap()).unwrap();
    assert_eq!(b.generate(&ps, 0).unwrap(), generated);
    assert_eq!(round(&mut a, 8, 48), round(&mut b, 8, 48));
    let err = refusal("gc[average=1]");
    assert!(
        err.message()
            .contains("gc's average must lie in [0, 1), got 1"),
        "{err}"
    );
}

#[test]
fn elites_are_the_critics_best_tried_sets_and_generate_picks_among_them() {
    let spec = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4, race=true]";
    let mut a = gc(spec);
    for r in 0..6 {
        round(&mut a, 8, 8 * r);
    }
    assert!(
        a.elites.is_empty(),
        "no refresh before step {}",
        elites::REFRESH_EVERY
    );
    for r in 6..10 {
        round(&mut a, 8, 8 * r);
    }
    let d = a.diagnostics();
    assert_eq!(value(&d, "elites"), 4.0);
    assert!((0.0..=1.0).contains(&value(&d, "elite_share")));
    // Four distinct sets, each one the planner ran.
    let p = a.param_len;
    let sets: Vec<&[f32]> = a.elites.sets.chunks(p).collect();
    let tried = a
        .buffer
        .recent_columns(usize::MAX, a.feature_len..a.feature_len + p);
    for (i, set) in sets.iter().enumerate() {
        assert!(!sets[..i].contains(set), "elite {i} repeats");
        assert!(tried.chunks(p).any(|row| row == *set), "elite {i} untried");
    }
    // generate gives, for each problem, the best rated of the generator's mean and the
    // elites.
    let ps = problems(6, 0);
    let generated = a.generate(&ps, 0).unwrap();
    let features = a.features(ps.iter()).unwrap();
    let mean = Gc::flatten(
        &a.sample_with(a.deployed(), &features, None, Draw::Mean).0,
        6,
    );
    let elites = a.on_device(&a.elites.sets).view([4, p as i64]);
    let candidates = Tensor::cat(
        &[
            mean.unsqueeze(1),
            elites.unsqueeze(0).expand([6, 4, p as i64], false),
        ],
        1,
    );
    // Each elite's rating moves by what its calls measured; the generator's does not.
    let mut moved = vec![0.0f32];
    moved.extend_from_slice(&a.elites.correction);
    let rating = a.rate(&features, None, &candidates) + Tensor::from_slice(&moved).unsqueeze(0);
    let best = Vec::<i64>::try_from(rating.argmax(1, false)).unwrap();
    for (b, g) in generated.iter().enumerate() {
        let want = Vec::<f32>::try_from(candidates.get(b as i64).get(best[b])).unwrap();
        let got = flat_values(&g.0);
        assert_eq!(got, want, "problem {b}");
    }
    // The exploiting calls ran elites, and counted their objectives to them; an elite
    // with calls has its rating moved.
    let runs: u64 = a.elites.runs.iter().map(|r| r.0).sum();
    assert!(runs > 0, "{:?}", a.elites.runs);
    let before = a.elites.runs[0];
    let first = a.elites.sets[..p].to_vec();
    a.elites.count(&first, 0.5);
    assert_eq!(a.elites.runs[0], (before.0 + 1, before.1 + 0.5));
    a.elites.runs[0] = before;
    // A checkpoint keeps them.
    let mut b = gc(spec);
    b.load(&a.save().unwrap()).unwrap();
    assert_eq!(b.elites, a.elites);
    assert_eq!(b.generate(&ps, 0).unwrap(), generated);
    assert_eq!(round(&mut a, 8, 80), round(&mut b, 8, 80));
}

#[test]
fn a_refresh_keeps_what_the_race_measured_of_each_elite() {
    let mut a = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4, race=true]");
    for r in 0..10 {
        round(&mut a, 8, 8 * r);
    }
    assert_eq!(a.elites.len(), 4);
    let p = a.param_len;
    let set = |a: &Gc, i: usize| a.elites.sets[i * p..(i + 1) * p].to_vec();
    // The best rated elite measured far below the critics' prediction, the next one
    // above it; both also ran as training calls that the buffer holds (results with no
    // tally of their own).
    let (worst, good) = (set(&a, 0), set(&a, 1));
    a.elites.runs[0] = (30, -30.0 * 10.0);
    a.elites.runs[1] = (5, 50.0);
    let features = flat_values(&problems(1, 0)[0].features);
    for row in [&worst, &good] {
        a.buffer.push(&features, row, -0.5);
    }
    a.counters.steps = a.counters.steps.next_multiple_of(elites::REFRESH_EVERY);
    a.refresh_elites();
    assert_eq!(a.elites.len(), 4);
    let at = |a: &Gc, row: &[f32]| a.elites.sets.chunks(p).position(|e| e == row);
    // Its calls' residuals rate the measured set out; its results in the buffer do not
    // bring it back with its tally lost.
    assert_eq!(at(&a, &worst), None, "{:?}", a.elites.runs);
    // A set kept keeps what its calls measured.
    let kept = at(&a, &good).expect("the set measured above its rating stays");
    assert_eq!(a.elites.runs[kept], (5, 50.0));
}

#[test]
fn debias_starts_a_sets_rating_from_the_critics_measured_optimism() {
    let spec =
        "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4, race=true, debias=true]";
    let mut a = gc(spec);
    for r in 0..10 {
        round(&mut a, 8, 8 * r);
    }
    assert_eq!(a.elites.len(), 4);
    // The generator's own calls left residuals too.
    assert!(a.elites.generator.0 > 0, "{:?}", a.elites.generator);
    // A measured optimism of -0.5: a kept set moves from it to its calls' mean.
    a.elites.fresh = (100, -50.0);
    a.counters.steps = a.counters.steps.next_multiple_of(elites::REFRESH_EVERY);
    a.refresh_elites();
    assert_eq!(
        a.elites.fresh,
        (100, -50.0),
        "the tally outlasts the refresh"
    );
    for (runs, moved) in a.elites.runs.iter().zip(&a.elites.correction) {
        let want = (runs.1 - 0.5 * 10.0) / (runs.0 as f64 + 10.0);
        assert!((f64::from(*moved) - want).abs() < 1e-6, "{runs:?}: {moved}");
    }
    assert_eq!(value(&a.diagnostics(), "race_prior"), -0.5);
    // The pick moves the generator's output by its calls' mean residual: far above
    // the elites', every problem gets it; far below, an elite.
    let p = a.param_len;
    let ps = problems(6, 0);
    let is_elite = |a: &Gc, g: &Parameters| {
        let g = flat_values(&g.0);
        a.elites.sets.chunks(p).any(|e| e == g.as_slice())
    };
    a.elites.generator = (100, 1e3);
    assert_eq!(value(&a.diagnostics(), "generator_correction"), 1e3);
    let generated = a.generate(&ps, 0).unwrap();
    assert!(generated.iter().all(|g| !is_elite(&a, g)));
    a.elites.generator = (100, -1e3);
    let generated = a.generate(&ps, 0).unwrap();
    assert!(generated.iter().all(|g| is_elite(&a, g)));
    // It corrects the race: refused without it.
    let err = refusal("gc[race=false, debias=true]").to_string();
    assert!(err.contains("debias corrects the race"), "{err}");
}

#[test]
fn measured_deploy_runs_each_answer_in_turn_and_gives_the_best_measured() {
    // The race on the exploit calls (no held-out problems).
    let spec = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4, exploit=1, deploy=measured, holdout=0]";
    let mut a = gc(spec);
    for r in 0..10 {
        round(&mut a, 8, 8 * r);
    }
    assert_eq!(a.elites.len(), 4);
    // Once there are elites, the exploit calls run the generator, the pick and each
    // elite in turn; every result came back and was counted.
    let p = a.param_len;
    assert!(a.measured.awaited().is_empty(), "every result counted");
    let ps = problems(6, 1000);
    let params = a.propose(&ps).unwrap();
    let flat = |x: &Parameters| flat_values(&x.0);
    let answers = a.measured.awaited();
    assert_eq!(answers.len(), 6, "{answers:?}");
    for (k, (x, (set, answer))) in params.iter().zip(answers).enumerate() {
        assert_eq!(flat(x), *set, "call {k}");
        if let measured::Answer::Elite(elite) = answer {
            assert_eq!(flat(x), *elite, "call {k} runs its elite");
            assert!(a.elites.sets.chunks(p).any(|e| e == elite.as_slice()));
        }
    }
    let kinds: Vec<u8> = answers
        .iter()
        .map(|(_, a)| match a {
            measured::Answer::Generator => 0,
            measured::Answer::Pick => 1,
            measured::Answer::Elite(_) => 2,
        })
        .collect();
    let turn = kinds.iter().position(|&k| k == 0).unwrap();
    assert_eq!(
        &kinds[turn..(turn + 6).min(6)],
        &[0, 1, 2, 2, 2, 2][..6 - turn]
    );
    // An elite measured best on enough calls is given for every problem.
    let elite = a.elites.sets[2 * p..3 * p].to_vec();
    for _ in 0..measured::MIN_CALLS as usize {
        a.measured
            .hand_out(elite.clone(), measured::Answer::Elite(elite.clone()));
        a.measured.count(&elite, 10.0);
    }
    let generated = a.generate(&problems(5, 0), 0).unwrap();
    assert!(generated.iter().all(|g| flat(g) == elite));
    let d = a.diagnostics();
    assert_eq!(value(&d, "deployed"), 2.0);
    // Its mean: the thirty calls of 10 and what its training calls scored before.
    let (best, mean) = a.measured.best(&a.elites.sets, p).unwrap();
    assert_eq!(best, measured::Answer::Elite(elite.clone()));
    assert!(mean > 5.0 && mean <= 10.0, "{mean}");
    assert_eq!(value(&d, "deployed_objective"), mean);
    // A checkpoint keeps the tallies.
    let mut b = gc(spec);
    b.load(&a.save().unwrap()).unwrap();
    assert_eq!(b.measured, a.measured);
    assert_eq!(b.generate(&problems(5, 0), 0).unwrap(), generated);
    // A tried set measured better still stays an elite through the refreshes, whatever
    // the critics rate higher, and is given.
    let tried = a
        .buffer
        .recent_columns(usize::MAX, a.feature_len..a.feature_len + p);
    let outsider = (tried.chunks(p))
        .find(|row| !a.elites.sets.chunks(p).any(|e| e == *row))
        .expect("a tried set that is not an elite")
        .to_vec();
    for _ in 0..measured::MIN_CALLS as usize {
        a.measured
            .hand_out(outsider.clone(), measured::Answer::Elite(outsider.clone()));
        a.measured.count(&outsider, 20.0);
    }
    assert_eq!(a.measured.incumbent(), Some(outsider.as_slice()));
    a.counters.steps = a.counters.steps.next_multiple_of(elites::REFRESH_EVERY);
    a.refresh_elites();
    assert_eq!(a.elites.len(), 4);
    assert!(a.elites.sets.chunks(p).any(|e| e == outsider.as_slice()));
    let generated = a.generate(&problems(5, 0), 0).unwrap();
    assert!(generated.iter().all(|g| flat(g) == outsider));
}

#[test]
fn holdout_keeps_a_share_of_problems_out_of_training_and_races_the_answers_on_them() {
    // Problems whose features differ (0 or 1 as before, moved by a thousandth each).
    let distinct = |n: u64, offset: u64| -> Vec<Problem> {
        let mut ps = problems(n as usize, offset);
        for p in &mut ps {
            p.features[0].data[0] += (p.id % 500) as f32 * 1e-3;
        }
        ps
    };
    let spec = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4, exploit=0.5, holdout=0.3, deploy=measured]";
    let mut a = gc(spec);
    for r in 0..50 {
        round_on(&mut a, distinct(8, 8 * r), 8 * r);
    }
    let all = distinct(400, 0);
    let held: Vec<bool> = (all.iter())
        .map(|p| a.held_out(&flat_values(&p.features)))
        .collect();
    let n_held = held.iter().filter(|&&h| h).count() as u64;
    assert!((80..=160).contains(&n_held), "{n_held} of 400 held out");
    // Held-out results reach the race alone: the buffer holds the others.
    assert_eq!(a.counters.held_out, n_held);
    assert_eq!(a.counters.results, 400 - n_held);
    assert_eq!(a.buffer.len() as u64, 400 - n_held);
    assert_eq!(value(&a.diagnostics(), "held_out"), n_held as f64);
    // A problem met again is held out again, and only held-out problems race.
    let again = distinct(40, 0);
    a.propose(&again).unwrap();
    let raced = a.measured.awaited().len();
    assert_eq!(raced, held[..40].iter().filter(|&&h| h).count());
    // Without a holdout share nothing is held out.
    let b = gc("gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, deploy=measured]");
    assert!(all.iter().all(|p| !b.held_out(&flat_values(&p.features))));
    // A share outside [0, 1) is refused.
    for bad in ["1.0", "-0.1"] {
        let err = refusal(&format!("gc[holdout={bad}]"));
        assert!(err.to_string().contains("holdout"), "{err}");
    }
}

#[test]
fn measured_deploy_keeps_the_planners_defaults_among_the_elites_and_races_them() {
    let (with, known) = domain_with_defaults();
    let create = |spec: &str| Gc::create(&Gc::signature().parse(spec).unwrap(), &with, 5).unwrap();
    let spec =
        "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4, exploit=1, holdout=0";
    let mut measured = create(&format!("{spec}, deploy=measured]"));
    let mut picked = create(&format!("{spec}, deploy=pick]"));
    for r in 0..10 {
        round(&mut measured, 8, 8 * r);
        round(&mut picked, 8, 8 * r);
    }
    let p = measured.param_len;
    let has = |a: &Gc| a.elites.sets.chunks(p).any(|e| e == known.as_slice());
    assert_eq!(measured.elites.len(), 4);
    assert!(has(&measured), "the defaults stand among the elites");
    // Only the critics rate the elites of deploy=pick: the defaults, never run as they
    // are (training calls sample around them), are not among them.
    assert!(!has(&picked));
    // Measured best on enough calls, the defaults are given for every problem.
    for _ in 0..measured::MIN_CALLS as usize {
        (measured.measured).hand_out(known.clone(), measured::Answer::Elite(known.clone()));
        measured.measured.count(&known, 10.0);
    }
    let generated = measured.generate(&problems(5, 0), 0).unwrap();
    assert!(generated.iter().all(|g| flat_values(&g.0) == known));
}

#[test]
fn keep_defaults_keeps_the_planners_defaults_among_the_raced_elites_of_the_pick() {
    let (with, known) = domain_with_defaults();
    let spec = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4, exploit=1, keep_defaults=true]";
    let mut alg = Gc::create(&Gc::signature().parse(spec).unwrap(), &with, 5).unwrap();
    // Without declared defaults the option keeps nothing: every elite is a tried set.
    let mut without = gc(spec);
    for r in 0..10 {
        round(&mut alg, 8, 8 * r);
        round(&mut without, 8, 8 * r);
    }
    let p = alg.param_len;
    let has = |a: &Gc| a.elites.sets.chunks(p).any(|e| e == known.as_slice());
    assert_eq!(alg.elites.len(), 4);
    assert!(has(&alg), "the defaults stand among the elites");
    assert_eq!(without.elites.len(), 4);
    assert_eq!(without.defaults_to_race(), None);
    // The pick runs the defaults until the race has counted ten of their calls.
    assert_eq!(alg.defaults_to_race(), Some(known.clone()));
    let proposed = alg.propose(&problems(4, 200)).unwrap();
    assert!(proposed.iter().all(|g| flat_values(&g.0) == known));
    // Raced as any elite: calls that scored far above the critics' predictions carry
    // the defaults through the next refresh and win the pick on every problem.
    assert!(alg.elites.tracks(&known));
    for _ in 0..30 {
        alg.elites.count(&known, 50.0);
    }
    assert_eq!(alg.defaults_to_race(), None);
    let steps = alg.counters.steps;
    for r in 10..20 {
        round(&mut alg, 8, 8 * r);
    }
    assert!(
        alg.counters.steps >= steps + elites::REFRESH_EVERY,
        "a refresh ran"
    );
    assert!(has(&alg));
    // Standing in the last place, the defaults are still the set rated best.
    assert_eq!(alg.elites.best(), Some(known.as_slice()));
    assert_ne!(
        &alg.elites.sets[..p],
        known.as_slice(),
        "not in the first place"
    );
    let generated = alg.generate(&problems(5, 0), 0).unwrap();
    assert!(generated.iter().all(|g| flat_values(&g.0) == known));
    // Deployed as the one elite for every problem, the best rated is the one given.
    alg.config.deploy = crate::config::Deploy::Elite;
    let generated = alg.generate(&problems(5, 0), 0).unwrap();
    assert!(generated.iter().all(|g| flat_values(&g.0) == known));
}

#[test]
fn challengers_drawn_near_the_best_elite_step_from_it_in_the_unit_cube() {
    let (with, best) = domain_with_defaults();
    let spaces = &with.parameters;
    let draw = |near: f64| ChallengerDraw {
        seed: 5,
        spaces,
        best: Some(&best),
        near,
        radius: 0.05,
    };
    let near = draw(1.0);
    let uniform = draw(0.0);
    let distance = |draw: &ChallengerDraw, n: u64| -> f64 {
        let set = draw.draw(n).unwrap();
        row_parameters(spaces, &set)
            .unwrap()
            .validate(spaces)
            .unwrap();
        // The two interval values, against the best elite's.
        (0..2).map(|i| (set[i] - best[i]).abs() as f64).sum::<f64>() / 2.0
    };
    let mean = |draw: &ChallengerDraw| (0..200).map(|n| distance(draw, n)).sum::<f64>() / 200.0;
    // A normal step of 0.05 moves each value by 0.04 on average; a uniform draw by
    // about 0.35 from 0.2 and 0.9.
    let (close, far) = (mean(&near), mean(&uniform));
    assert!((0.025..0.055).contains(&close), "{close}");
    assert!(far > 0.25, "{far}");
    // Before the first refresh there is no elite to draw near: the same uniform draws.
    let none = ChallengerDraw {
        best: None,
        ..draw(1.0)
    };
    assert!((0..20).all(|n| none.draw(n).unwrap() == uniform.draw(n).unwrap()));
    // A share of the draws near it, the others the very draws of the uniform share:
    // the choice does not move the challengers' own stream.
    let half = draw(0.5);
    let mut nearby = 0;
    for n in 0..200 {
        let set = half.draw(n).unwrap();
        if set == near.draw(n).unwrap() {
            nearby += 1;
        } else {
            assert_eq!(set, uniform.draw(n).unwrap(), "challenger {n}");
        }
    }
    assert!((70..=130).contains(&nearby), "{nearby}");
    assert_eq!(reflect_into_unit(-0.25), 0.25);
    assert_eq!(reflect_into_unit(1.25), 0.75);
    assert_eq!(reflect_into_unit(0.5), 0.5);
}

#[test]
fn explore_near_and_explore_radius_are_checked() {
    for bad in [
        "gc[explore_near=1.5]",
        "gc[explore_near=-0.1]",
        "gc[explore_radius=0]",
    ] {
        let err = refusal(bad);
        assert!(err.message().contains("explore_near is a share"), "{err}");
    }
}

#[test]
fn training_calls_are_shared_between_samples_picks_and_challengers_as_asked() {
    let roles = |spec: &str| -> Vec<Role> {
        let alg = gc(spec);
        (0..1000).map(|k| alg.role(k)).collect()
    };
    let share = |roles: &[Role], role: Role| {
        roles.iter().filter(|r| **r == role).count() as f64 / roles.len() as f64
    };
    let mixed = roles("gc[exploit=0.5, explore=0.25]");
    assert!((share(&mixed, Role::Exploit) - 0.5).abs() < 0.01);
    assert!((share(&mixed, Role::Explore) - 0.25).abs() < 0.01);
    // Spread evenly: no four calls in a row without a sample or a pick.
    assert!(mixed
        .windows(4)
        .all(|w| w.iter().any(|r| *r != Role::Explore)));
    assert!(roles("gc[exploit=0, explore=0]")
        .iter()
        .all(|r| *r == Role::Sample));
    assert!(roles("gc[exploit=1, explore=0]")
        .iter()
        .all(|r| *r == Role::Exploit));
    for bad in ["gc[exploit=1.5]", "gc[exploit=0.8, explore=0.3]"] {
        let err = refusal(bad);
        assert!(
            err.message().contains("are shares of the training calls"),
            "{err}"
        );
    }
}

#[test]
fn challengers_are_uniform_sets_each_raced_on_its_calls_and_counted() {
    let mut alg = gc("gc[latent=16, blocks=1, min_buffer=1, replay_batch=8, explore=0.5, exploit=0, explore_calls=3, race=true]");
    for r in 0..4 {
        round(&mut alg, 8, 8 * r);
    }
    // 32 calls, about half of them challengers' in runs of 3: all but the last raced,
    // each with its calls' residuals (the critics train from the first result on).
    let explored = (0..32).filter(|&k| alg.role(k) == Role::Explore).count() as u64;
    assert!((14..=18).contains(&explored), "{explored}");
    let e = &alg.elites;
    assert_eq!(e.challengers, explored.div_ceil(3));
    assert_eq!(e.raced.len() as u64, e.challengers - 1);
    for (set, runs) in &e.raced {
        assert_eq!(runs.0, 3, "each raced on its calls");
        let params = alg
            .to_parameters(&alg.on_device(set).view([1, -1]), 1)
            .unwrap();
        params[0].validate(&domain().parameters).unwrap();
    }
    let sets: Vec<&Vec<f32>> = e.raced.iter().map(|(s, _)| s).collect();
    assert!(sets.windows(2).all(|w| w[0] != w[1]), "each its own draw");
    // The buffer holds the challengers' calls: each raced set three times.
    let tried = alg
        .buffer
        .recent_columns(usize::MAX, alg.feature_len..alg.feature_len + alg.param_len);
    for set in sets {
        assert_eq!(
            tried.chunks(alg.param_len).filter(|row| row == set).count(),
            3
        );
    }
}

/// The GPU check (`scripts/check-gpu.sh` runs it on a machine with a GPU): the same
/// seed gives the same first steps on the GPU as on the CPU, to float tolerance.
#[test]
#[ignore = "needs a GPU and the CUDA libtorch: scripts/check-gpu.sh"]
fn the_first_steps_on_the_gpu_are_the_cpus() {
    let spec = |device: &str| {
        format!("gc[latent=64, blocks=1, min_buffer=16, replay_batch=8, device={device}]")
    };
    let (mut cpu, mut gpu) = (gc(&spec("cpu")), gc(&spec("cuda")));
    for r in 0..4 {
        let (a, b) = (round(&mut cpu, 8, 8 * r), round(&mut gpu, 8, 8 * r));
        for name in ["critic_log_likelihood", "predicted_objective", "entropy"] {
            let (x, y) = (value(&a, name), value(&b, name));
            println!("round {r} {name}: cpu {x:.6} gpu {y:.6}");
            if x.is_finite() || y.is_finite() {
                assert!(
                    (x - y).abs() <= 1e-3 * (1.0 + x.abs()),
                    "{name}: {x} vs {y}"
                );
            }
        }
    }
}

/// Trains `spec` on results where the first interval value below 0.5 scores +1 or −3
/// in turn (mean −1, a standard deviation of 2) and above it −0.5 with little noise;
/// returns the critic's mean prediction, in the objective's units, over the noisy half.
fn noisy_half_prediction(spec: &str) -> f64 {
    let mut alg = gc(spec);
    let third = 1.0 / 3.0;
    for k in 0..400u64 {
        let p = ((k as f64 * 0.618_034) % 1.0) as f32;
        let objective = if p < 0.5 {
            if k % 2 == 0 {
                1.0
            } else {
                -3.0
            }
        } else {
            -0.5 + 0.01 * ((k % 3) as f64 - 1.0)
        };
        let record = Record {
            proposal: k,
            problem: problems(1, k).remove(0),
            parameters: Parameters(vec![
                SdkTensor::vector(vec![p, 0.5]),
                SdkTensor::vector(vec![third; 3]),
            ]),
            outcome: Ok(Outcome::new(objective)),
        };
        alg.observe(&[record]).unwrap();
    }
    let ps = problems(20, 0);
    let features = alg.features(ps.iter()).unwrap();
    let rows: Vec<f32> = (0..20)
        .flat_map(|i| [0.025 * i as f32, 0.5, third, third, third])
        .collect();
    let params = alg.on_device(&rows).view([20, 5]);
    let (loc, _) = Gc::criticise(&alg.critics[0].net, &features, None, &params);
    let (mean, scale) = alg.standardisation();
    loc.mean(Kind::Float).double_value(&[]) * scale + mean
}

#[test]
fn nll_beta_fits_the_mean_where_the_objective_is_noisy() {
    let spec = |beta: f64| {
        format!(
            "gc[latent=16, blocks=1, min_buffer=32, replay_batch=32, elites=0, exploit=0, judge=false, updates=2, nll_beta={beta}]"
        )
    };
    let error = |beta: f64| (noisy_half_prediction(&spec(beta)) + 1.0).abs();
    let (plain, weighted) = (error(0.0), error(0.5));
    assert!(weighted < plain, "β-NLL {weighted} against NLL {plain}");
    // Out of range is refused, in a line that says what the value means.
    let err = refusal("gc[nll_beta=2]").to_string();
    assert!(err.contains("nll_beta must lie in [0, 1]"), "{err}");
}

#[test]
fn pick_trust_weighs_each_problems_rating_against_the_rating_over_the_newest_problems() {
    let base = "gc[latent=16, blocks=1, min_buffer=16, replay_batch=8, elites=4";
    let mut a = gc(&format!("{base}]"));
    for r in 0..10 {
        round(&mut a, 8, 8 * r);
    }
    let p = a.param_len as i64;
    let ps = problems(6, 0);
    let features = a.features(ps.iter()).unwrap();
    // The same candidate where the generator's output would be, for every problem: at
    // pick_trust=0 every problem then gets the same answer.
    let generated = a
        .on_device(&a.elites.sets[..p as usize])
        .unsqueeze(0)
        .expand([6, p], false)
        * 0.5
        + 0.25;
    let elites = a.on_device(&a.elites.sets).view([4, p]);
    let candidates = Tensor::cat(
        &[
            generated.unsqueeze(1),
            elites.unsqueeze(0).expand([6, 4, p], false),
        ],
        1,
    );
    let reference = a.buffer.recent_columns(elites::REFERENCE, 0..a.feature_len);
    let reference = a
        .on_device(&reference)
        .view([elites::REFERENCE as i64, a.feature_len as i64]);
    let over = |c: &Tensor| -> Tensor {
        let all = c
            .reshape([1, 5 * 6, p])
            .expand([elites::REFERENCE as i64, 5 * 6, p], false);
        a.rate(&reference, None, &all)
            .mean_dim([0].as_slice(), false, Kind::Float)
            .view([6, 5])
    };
    let own = a.rate(&features, None, &candidates);
    let across = over(&candidates);
    for trust in [0.0, 0.5, 1.0] {
        a.config.pick_trust = trust;
        let (chosen, _) = a.pick(&features, &generated);
        let best = Vec::<i64>::try_from((&own * trust + &across * (1.0 - trust)).argmax(1, false))
            .unwrap();
        for (b, &k) in best.iter().enumerate() {
            let want = candidates.get(b as i64).get(k);
            let got = chosen.get(b as i64);
            assert!(got.equal(&want), "trust {trust}, problem {b}");
        }
        if trust == 0.0 {
            assert!(best.iter().all(|&k| k == best[0]), "{best:?}");
        }
    }
    // A checkpoint evaluates under another pick_trust and resumes without the race
    // (neither changes the state); pick_trust out of [0, 1] is refused.
    let mut b = gc(&format!("{base}, pick_trust=0.5]"));
    b.load(&a.save().unwrap()).unwrap();
    gc(&format!("{base}, race=false]"))
        .load(&a.save().unwrap())
        .unwrap();
    let err = refusal("gc[pick_trust=1.5]").to_string();
    assert!(err.contains("pick_trust must lie in [0, 1]"), "{err}");
}
