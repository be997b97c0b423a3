//! Data that comes back from a plugin or a worker process: tensors whose shape and
//! data may disagree, JSON manifests and infos, package manifests, and the frames of
//! isolated workers. Each is decoded or refused with a message, never a panic.
#![no_main]

use abi_stable::std_types::RVec;
use libfuzzer_sys::fuzz_target;
use opof_host::{isolate::protocol, plugins::registry::PackageManifest};
use opof_sdk::{
    abi::{parameters_from_ffi, RProblem, RTensor},
    AlgorithmInfo, DomainInfo, Manifest, Problem,
};

/// A tensor from bytes: a rank, that many dimensions, then the values.
fn tensor(data: &[u8]) -> RTensor {
    let rank = data.first().map_or(0, |r| (r % 4) as usize);
    let dims = data.get(1..).unwrap_or(&[]);
    let shape: Vec<u64> = dims
        .chunks(8)
        .take(rank)
        .map(|c| {
            let mut b = [0u8; 8];
            b[..c.len()].copy_from_slice(c);
            u64::from_le_bytes(b) % (1 << (c[0] % 40))
        })
        .collect();
    let values: Vec<f32> = dims
        .get(8 * rank..)
        .unwrap_or(&[])
        .chunks_exact(4)
        .take(1 << 12)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    RTensor {
        shape: RVec::from(shape),
        data: RVec::from(values),
    }
}

fuzz_target!(|data: &[u8]| {
    let t = tensor(data);
    let _ = opof_sdk::Tensor::try_from(&t);
    let _ = parameters_from_ffi(&RVec::from(vec![t.clone()]));
    let _ = Problem::try_from(&RProblem {
        id: 1,
        features: RVec::from(vec![t]),
        payload: RVec::from(data.to_vec()),
    });
    let _ = serde_json::from_slice::<Manifest>(data);
    let _ = serde_json::from_slice::<DomainInfo>(data);
    let _ = serde_json::from_slice::<AlgorithmInfo>(data);
    let _ = serde_json::from_slice::<PackageManifest>(data);
    let mut input = data;
    while let Ok(Some(_)) = protocol::read_frame::<protocol::Response>(&mut input) {}
    let mut input = data;
    while let Ok(Some(_)) = protocol::read_frame::<protocol::Request>(&mut input) {}
});
