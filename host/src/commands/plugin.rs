//! `opof-host plugin pack | install | list | remove`: the packaged plugin registry.

use std::path::Path;

use opof_sdk::{Error, Result};
use serde::Serialize;

use crate::registry::{package, Installed, Registry};

/// The registry, or the error that says how to name one.
fn need(registry: Option<&Registry>) -> Result<&Registry> {
    registry.ok_or_else(|| {
        Error::new("no registry directory: the user has no data directory, so set --registry DIR or OPOF_REGISTRY")
    })
}

/// `plugin pack PATH [--out DIR]`.
pub fn pack(library: &Path, out_dir: &Path) -> Result<String> {
    let archive = package::pack(library, out_dir)?;
    Ok(format!("{}\n", archive.display()))
}

/// `plugin install ARCHIVE [--force]`.
pub fn install(registry: Option<&Registry>, archive: &Path, force: bool) -> Result<String> {
    let registry = need(registry)?;
    let installed = registry.install(archive, force)?;
    Ok(format!(
        "installed {} ({}) into {}\n",
        installed.label(),
        provides(&installed),
        installed.dir.display()
    ))
}

/// `plugin remove NAME[@VERSION]`.
pub fn remove(registry: Option<&Registry>, what: &str) -> Result<String> {
    let registry = need(registry)?;
    let (name, pin) = match what.split_once('@') {
        Some((name, pin)) => (name, Some(pin)),
        None => (what, None),
    };
    let removed = registry.remove(name, pin)?;
    Ok(removed
        .iter()
        .map(|i| format!("removed {}\n", i.label()))
        .collect())
}

#[derive(Serialize)]
struct Listed<'a> {
    plugin: &'a str,
    version: &'a str,
    sdk_version: &'a str,
    target: &'a str,
    sha256: &'a str,
    library: String,
    domains: Vec<String>,
    algorithms: Vec<String>,
}

/// What an installed plugin provides, as one line: `Name[..], name[..]`.
fn provides(installed: &Installed) -> String {
    let plugin = &installed.manifest.plugin;
    let names: Vec<String> = (plugin.domains.iter())
        .chain(&plugin.algorithms)
        .map(|e| e.signature.name.clone())
        .collect();
    names.join(", ")
}

/// `plugin list [--json]`.
pub fn list(registry: Option<&Registry>, json: bool) -> Result<String> {
    let registry = need(registry)?;
    let (installed, broken) = registry.installed();
    if json {
        let listed: Vec<Listed> = installed
            .iter()
            .map(|i| {
                let m = &i.manifest;
                let signatures = |entries: &[opof_sdk::ManifestEntry]| {
                    entries.iter().map(|e| e.signature.to_string()).collect()
                };
                Listed {
                    plugin: &m.plugin.plugin,
                    version: &m.plugin.version,
                    sdk_version: &m.plugin.sdk_version,
                    target: &m.target,
                    sha256: &m.sha256,
                    library: i.library().display().to_string(),
                    domains: signatures(&m.plugin.domains),
                    algorithms: signatures(&m.plugin.algorithms),
                }
            })
            .collect();
        return Ok(serde_json::to_string_pretty(&listed).expect("plain data") + "\n");
    }
    let mut out = format!("Registry {}:\n", registry.dir().display());
    if installed.is_empty() {
        out.push_str("  (nothing installed)\n");
    }
    for i in &installed {
        out.push_str(&format!(
            "  {}  {}  sdk {}  {}\n",
            i.label(),
            provides(i),
            i.manifest.plugin.sdk_version,
            i.manifest.target
        ));
    }
    for (dir, e) in &broken {
        out.push_str(&format!("  broken: {}: {e}\n", dir.display()));
    }
    Ok(out)
}
