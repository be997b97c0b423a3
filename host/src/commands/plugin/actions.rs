//! The actions of `opof-host plugin ...`: packaging, the registry of installed plugins,
//! and indexes to publish to and install from.

use std::path::Path;

use opof_sdk::{Error, Result};
use semver::Version;
use serde::Serialize;

use crate::plugins::registry::{
    fetch::{self, Location},
    freshness,
    index::{self, Index, Published, Release},
    package,
    signing::{PublicKey, SecretKey, TrustedKeys, Verdict},
    Installed, Registry,
};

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

/// How `plugin install` and `plugin update` fetch from an index.
pub struct FromIndex<'a> {
    /// `--index`, if given (else `OPOF_INDEX` or the configuration file).
    pub index: Option<&'a str>,
    /// Install unsigned packages and packages signed by keys not trusted.
    pub allow_unsigned: bool,
    /// No progress bar.
    pub quiet: bool,
}

/// `plugin install PACKAGE|NAME[@VERSION] [--force]`: a package file, or a release
/// chosen from the index.
pub fn install(
    registry: Option<&Registry>,
    what: &str,
    force: bool,
    from: &FromIndex,
) -> Result<String> {
    let registry = need(registry)?;
    let path = Path::new(what);
    if path.is_file() || what.ends_with(".tar.gz") {
        return Ok(installed_line(&registry.install(path, force)?));
    }
    let (name, pin) = match what.split_once('@') {
        Some((name, pin)) => (name, Some(pin)),
        None => (what, None),
    };
    let location = index::locate(from.index)?;
    let index = Index::fetch(&location)?;
    freshness::check(registry.dir(), &location.show(index::INDEX_FILE), &index)?;
    let release = index.choose(name, pin)?;
    let present = registry.installed().0.into_iter().find(|i| {
        i.manifest.plugin.plugin == release.manifest.plugin.plugin
            && i.manifest.plugin.version == release.manifest.plugin.version
    });
    if let (Some(present), false) = (present, force) {
        return Ok(format!(
            "{} is installed already (reinstall it with --force)\n",
            present.label()
        ));
    }
    Ok(installed_line(&fetch_and_install(
        registry, &location, release, force, from,
    )?))
}

fn installed_line(installed: &Installed) -> String {
    format!(
        "installed {} ({}) into {}\n",
        installed.label(),
        provides(installed),
        installed.dir.display()
    )
}

/// Checks `release`'s signatures against the registry's trusted keys, downloads it,
/// checks that the package is the one the index describes, and installs it.
fn fetch_and_install(
    registry: &Registry,
    location: &Location,
    release: &Release,
    force: bool,
    from: &FromIndex,
) -> Result<Installed> {
    let label = release.label();
    let verdict = TrustedKeys::of(registry.dir()).judge(
        &release.manifest.plugin.plugin,
        &release.statement(),
        &release.signatures,
    )?;
    match verdict {
        Verdict::Trusted(_) => {}
        _ if from.allow_unsigned => {}
        Verdict::Untrusted(keys) => {
            return Err(Error::new(format!(
                "{label} is signed only by keys you do not trust ({}): check the publisher's key and run opof-host plugin trust KEYFILE, or pass --allow-unsigned",
                keys.join(", ")
            )))
        }
        Verdict::Unsigned => {
            return Err(Error::new(format!(
                "{label} is not signed: ask its publisher to sign it (plugin publish --key), or pass --allow-unsigned if you trust the index alone"
            )))
        }
    }
    let cache = fetch::cache_dir(&registry.dir().join(".downloads"));
    let file = location.download(&release.expected(), &cache, from.quiet)?;
    let package = package::open(&file)?;
    if package.manifest != release.manifest {
        let _ = std::fs::remove_file(&file);
        return Err(Error::new(format!(
            "{} holds {}@{} for {}, not the {label} for {} the index describes: the index is wrong, so nothing was installed",
            location.show(&release.file),
            package.manifest.plugin.plugin,
            package.manifest.plugin.version,
            package.manifest.target,
            release.manifest.target
        )));
    }
    registry.install(&file, force)
}

/// `plugin update [NAME...]`: installs the newest release of each installed plugin (or
/// of the ones named) that the index has and this host can run.
pub fn update(registry: Option<&Registry>, names: &[String], from: &FromIndex) -> Result<String> {
    let registry = need(registry)?;
    let newest = registry.newest();
    for name in names {
        if !newest
            .iter()
            .any(|i| crate::plugins::registry::names_plugin(name, &i.manifest.plugin.plugin))
        {
            return Err(Error::new(format!(
                "no plugin {name} is installed (see opof-host plugin list); install it with opof-host plugin install {name}"
            )));
        }
    }
    let location = index::locate(from.index)?;
    let index = Index::fetch(&location)?;
    freshness::check(registry.dir(), &location.show(index::INDEX_FILE), &index)?;
    let mut out = String::new();
    for installed in &newest {
        let plugin = &installed.manifest.plugin.plugin;
        if !names.is_empty()
            && !names
                .iter()
                .any(|n| crate::plugins::registry::names_plugin(n, plugin))
        {
            continue;
        }
        let Ok(release) = index.choose(plugin, None) else {
            out.push_str(&format!("{}: not in the index, kept\n", installed.label()));
            continue;
        };
        let version = |v: &str| Version::parse(v).ok();
        if version(&release.manifest.plugin.version) <= version(&installed.manifest.plugin.version)
        {
            out.push_str(&format!("{}: up to date\n", installed.label()));
            continue;
        }
        let new = fetch_and_install(registry, &location, release, false, from)?;
        out.push_str(&format!(
            "{}: updated to {}\n",
            installed.label(),
            new.label()
        ));
    }
    if newest.is_empty() {
        out.push_str("nothing is installed\n");
    }
    Ok(out)
}

