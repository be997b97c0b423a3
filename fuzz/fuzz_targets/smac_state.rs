//! SMAC's saved state: loaded or refused, never half-loaded or panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    opof_fuzz::load::<opof_smac::Smac>("smac", data);
});
