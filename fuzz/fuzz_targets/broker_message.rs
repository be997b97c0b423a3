//! The messages a worker and a host read from the broker (`host/src/broker/wire.rs`):
//! any bytes are a call, a result or a worker's hello, or refused with a message, never
//! a panic; a call that decodes is checked against the subject it came on, and its
//! ids are used only once the check passes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use opof_host::broker::{
    call_subject, result_subject,
    wire::{decode, CallMessage, Hello, ResultMessage},
};

fuzz_target!(|data: &[u8]| {
    if let Ok(call) = decode::<CallMessage>(data) {
        // On its own run's subject, and on another's.
        let subject = call_subject(&call.plugin, &call.version, &call.run);
        if call.check(&subject).is_ok() {
            let _ = result_subject(&call.run);
        }
        let _ = call.check("opof.call.p.v.other");
    }
    let _ = decode::<ResultMessage>(data);
    let _ = decode::<Hello>(data);
});
