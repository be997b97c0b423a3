//! Finding plugin libraries and resolving `--domain` / `--algo` arguments to them.
//!
//! Libraries are searched, in this order, in every `--plugin-dir`, in the directories
//! of `OPOF_PLUGIN_PATH` (`:`-separated), among the newest versions of the plugins
//! installed in the registry, and next to the `opof-host` executable, so a fresh
//! `cargo build` works with no install step. `NAME@VERSION:Spec` picks an installed
//! version of a plugin by name. Only files named like plugins (`libopof_*.so`: the
//! host runs on Linux, whose ELF files, `/proc` and `prctl` it relies on) are opened
//! while searching; a library given by path is opened whatever its name.

use std::{
    collections::HashSet,
    path::{Path, PathBuf},
};

use opof_sdk::{
    abi::{check_library_file, PluginLibrary},
    Error, ManifestEntry, Result, Spec,
};

use crate::plugins::registry::{parse_pin, Registry};

/// The environment variable listing extra plugin directories.
pub const PLUGIN_PATH_VAR: &str = "OPOF_PLUGIN_PATH";

/// Every plugin found, and the libraries that could not be loaded.
pub struct Plugins {
    /// Loaded libraries, in search order.
    pub libraries: Vec<PluginLibrary>,
    /// Files that looked like plugins but failed to load, with the reason.
    pub skipped: Vec<(PathBuf, Error)>,
    /// Why each damaged file among them was skipped: cut short, or changed since it
    /// was installed. Commands warn of these (a library of another SDK, or a file that
    /// is not a plugin, is only listed by `opof-host list`).
    pub damaged: Vec<String>,
    /// The registry searched, which also resolves pinned versions.
    pub registry: Option<Registry>,
    /// Domain specs the user typed: a recorded spec that names code to run opens
    /// only if one of these names the same code ([`super::trust`]).
    pub trusted: Vec<Spec>,
    /// How the caller's user adds plugin directories, for the message of a name not
    /// found ([`CLI_SEARCH_HINT`] unless the caller says otherwise).
    pub search_hint: String,
}

/// How a user of `opof-host` adds plugin directories (the messages add
/// [`PLUGIN_PATH_VAR`] as the other way).
pub const CLI_SEARCH_HINT: &str = "see opof-host list; add plugin directories with --plugin-dir";

/// What a library provides of one interface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A domain.
    Domain,
    /// An algorithm.
    Algorithm,
}

impl Kind {
    fn word(self) -> &'static str {
        match self {
            Kind::Domain => "domain",
            Kind::Algorithm => "algorithm",
        }
    }

    /// The entries of this kind in a library.
    pub fn entries(self, library: &PluginLibrary) -> &[ManifestEntry] {
        match self {
            Kind::Domain => &library.manifest().domains,
            Kind::Algorithm => &library.manifest().algorithms,
        }
    }
}

/// A resolved `--domain` or `--algo`: the library and the spec to create there.
#[derive(Clone, Debug)]
pub struct Resolved {
    /// The library providing it.
    pub library: PluginLibrary,
    /// The spec string, as the user wrote it or the library's default.
    pub spec: String,
}

/// The directories searched, in order.
pub fn search_dirs(extra: &[PathBuf], registry: Option<&Registry>) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = extra.to_vec();
    if let Some(path) = std::env::var_os(PLUGIN_PATH_VAR) {
        dirs.extend(std::env::split_paths(&path).filter(|p| !p.as_os_str().is_empty()));
    }
    if let Some(registry) = registry {
        dirs.extend(registry.newest().into_iter().map(|i| i.dir));
    }
    if let Some(dir) = std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(Path::to_path_buf))
    {
        dirs.push(dir);
    }
    dirs
}

