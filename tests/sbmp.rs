//! `SBMPHyp` through the host: generated Cage and Bookshelf problems, planner calls of
//! both planners with deterministic iteration budgets, training and evaluation, and the
//! errors of bad specs; the pictures (SVG, and the Foxglove scene in MCAP files).

mod support;

use support::{arg, fails, json, objectives, ok};

/// Small generated sets so the test makes few problems (each needs IK and a solve).
const CAGE: &str = "SBMPHyp[Cage, RRTConnect, budget=iterations, train=6, test=3, experiences=3]";

#[test]
fn probe_plans_cage_problems_with_both_planners() {
    for (domain, planner) in [
        (CAGE, "RRTConnect"),
        (
            "SBMPHyp[Cage, LBKPIECE1, budget=iterations, train=6, test=3, experiences=3]",
            "LBKPIECE1",
        ),
    ] {
        let report: serde_json::Value = serde_json::from_str(&ok(&[
            "probe",
            "--domain",
            domain,
            "--calls",
            "12",
            "--workers",
            "1",
            "--json",
        ]))
        .unwrap();
        assert_eq!(report["calls"], 12, "{planner}");
        assert_eq!(report["failures"], 0, "{planner}");
        let mean = report["objective_mean"].as_f64().unwrap();
        assert!((-1.0..0.0).contains(&mean), "{planner}: {mean}");
        let success = report["metrics"]["success"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&success), "{planner}: {report}");
    }
}

#[test]
fn training_on_cage_is_reproducible_with_one_worker() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let dir = tmp.path().join(name);
        ok(&[
            "train",
            "--domain",
            CAGE,
            "--algo",
            "random[batch=4]",
            "--calls",
            "16",
            "--eval-every",
            "8",
            "--workers",
            "1",
            "--out",
            arg(&dir),
        ]);
        // The record holds the 3-D scene of each of the 3 test problems.
        let scenes = scene_messages(&dir.join("run.mcap"));
        assert_eq!(scenes.len(), 3);
        json(&dir.join("summary.json"))
    };
    let (a, b) = (run("a"), run("b"));
    assert_eq!(a["status"], "finished");
    assert_eq!(a["calls"], 16);
    assert_eq!(a["failed_calls"], 0);
    assert_eq!(objectives(&a), objectives(&b));
    let success = a["final"]["metrics"]["success"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&success), "{a}");
    // OMPL's default settings, evaluated on the same test problems as a second baseline.
    let defaults = a["defaults"]["objective"].as_f64().unwrap();
    assert!((-1.0..=0.0).contains(&defaults), "{a}");
}

#[test]
fn probe_plans_with_the_defaults_and_a_domain_without_them_says_so() {
    let report: serde_json::Value = serde_json::from_str(&ok(&[
        "probe",
        "--domain",
        CAGE,
        "--defaults",
        "--calls",
        "6",
        "--workers",
        "1",
        "--json",
    ]))
    .unwrap();
    assert_eq!(report["parameters"], "defaults");
    assert_eq!(report["failures"], 0);
    let err = fails(&[
        "probe",
        "--domain",
        "Maze2D[5]",
        "--defaults",
        "--calls",
        "1",
    ]);
    assert!(err.contains("declares no default parameters"), "{err}");
}

#[test]
fn bookshelf_problems_are_generated_and_planned() {
    let report: serde_json::Value = serde_json::from_str(&ok(&[
        "probe",
        "--domain",
        "SBMPHyp[Bookshelf, RRTConnect, budget=iterations, train=2, test=2, experiences=2]",
        "--calls",
        "4",
        "--workers",
        "1",
        "--json",
    ]))
    .unwrap();
    assert_eq!(report["failures"], 0);
}

#[test]
fn bad_specs_get_one_line_each() {
    for (domain, says) in [
        ("SBMPHyp[Kitchen, RRTConnect]", "no environment 'Kitchen'"),
        ("SBMPHyp[Cage, PRM]", "no planner 'PRM'"),
        ("SBMPHyp[Table, RRTConnect]", "data=DIR"),
        (
            "SBMPHyp[Cage, RRTConnect, train=2, experiences=5]",
            "cannot exceed",
        ),
        (
            "SBMPHyp[Cage, RRTConnect, data=/nonexistent]",
            "cannot read",
        ),
    ] {
        let err = fails(&["probe", "--domain", domain, "--calls", "1"]);
        assert!(err.contains(says), "{domain}: {err}");
    }
}

#[test]
fn render_draws_both_views_of_a_problem() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cage.svg");
    ok(&["render", "--domain", CAGE, "--out", arg(&out)]);
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("top (x, y)") && svg.contains("side (x, z)"));
    // Cage boxes, the cube, and the robot's pieces at start and goal.
    assert!(svg.matches("<polygon").count() > 40, "{svg}");
}

/// The messages of the `/scene` channel of an MCAP file, checking their schema.
fn scene_messages(path: &std::path::Path) -> Vec<serde_json::Value> {
    let bytes = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/scene")
        .map(|m| {
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!(schema.name, "foxglove.SceneUpdate");
            assert_eq!(m.channel.message_encoding, "json");
            serde_json::from_slice(&m.data).unwrap()
        })
        .collect()
}

#[test]
fn render_to_mcap_writes_a_foxglove_scene_and_the_svg() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cage.mcap");
    let report = ok(&["render", "--domain", CAGE, "--out", arg(&out)]);
    assert!(report.contains("a 3-D scene and an SVG"), "{report}");
    let scenes = scene_messages(&out);
    assert_eq!(scenes.len(), 1);
    let entities = scenes[0]["entities"].as_array().unwrap();
    let entity = |id: &str| {
        entities
            .iter()
            .find(|e| e["id"] == id)
            .unwrap_or_else(|| panic!("no entity {id}: {entities:?}"))
    };
    // The cage: its boxes and the cube.
    assert!(entity("obstacles")["cubes"].as_array().unwrap().len() >= 5);
    for robot in ["robot/start", "robot/goal"] {
        let e = entity(robot);
        let pieces = ["cubes", "cylinders", "spheres", "triangles"]
            .iter()
            .map(|k| e[k].as_array().unwrap().len())
            .sum::<usize>();
        assert!(pieces >= 6, "{robot}: {e}");
        assert_eq!(e["frame_id"], "world");
    }
    let bytes = std::fs::read(&out).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert_eq!(summary.attachment_indexes[0].name, "render/test-0.svg");
}
