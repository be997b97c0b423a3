//! Spec strings (`Name[arg, key=value, [list]]`): parsing and binding to a signature
//! never panic, and a spec that binds has a canonical form that parses to itself.
#![no_main]

use libfuzzer_sys::fuzz_target;
use opof_sdk::{Signature, Spec, Value};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = Spec::parse(text);
    let signature = Signature::new("Fuzz", "a signature to bind against")
        .required("size", "a number")
        .optional("name", Value::Str("x".into()), "a word")
        .optional("rate", Value::Float(0.5), "a float")
        .optional("flag", Value::Bool(false), "a boolean");
    if let Ok(args) = signature.parse(text) {
        let canonical = args.canonical();
        let again = signature
            .parse(&canonical)
            .unwrap_or_else(|e| panic!("canonical {canonical:?} of {text:?} does not parse: {e}"));
        assert_eq!(again.canonical(), canonical);
    }
});
