//! Records the target triple the host is built for: plugin packages carry theirs, and
//! `plugin install` refuses one built for another target.

fn main() {
    let target = std::env::var("TARGET").expect("cargo sets TARGET for build scripts");
    println!("cargo:rustc-env=OPOF_TARGET={target}");
    println!("cargo:rerun-if-changed=build.rs");
}