/// `plugin publish PACKAGE --index DIR [--key KEYFILE]`.
pub fn publish(dir: &Path, archive: &Path, key: Option<&Path>) -> Result<String> {
    let key = key.map(SecretKey::read).transpose()?;
    let (release, outcome) = index::publish(dir, archive, key.as_ref())?;
    let signed = match release.signatures.is_empty() {
        true => "unsigned".to_string(),
        false => format!(
            "signed by {}",
            (release.signatures.iter())
                .map(|s| format!("{} ({})", s.key_id, s.signer))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let what = match outcome {
        Published::Added => "published",
        Published::Signed => "added signatures to",
        Published::Unchanged => "already published:",
    };
    Ok(format!(
        "{what} {} for {} in {} ({signed})\n",
        release.label(),
        release.manifest.target,
        dir.display()
    ))
}

#[derive(Serialize)]
struct Found<'a> {
    plugin: &'a str,
    version: &'a str,
    target: &'a str,
    sdk_version: &'a str,
    installable: bool,
    provides: String,
    signers: Vec<String>,
    file: &'a str,
    size: u64,
    sha256: &'a str,
}

/// `plugin search [TEXT] [--json]`: the releases that mention `text`, newest first.
pub fn search(index: Option<&str>, text: &str, json: bool) -> Result<String> {
    let location = index::locate(index)?;
    let index = Index::fetch(&location)?;
    let mut found = index.search(text);
    found.sort_by(|a, b| {
        (a.manifest.plugin.plugin.cmp(&b.manifest.plugin.plugin))
            .then_with(|| b.version().cmp(&a.version()))
    });
    let rows: Vec<Found> = found
        .iter()
        .map(|r| Found {
            plugin: &r.manifest.plugin.plugin,
            version: &r.manifest.plugin.version,
            target: &r.manifest.target,
            sdk_version: &r.manifest.plugin.sdk_version,
            installable: r.fits_host(),
            provides: names(&r.manifest.plugin),
            signers: (r.signatures.iter())
                .map(|s| format!("{} ({})", s.key_id, s.signer))
                .collect(),
            file: &r.file,
            size: r.size,
            sha256: &r.sha256,
        })
        .collect();
    if json {
        return Ok(serde_json::to_string_pretty(&rows).expect("plain data") + "\n");
    }
    let mut out = format!("Index {}:\n", location.show(""));
    if rows.is_empty() {
        out.push_str("  (no plugin matches)\n");
    }
    for row in &rows {
        let signed = match row.signers.is_empty() {
            true => "unsigned".to_string(),
            false => format!("signed by {}", row.signers.join(", ")),
        };
        let fits = match row.installable {
            true => "",
            false => "  (not for this host)",
        };
        out.push_str(&format!(
            "  {}@{}  {}  sdk {}  {}  {signed}{fits}\n",
            row.plugin, row.version, row.provides, row.sdk_version, row.target
        ));
    }
    Ok(out)
}

/// `plugin keygen NAME [--out DIR]`.
pub fn keygen(name: &str, out: &Path) -> Result<String> {
    let key = SecretKey::generate(name)?;
    let (secret, public) = key.write(out)?;
    Ok(format!(
        "key {} ({name}): sign with {} (keep it private), give users {}\n",
        key.public().id(),
        secret.display(),
        public.display()
    ))
}

/// `plugin trust KEYFILE | --list | --remove ID`.
pub fn trust(
    registry: Option<&Registry>,
    key: Option<&Path>,
    only: &[String],
    remove: Option<&str>,
) -> Result<String> {
    let trusted = TrustedKeys::of(need(registry)?.dir());
    if let Some(id) = remove {
        trusted.remove(id)?;
        return Ok(format!("stopped trusting {id}\n"));
    }
    if let Some(file) = key {
        let key = trusted.add(file, only)?;
        let scope = match only.is_empty() {
            true => "every plugin".to_string(),
            false => only.join(", "),
        };
        return Ok(format!("trusted {} ({}) for {scope}\n", key.id(), key.name));
    }
    let keys: Vec<PublicKey> = trusted.list();
    if keys.is_empty() {
        return Ok("no trusted keys (add one with opof-host plugin trust KEYFILE)\n".into());
    }
    Ok(keys
        .iter()
        .map(|k| {
            let scope = trusted
                .scope(&k.id())
                .map_or("every plugin".into(), |s| s.join(", "));
            format!("{}  {}  for {scope}\n", k.id(), k.name)
        })
        .collect())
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

/// What an installed plugin provides, as one line: `Name, name`.
fn provides(installed: &Installed) -> String {
    names(&installed.manifest.plugin)
}

/// The names of a plugin's domains and algorithms, as one line.
fn names(plugin: &opof_sdk::Manifest) -> String {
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
