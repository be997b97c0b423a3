//! `list`, `probe` and library arguments, through the real binary and plugins.

mod support;

use support::{arg, command, fails, library, ok, output};

#[test]
fn list_shows_both_domains_and_random_search_with_their_libraries() {
    let text = ok(&["list"]);
    assert!(
        text.contains(
            "RandomWalk2D[size, bounce=false, count=1000, data_seed=0, data=none, original=none]"
        ),
        "{text}"
    );
    assert!(
        text.contains("Maze2D[size, pool=0, count=1000, data_seed=0, data=none, original=none]"),
        "{text}"
    );
    assert!(text.contains("random[batch=50]"), "{text}");
    let listing: serde_json::Value = serde_json::from_str(&ok(&["list", "--json"])).unwrap();
    let find = |kind: &str, name: &str| {
        listing[kind]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["name"] == name)
            .cloned()
            .unwrap_or_else(|| panic!("{name} missing"))
    };
    let rw = find("domains", "RandomWalk2D");
    assert_eq!(rw["plugin"], "opof-grid2d");
    assert_eq!(rw["default"], "RandomWalk2D[5]");
    assert!(rw["library"]
        .as_str()
        .unwrap()
        .ends_with(library("grid2d").file_name().unwrap().to_str().unwrap()));
    assert_eq!(find("domains", "Maze2D")["plugin"], "opof-grid2d");
    assert_eq!(find("algorithms", "random")["plugin"], "opof-random");
    // The test fixtures beside the plugins are listed only with --all.
    assert!(
        !text.contains("Bowl[") && !text.contains("old_sdk"),
        "{text}"
    );
    assert!(
        listing["skipped"].as_array().unwrap().is_empty(),
        "{listing}"
    );
    let listing: serde_json::Value =
        serde_json::from_str(&ok(&["list", "--json", "--all"])).unwrap();
    assert!(listing["domains"]
        .as_array()
        .unwrap()
        .iter()
        .any(|d| d["name"] == "Bowl"));
    // The fixture built against another SDK is reported, not loaded.
    let skipped = listing["skipped"].as_array().unwrap();
    assert!(skipped
        .iter()
        .any(|s| s["library"].as_str().unwrap().contains("old_sdk")
            && s["error"]
                .as_str()
                .unwrap()
                .contains("built against opof-sdk 0.0.1")));
}

#[test]
fn probe_reports_throughput_and_objective_statistics() {
    for (domain, low, high) in [("RandomWalk2D[5]", -1.0, -0.8), ("Maze2D[5]", -0.8, -0.4)] {
        let out = ok(&[
            "probe",
            "--domain",
            domain,
            "--calls",
            "2000",
            "--workers",
            "2",
            "--seed",
            "3",
            "--json",
        ]);
        let report: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(report["domain"], domain);
        assert_eq!(report["calls"], 2000);
        for key in [
            "wall_s",
            "cpu_s",
            "calls_per_s",
            "calls_per_cpu_s",
            "objective_stderr",
        ] {
            assert!(report[key].as_f64().unwrap() > 0.0, "{key}: {out}");
        }
        let mean = report["objective_mean"].as_f64().unwrap();
        assert!((low..high).contains(&mean), "{domain}: {mean}");
    }
    let text = ok(&[
        "probe",
        "--domain",
        "Maze2D[5]",
        "--calls",
        "100",
        "--workers",
        "1",
    ]);
    assert!(
        text.starts_with("Maze2D[5]: 100 calls with uniform parameters on 1 worker(s)"),
        "{text}"
    );
}

#[test]
fn a_library_path_names_its_default_and_path_colon_spec_names_one_entry() {
    let lib = library("grid2d");
    let report = |domain: &str| -> serde_json::Value {
        serde_json::from_str(&ok(&[
            "probe", "--domain", domain, "--calls", "50", "--json",
        ]))
        .unwrap()
    };
    assert_eq!(report(arg(&lib))["domain"], "RandomWalk2D[5]");
    assert_eq!(
        report(&format!("{}:Maze2D[7]", arg(&lib)))["domain"],
        "Maze2D[7]"
    );
    let err = fails(&["probe", "--domain", &format!("{}:Nope[1]", arg(&lib))]);
    assert!(
        err.contains("plugin opof-grid2d has no domain 'Nope'"),
        "{err}"
    );
}

#[test]
fn bare_library_file_names_are_looked_up_from_any_directory() {
    // `libgrid2d.so` finds libopof_grid2d.so among the plugins found; a file of that
    // name in the current directory is taken from there (not from the loader's path).
    let elsewhere = tempfile::tempdir().unwrap();
    let (prefix, suffix) = (std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    let short = format!("{prefix}grid2d{suffix}");
    let probe = |domain: &str| {
        let mut command = command(&["probe", "--domain", domain, "--calls", "50", "--json"]);
        command.current_dir(elsewhere.path());
        let out = output(command);
        assert!(out.success, "{domain}: {}", out.stderr);
        serde_json::from_str::<serde_json::Value>(&out.stdout).unwrap()
    };
    assert_eq!(probe(&short)["domain"], "RandomWalk2D[5]");
    assert_eq!(probe(&format!("{short}:Maze2D[7]"))["domain"], "Maze2D[7]");
    let long = library("grid2d");
    let file = long.file_name().unwrap().to_str().unwrap();
    assert_eq!(probe(file)["domain"], "RandomWalk2D[5]");
    std::fs::copy(&long, elsewhere.path().join(file)).unwrap();
    assert_eq!(probe(file)["domain"], "RandomWalk2D[5]");
    let err = fails(&["probe", "--domain", &format!("{prefix}nothing{suffix}")]);
    assert!(err.contains("no plugin library"), "{err}");
}

#[test]
fn plugins_are_found_through_opof_plugin_path() {
    let tmp = tempfile::tempdir().unwrap();
    let copy = tmp.path().join(library("random").file_name().unwrap());
    std::fs::copy(library("random"), &copy).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_opof-host"))
        .args(["list", "--json"])
        .env("OPOF_PLUGIN_PATH", tmp.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let listing: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let first = &listing["algorithms"][0];
    assert_eq!(first["name"], "random");
    assert_eq!(
        first["library"],
        arg(&copy),
        "OPOF_PLUGIN_PATH is searched before the executable's directory"
    );
}

#[test]
fn help_and_version_print_and_succeed() {
    assert!(ok(&["--help"]).contains("train"));
    assert!(ok(&["--version"]).contains(env!("CARGO_PKG_VERSION")));
}
