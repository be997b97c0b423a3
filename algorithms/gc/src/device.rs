//! Where GC's tensors live: `device=cpu` (the default), `cuda` or `cuda:N`. The
//! networks, their optimizer state, the temperatures and every batch go to the device;
//! what crosses to the host (parameters for planner calls, diagnostics, checkpoints)
//! comes back to the CPU in one transfer per tensor, so checkpoints are the same
//! whichever device wrote them.

use std::sync::OnceLock;

use opof_sdk::{bail, Result};
use tch::Device;

/// Loads libtorch's CUDA backend, once; whether it is there. The linker may leave
/// `libtorch_cuda.so` out of the plugin (nothing calls into it by name), and its
/// static initialisers are what register CUDA with libtorch, so it is opened here
/// (found through the plugin's RUNPATH to libtorch); the CPU build has none.
fn cuda_backend() -> bool {
    static LOADED: OnceLock<bool> = OnceLock::new();
    *LOADED.get_or_init(|| {
        // SAFETY: the name is a NUL-terminated literal. The handle is kept open for the
        // life of the process (never closed), as libtorch's own libraries are.
        let handle = unsafe {
            libc::dlopen(
                c"libtorch_cuda.so".as_ptr(),
                libc::RTLD_NOW | libc::RTLD_GLOBAL,
            )
        };
        !handle.is_null()
    })
}

/// Reads a `device` argument; refuses a CUDA device this process cannot use, in one
/// line that says whether the libtorch build or the GPU is missing.
pub fn parse(text: &str) -> Result<Device> {
    let ordinal = match text {
        "cpu" => return Ok(Device::Cpu),
        "cuda" => 0,
        other => match other.strip_prefix("cuda:").map(str::parse::<usize>) {
            Some(Ok(n)) => n,
            _ => bail!("gc's device must be cpu, cuda or cuda:N, got {other}"),
        },
    };
    if !cuda_backend() || !tch::utils::has_cuda() {
        bail!(
            "gc[device={text}] needs the CUDA build of libtorch, and this one is the CPU build: install it with scripts/install-libtorch.sh --cuda, rebuild, or use device=cpu"
        );
    }
    let count = usize::try_from(tch::Cuda::device_count()).unwrap_or(0);
    if count == 0 {
        bail!(
            "gc[device={text}] needs a GPU, and this machine has none that CUDA can use (the CUDA libtorch is installed): use device=cpu"
        );
    }
    if ordinal >= count {
        bail!(
            "gc[device={text}]: this machine has {count} GPU(s), cuda:0 to cuda:{}",
            count - 1
        );
    }
    Ok(Device::Cuda(ordinal))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cpu_is_the_default_and_a_missing_gpu_is_named() {
        assert_eq!(parse("cpu").unwrap(), Device::Cpu);
        assert!(parse("gpu")
            .unwrap_err()
            .to_string()
            .contains("cpu, cuda or cuda:N"));
        assert!(parse("cuda:x").is_err());
        if !tch::Cuda::is_available() {
            let message = parse("cuda").unwrap_err().to_string();
            let says_which = message.contains("CPU build") || message.contains("has none");
            assert!(says_which, "{message}");
        }
    }
}
