//! Plugin index documents (`index.json`, from any server): any bytes are read or
//! refused with a message, and what is read can be searched and chosen from, never
//! a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use opof_host::plugins::registry::index::Index;

fuzz_target!(|data: &[u8]| {
    if let Ok(index) = Index::parse(data, "index.json") {
        let _ = index.search("grid");
        for release in &index.releases {
            let _ = index.choose(&release.manifest.plugin.plugin, None);
            let _ = release.statement();
        }
    }
});