/// Whether a file name looks like a plugin library of this platform.
pub fn is_plugin_file_name(name: &str) -> bool {
    let (prefix, suffix) = (std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    name.starts_with(&format!("{prefix}opof_")) && name.ends_with(suffix)
}

impl Plugins {
    /// Searches `dirs` and loads every plugin library there; `registry` resolves
    /// pinned versions (its newest versions are searched when `dirs` include them, as
    /// [`search_dirs`] does).
    ///
    /// A library installed in the registry is opened only if it still has the SHA-256
    /// its package recorded, any other only if it is not cut short
    /// ([`check_library_file`]); a file that fails those checks, or to load, is skipped
    /// and reported in [`Plugins::skipped`].
    pub fn discover(dirs: &[PathBuf], registry: Option<Registry>) -> Plugins {
        let installed = registry.as_ref().map_or_else(Vec::new, Registry::newest);
        let mut seen = HashSet::new();
        let mut plugins = Plugins {
            libraries: Vec::new(),
            skipped: Vec::new(),
            damaged: Vec::new(),
            registry,
            trusted: Vec::new(),
            search_hint: CLI_SEARCH_HINT.to_string(),
        };
        for dir in dirs {
            let Ok(entries) = std::fs::read_dir(dir) else {
                continue;
            };
            let mut files: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(is_plugin_file_name)
                })
                .collect();
            files.sort();
            for file in files {
                let key = file.canonicalize().unwrap_or_else(|_| file.clone());
                if !seen.insert(key) {
                    continue;
                }
                let intact = match installed.iter().find(|i| i.library() == file) {
                    Some(entry) => entry.verify(),
                    None => check_library_file(&file),
                };
                if let Err(e) = intact {
                    plugins.damaged.push(e.to_string());
                    plugins.skipped.push((file, e));
                    continue;
                }
                match PluginLibrary::open(&file) {
                    Ok(library) => plugins.libraries.push(library),
                    Err(e) => plugins.skipped.push((file, e)),
                }
            }
        }
        plugins
    }

    /// Resolves a `--domain` or `--algo` argument: a library path (its default), a
    /// `path:Name[args]`, a library's bare file name (`libsbmp.so`, looked up among the
    /// plugins found), `NAME@VERSION[:Name[args]]` of an installed plugin, or a
    /// `Name[args]` looked up in every plugin found.
    pub fn resolve(&self, kind: Kind, argument: &str) -> Result<Resolved> {
        if let Some((pin, spec)) = split_pinned_argument(argument) {
            let (name, version) = pin;
            let registry = self.registry.as_ref().ok_or_else(|| {
                Error::new(format!(
                    "{argument} names an installed plugin, but there is no registry: set --registry DIR or OPOF_REGISTRY"
                ))
            })?;
            let installed = registry.find(name, version)?;
            return self.resolve(
                kind,
                &match spec {
                    Some(spec) => format!("{}:{spec}", installed.library().display()),
                    None => installed.library().display().to_string(),
                },
            );
        }
        if let Some((file, spec)) = split_bare_library(argument) {
            let library = self.by_file_name(file)?;
            let path = library.path().display().to_string();
            return self.resolve(
                kind,
                &match spec {
                    Some(spec) => format!("{path}:{spec}"),
                    None => path,
                },
            );
        }
        if let Some((path, spec)) = split_library_argument(argument) {
            let library = PluginLibrary::open(&path)?;
            let spec = match spec {
                Some(spec) => spec,
                None => match kind.entries(&library).first() {
                    Some(entry) => entry.default_spec.clone(),
                    None => {
                        return Err(Error::new(format!(
                            "{} provides no {}: give a library that does",
                            path.display(),
                            kind.word()
                        )))
                    }
                },
            };
            return Ok(Resolved { library, spec });
        }
        let name = Spec::parse(argument)?.name;
        match self.find(kind, &name) {
            Some(library) => Ok(Resolved {
                library: library.clone(),
                spec: argument.to_string(),
            }),
            None => Err(self.unknown(kind, &name)),
        }
    }

    /// Resolves what a file recorded (a run's `config.json`, a checkpoint's header): a
    /// spec, and the library it was created from, if known. A path written in a file
    /// is not a search path: the recorded library is used only if it is one of the
    /// libraries found or installed in the registry; otherwise the spec's name is
    /// looked up in the plugins found. The spec is only ever a spec, never a library
    /// path.
    pub fn reopen(&self, kind: Kind, library: Option<&Path>, spec: &str) -> Result<Resolved> {
        let parsed = Spec::parse(spec)
            .map_err(|e| Error::new(format!("the recorded {} is not a spec: {e}", kind.word())))?;
        if kind == Kind::Domain {
            super::trust::check_recorded(spec, &parsed, &self.trusted)?;
        }
        let name = parsed.name;
        let resolved = |library: &PluginLibrary| Resolved {
            library: library.clone(),
            spec: spec.to_string(),
        };
        if let Some(wanted) = library.and_then(|l| l.canonicalize().ok()) {
            let same = |path: &Path| path.canonicalize().ok().as_ref() == Some(&wanted);
            if let Some(found) = self.libraries.iter().find(|l| same(l.path())) {
                return Ok(resolved(found));
            }
            let installed = self.registry.as_ref().map(|r| r.installed().0);
            if let Some(entry) = installed.iter().flatten().find(|i| same(&i.library())) {
                entry.verify()?;
                return Ok(resolved(&PluginLibrary::open(&entry.library())?));
            }
        }
        match self.find(kind, &name) {
            Some(found) => Ok(resolved(found)),
            None => Err(match library {
                Some(library) => Error::new(format!(
                    "{} '{name}' came from {}, which is not among the plugins found ({}, or set {PLUGIN_PATH_VAR}; a library named in a file is not loaded from there by itself)",
                    kind.word(),
                    library.display(),
                    self.search_hint
                )),
                None => self.unknown(kind, &name),
            }),
        }
    }

    /// Trusts the code that the domain `arguments` (as the user typed them:
    /// `Name[args]` or `path:Name[args]`) name, where a recorded spec names it too.
    pub fn trust<'a>(&mut self, arguments: impl IntoIterator<Item = &'a str>) {
        for argument in arguments {
            if let Ok(resolved) = self.resolve(Kind::Domain, argument) {
                if let Ok(spec) = Spec::parse(&resolved.spec) {
                    self.trusted.push(spec);
                }
            }
        }
    }

    /// The library found whose file is called `file`, or `file` with `opof_` after its
    /// prefix (`libsbmp.so` finds `libopof_sbmp.so`).
    fn by_file_name(&self, file: &str) -> Result<&PluginLibrary> {
        let prefix = std::env::consts::DLL_PREFIX;
        let long = match file.strip_prefix(prefix) {
            Some(rest) if !rest.starts_with("opof_") => format!("{prefix}opof_{rest}"),
            _ => file.to_string(),
        };
        let named = |path: &Path| {
            let name = path.file_name().and_then(|n| n.to_str());
            name == Some(file) || name == Some(long.as_str())
        };
        if let Some(found) = self.libraries.iter().find(|l| named(l.path())) {
            return Ok(found);
        }
        let also = match long == file {
            true => String::new(),
            false => format!(" or {long}"),
        };
        let skipped = self.skipped.iter().find(|(path, _)| named(path));
        Err(match skipped {
            Some((_, why)) => Error::new(format!("{file}: {why}")),
            None => Error::new(format!(
                "no plugin library {file}{also} among the {} libraries found (opof-host list shows them): build it with cargo build --release, give its path, or add its directory with --plugin-dir",
                self.libraries.len()
            )),
        })
    }

    /// The first library found that provides `name` of this kind.
    fn find(&self, kind: Kind, name: &str) -> Option<&PluginLibrary> {
        self.libraries
            .iter()
            .find(|lib| kind.entries(lib).iter().any(|e| e.signature.name == name))
    }

    fn unknown(&self, kind: Kind, name: &str) -> Error {
        let known: Vec<String> = self
            .libraries
            .iter()
            .flat_map(|lib| kind.entries(lib).iter().map(|e| e.signature.name.clone()))
            .collect();
        let known = if known.is_empty() {
            "none".to_string()
        } else {
            known.join(", ")
        };
        let skipped = match self.skipped.len() {
            0 => String::new(),
            n => format!(
                "; {n} librar{} could not be loaded",
                if n == 1 { "y" } else { "ies" }
            ),
        };
        Error::new(format!(
            "unknown {} '{name}': the plugins found provide {known}{skipped} ({}, or set {PLUGIN_PATH_VAR})",
            kind.word(),
            self.search_hint
        ))
    }
}

