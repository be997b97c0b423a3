//! `opof-host list`: every domain and algorithm found.

use serde::Serialize;

use crate::plugins::discovery::{Kind, Plugins};

#[derive(Serialize)]
struct Entry {
    signature: String,
    name: String,
    doc: String,
    default: String,
    plugin: String,
    version: String,
    library: String,
}

#[derive(Serialize)]
struct Skipped {
    library: String,
    error: String,
}

#[derive(Serialize)]
struct Listing {
    domains: Vec<Entry>,
    algorithms: Vec<Entry>,
    skipped: Vec<Skipped>,
}

/// The prefix of the test fixtures' plugin names (`opof-fixture-bowl`...), which a
/// workspace build puts next to the host.
const FIXTURE_PLUGIN: &str = "opof-fixture-";

/// The prefix of the test fixtures' library files.
const FIXTURE_FILE: &str = "libopof_fixture_";

fn entries(plugins: &Plugins, kind: Kind, all: bool) -> Vec<Entry> {
    plugins
        .libraries
        .iter()
        .filter(|lib| all || !lib.manifest().plugin.starts_with(FIXTURE_PLUGIN))
        .flat_map(|lib| {
            kind.entries(lib).iter().map(move |e| Entry {
                signature: e.signature.to_string(),
                name: e.signature.name.clone(),
                doc: e.signature.doc.clone(),
                default: e.default_spec.clone(),
                plugin: lib.manifest().plugin.clone(),
                version: lib.manifest().version.clone(),
                library: lib.path().display().to_string(),
            })
        })
        .collect()
}

/// List every domain and algorithm found, with signatures and libraries.
#[derive(clap::Args, Debug)]
pub struct ListArgs {
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Also list the test fixtures a workspace build puts next to the host
    /// (opof-fixture-*).
    #[arg(long)]
    pub all: bool,
}

impl ListArgs {
    /// The listing of the plugins `context` finds.
    pub fn run(self, context: &crate::cli::Context) -> String {
        run(&context.discover(), self.json, self.all)
    }
}

/// The listing, as text or JSON; the test fixtures only with `all`.
pub fn run(plugins: &Plugins, json: bool, all: bool) -> String {
    let fixture = |path: &std::path::Path| {
        (path.file_name().and_then(|n| n.to_str())).is_some_and(|n| n.starts_with(FIXTURE_FILE))
    };
    let listing = Listing {
        domains: entries(plugins, Kind::Domain, all),
        algorithms: entries(plugins, Kind::Algorithm, all),
        skipped: plugins
            .skipped
            .iter()
            .filter(|(p, _)| all || !fixture(p))
            .map(|(p, e)| Skipped {
                library: p.display().to_string(),
                error: e.to_string(),
            })
            .collect(),
    };
    if json {
        return serde_json::to_string_pretty(&listing).expect("plain data") + "\n";
    }
    let mut out = String::new();
    for (title, list) in [
        ("Domains", &listing.domains),
        ("Algorithms", &listing.algorithms),
    ] {
        out.push_str(&format!("{title}:\n"));
        if list.is_empty() {
            out.push_str("  (none found)\n");
        }
        for e in list {
            out.push_str(&format!(
                "  {}\n      {}\n      {} {}  {}\n",
                e.signature, e.doc, e.plugin, e.version, e.library
            ));
        }
    }
    if !listing.skipped.is_empty() {
        out.push_str("Skipped:\n");
        for s in &listing.skipped {
            out.push_str(&format!("  {}\n      {}\n", s.library, s.error));
        }
    }
    out
}
