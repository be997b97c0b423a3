//! Algorithm states as JSON: what [`crate::Algorithm::save`] writes and
//! [`crate::Algorithm::load`] reads for an algorithm whose state is plain serde data.
//! JSON floats round-trip exactly (serde_json's `float_roundtrip`), so a loaded state
//! continues bit for bit.

use serde::{de::DeserializeOwned, Serialize};

use crate::{Error, Result};

/// The state as JSON bytes.
pub fn encode<T: Serialize>(state: &T) -> Result<Vec<u8>> {
    serde_json::to_vec(state).map_err(|e| Error::new(format!("cannot encode the state: {e}")))
}

/// A state written by [`encode`]; `algorithm` names what the bytes should be in the
/// message when they are not.
pub fn decode<T: DeserializeOwned>(bytes: &[u8], algorithm: &str) -> Result<T> {
    serde_json::from_slice(bytes)
        .map_err(|e| Error::new(format!("not a {algorithm} checkpoint ({e})")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_survive_exactly_and_junk_is_named() {
        let values = vec![0.1f64, 1.0 / 3.0, 2.2250738585072014e-308, -7.5e300];
        let back: Vec<f64> = decode(&encode(&values).unwrap(), "toy").unwrap();
        assert_eq!(
            back.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            values.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        let e = decode::<Vec<f64>>(b"junk", "toy").unwrap_err();
        assert!(e.message().starts_with("not a toy checkpoint"), "{e}");
    }
}