/// Splits `NAME@VERSION`, or `NAME@VERSION:Name[args]`, when the argument pins an
/// installed plugin.
fn split_pinned_argument(argument: &str) -> Option<((&str, &str), Option<&str>)> {
    match argument.split_once(':') {
        Some((pin, spec)) => parse_pin(pin).map(|p| (p, Some(spec))),
        None => parse_pin(argument).map(|p| (p, None)),
    }
}

/// Splits `FILE`, or `FILE:Name[args]`, when `FILE` is a library's bare file name
/// (`libsbmp.so`) and no such file is in the current directory: a name to look up
/// among the plugins found.
fn split_bare_library(argument: &str) -> Option<(&str, Option<&str>)> {
    let (file, spec) = match argument.split_once(':') {
        Some((file, spec)) => (file, Some(spec)),
        None => (argument, None),
    };
    let bare = file.ends_with(std::env::consts::DLL_SUFFIX)
        && file.starts_with(std::env::consts::DLL_PREFIX)
        && !file.contains(['/', '\\', '[', ' '])
        && !Path::new(file).exists();
    bare.then_some((file, spec))
}

/// Splits `path`, or `path:Name[args]`, when it names an existing file; `None` for a
/// plain spec. A path that does not exist but looks like one is an error later, when
/// it fails to open.
fn split_library_argument(argument: &str) -> Option<(PathBuf, Option<String>)> {
    if Path::new(argument).is_file() {
        return Some((PathBuf::from(argument), None));
    }
    for (i, _) in argument.match_indices(':') {
        let (path, spec) = (&argument[..i], &argument[i + 1..]);
        if Path::new(path).is_file() {
            return Some((PathBuf::from(path), Some(spec.to_string())));
        }
    }
    let looks_like_path = argument.contains(std::path::MAIN_SEPARATOR) && !argument.contains('[')
        || argument.ends_with(std::env::consts::DLL_SUFFIX);
    looks_like_path.then(|| (PathBuf::from(argument), None))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plugin_file_names() {
        let so = format!(
            "{}opof_grid2d{}",
            std::env::consts::DLL_PREFIX,
            std::env::consts::DLL_SUFFIX
        );
        assert!(is_plugin_file_name(&so));
        assert!(!is_plugin_file_name("libc.so"));
        assert!(!is_plugin_file_name("libopof_sdk.rlib"));
    }

    #[test]
    fn library_arguments_are_told_from_specs() {
        let dir = tempfile::tempdir().unwrap();
        let lib = dir.path().join("libx.so");
        std::fs::write(&lib, b"").unwrap();
        let lib_s = lib.to_str().unwrap();
        assert_eq!(split_library_argument(lib_s), Some((lib.clone(), None)));
        assert_eq!(
            split_library_argument(&format!("{lib_s}:Maze2D[5]")),
            Some((lib.clone(), Some("Maze2D[5]".into())))
        );
        assert_eq!(split_library_argument("Maze2D[5]"), None);
        assert_eq!(
            split_library_argument("RandomWalk2D[11, data=a/b.jsonl]"),
            None
        );
        assert!(split_library_argument("missing/libfoo.so").is_some());
        let so = std::env::consts::DLL_SUFFIX;
        let bare = format!("libabsent_here{so}");
        assert_eq!(split_bare_library(&bare), Some((bare.as_str(), None)));
        let pinned = format!("{bare}:Maze2D[5]");
        assert_eq!(
            split_bare_library(&pinned),
            Some((bare.as_str(), Some("Maze2D[5]")))
        );
        assert_eq!(split_bare_library("Maze2D[5]"), None);
        assert_eq!(split_bare_library(&format!("dir/{bare}")), None);
    }
}
