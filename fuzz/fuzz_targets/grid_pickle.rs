//! The original grid world's instance pickles (`original=DIR`): any bytes are read as
//! an instance or refused with a message, never a panic, and nothing is ever called.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = opof_grid2d::pickle::instance(data);
});
