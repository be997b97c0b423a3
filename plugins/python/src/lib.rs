//! Domains written in Python for opof-rs.
//!
//! `py[MODULE:CLASS, args...]` names a subclass of `opof_rs.Domain` (the Python package
//! in this repository's `python/`); the class's own arguments follow and are bound to
//! its signature as a Rust domain's are. One Python process lists the problems when
//! the domain is created; every planner the host asks for is a Python process of its
//! own, so parallel planner calls never share an interpreter lock. The processes speak
//! the frames of [`wire`] over pipes and run the `opof_rs` sources built into this
//! library ([`package`]), with the interpreter `OPOF_PYTHON` or `python3`.

pub mod domain;
pub mod package;
pub mod process;
pub mod wire;

pub use domain::PythonDomain;

opof_sdk::export_plugin! {
    domains: [PythonDomain],
    algorithms: [],
}
