//! The frames a Python worker process sends back (`plugins/python/src/wire.rs`): any
//! bytes are read as frames or refused with a message, never a panic, and no announced
//! length is reserved before its bytes arrive.
#![no_main]

use libfuzzer_sys::fuzz_target;
use opof_python::wire::Frame;

fuzz_target!(|data: &[u8]| {
    let mut input = data;
    while let Ok(Some(frame)) = Frame::read(&mut input) {
        let header = frame.header.clone();
        let _ = frame.read_tensor(&header["tensor"]);
        let _ = frame.read_problem(&header["problem"]);
        if let Ok(frame) = frame.check() {
            let _ = frame.read_outcome();
        }
    }
});
