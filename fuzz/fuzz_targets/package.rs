//! Plugin packages as a user might be handed them: any bytes as a `.tar.gz`. Each is
//! read and checked, or refused with a message, within the size limits and never with
//! a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("opof-fuzz-package-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("package.tar.gz");
    if std::fs::write(&path, data).is_ok() {
        let _ = opof_host::plugins::registry::package::read(&path);
    }
});
