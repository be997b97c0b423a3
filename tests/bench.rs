//! `opof-host bench --quick`: the paper's table at 1% of its budgets, with the paper's
//! figures beside ours, one plot per domain, reuse of finished runs, and a failing pair
//! reported in the table without losing the others.

mod support;

use support::{arg, fails, json, ok};

#[test]
fn quick_bench_writes_the_table_and_reuses_finished_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let args = [
        "bench",
        "--quick",
        "--domain",
        "RandomWalk2D[5]",
        "--domain",
        "Maze2D[5]",
        "--algo",
        "random[batch=20]",
        "--algo",
        "smac",
        "--workers",
        "1",
        "--out",
        arg(&out),
    ];
    let printed = ok(&args);
    let table = std::fs::read_to_string(out.join("bench.md")).unwrap();
    assert!(printed.starts_with(&table), "{printed}");
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| ")).collect();
    assert_eq!(rows.len(), 5, "{table}");
    // The paper's SMAC figures (Table 2) and budgets: 1% of 200K and of 150K calls.
    assert!(
        rows[2].starts_with("| RandomWalk2D[5] | smac | -0.905 | -0."),
        "{}",
        rows[2]
    );
    assert!(rows[2].contains("| 2000 | 1 |"), "{}", rows[2]);
    assert!(
        rows[4].starts_with("| Maze2D[5] | smac | -0.524 | -0."),
        "{}",
        rows[4]
    );
    assert!(rows[4].contains("| 1500 | 1 |"), "{}", rows[4]);
    // No published figure for random search.
    assert!(
        rows[1].starts_with("| RandomWalk2D[5] | random[batch=20] | — | -0."),
        "{}",
        rows[1]
    );
    for plot in ["RandomWalk2D_5", "Maze2D_5"] {
        assert!(out.join(format!("plots/{plot}.png")).is_file());
        assert!(table.contains(&format!("(plots/{plot}.png)")));
    }
    let first = json(&out.join("bench.json"));
    let rows = first.as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for row in rows {
        let ours = row["ours"].as_f64().unwrap();
        assert!((-1.0..0.0).contains(&ours), "{row}");
        let summary =
            json(&std::path::Path::new(row["run"].as_str().unwrap()).join("summary.json"));
        let objectives = support::objectives(&summary);
        // The mean of the evaluations after training started (at most the last five).
        let trained = &objectives[1..];
        let tail = &trained[trained.len().saturating_sub(5)..];
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        assert!((mean - ours).abs() < 1e-12, "{row}");
    }

    // Again: every run is finished, so nothing is trained and the table is the same.
    ok(&args);
    assert_eq!(json(&out.join("bench.json")), first);
}

#[test]
fn a_failing_pair_is_reported_and_the_others_kept() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let line = fails(&[
        "bench",
        "--scale",
        "0.005",
        "--domain",
        "Maze2D[5]",
        "--algo",
        "random",
        "--algo",
        "tpe",
        "--workers",
        "1",
        "--out",
        arg(&out),
    ]);
    assert!(line.contains("1 of 2 bench runs failed"), "{line}");
    let table = std::fs::read_to_string(out.join("bench.md")).unwrap();
    assert!(table.contains("| Maze2D[5] | random | — | -0."), "{table}");
    assert!(table.contains("failed: unknown algorithm 'tpe'"), "{table}");
    let line = fails(&["bench", "--scale", "0", "--out", arg(&out)]);
    assert!(
        line.contains("--scale must be a positive fraction"),
        "{line}"
    );
}

#[test]
fn the_bench_says_which_runs_had_failed_calls_and_why() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    // 0.1 % of the default 100,000 calls: 100, every fifth of which fails.
    let printed = ok(&[
        "bench",
        "--scale",
        "0.001",
        "--domain",
        "Faulty[every=5]",
        "--algo",
        "random",
        "--workers",
        "1",
        "--out",
        arg(&out),
    ]);
    assert!(
        printed.contains("20 of 100 training calls failed; of the first"),
        "{printed}"
    );
    assert!(printed.contains("× panicked while planning"), "{printed}");
}

#[test]
fn seeds_give_a_mean_with_its_interval_and_one_band_per_algorithm() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let args = [
        "bench",
        "--quick",
        "--domain",
        "RandomWalk2D[5]",
        "--algo",
        "random[batch=20]",
        "--algo",
        "smac",
        "--seeds",
        "3",
        "--seed",
        "4",
        "--workers",
        "1",
        "--out",
        arg(&out),
    ];
    ok(&args);
    let first = json(&out.join("bench.json"));
    for row in first.as_array().unwrap() {
        let seeds = row["seeds"].as_array().unwrap();
        let seed_numbers: Vec<u64> = seeds.iter().map(|s| s["seed"].as_u64().unwrap()).collect();
        assert_eq!(seed_numbers, [4, 5, 6]);
        let ours: Vec<f64> = seeds.iter().map(|s| s["ours"].as_f64().unwrap()).collect();
        let mean = ours.iter().sum::<f64>() / 3.0;
        assert!(
            (row["ours"].as_f64().unwrap() - mean).abs() < 1e-12,
            "{row}"
        );
        // Student's t with 2 degrees of freedom.
        let sd = (ours.iter().map(|o| (o - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
        let half = 4.303 * sd / 3f64.sqrt();
        assert!(
            (row["interval"].as_f64().unwrap() - half).abs() < 1e-12,
            "{row}"
        );
        // Each seed its own run, with its own seed.
        for s in seeds {
            let run = std::path::Path::new(s["run"].as_str().unwrap());
            assert!(
                run.ends_with(format!("{}-seed{}", run_stem(row), s["seed"])),
                "{}",
                run.display()
            );
            assert_eq!(json(&run.join("config.json"))["seed"], s["seed"]);
        }
    }
    let table = std::fs::read_to_string(out.join("bench.md")).unwrap();
    assert!(table.contains("seeds 4 to 6"), "{table}");
    let smac = table
        .lines()
        .find(|l| l.starts_with("| RandomWalk2D[5] | smac |"))
        .unwrap();
    let cells: Vec<&str> = smac.split('|').map(str::trim).collect();
    assert!(cells[5].parse::<f64>().is_ok() && cells[6] == "3", "{smac}");
    assert!(out.join("plots/RandomWalk2D_5.png").is_file());
    // Again: every seed's run is reused.
    ok(&args);
    assert_eq!(json(&out.join("bench.json")), first);
    let line = fails(&["bench", "--seeds", "0", "--out", arg(&out)]);
    assert!(line.contains("--seeds must be between 1 and"), "{line}");
}

/// `DOMAIN-ALGORITHM` of a row's run directories, as the bench names them.
fn run_stem(row: &serde_json::Value) -> String {
    let first = std::path::Path::new(row["run"].as_str().unwrap());
    let name = first.file_name().unwrap().to_str().unwrap();
    name.rsplit_once("-seed")
        .map_or(name, |(stem, _)| stem)
        .to_string()
}
