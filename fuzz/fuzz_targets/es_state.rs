//! CMA-ES's and MMES's saved states: loaded or refused, never half-loaded or panicking.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    opof_fuzz::load::<opof_es::CmaEsAlgorithm>("cmaes", data);
    opof_fuzz::load::<opof_es::MmesAlgorithm>("mmes", data);
});
