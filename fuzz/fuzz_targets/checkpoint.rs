//! Checkpoints: the host's container (magic, format, checksum, header), and random
//! search's state inside it, loaded or refused, never half-loaded or panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;
use opof_host::run::checkpoint::Checkpoint;

fuzz_target!(|data: &[u8]| {
    let _ = Checkpoint::from_bytes(data);
    opof_fuzz::load::<opof_random::RandomSearch>("random", data);
});
