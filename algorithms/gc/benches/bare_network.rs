//! The floor under a GC training step: `cargo bench -p opof-gc --bench bare_network`.
//! One iteration is what an iteration of `train_step` (one proposal, one training
//! step) needs of the two FCResNets alone, at RandomWalk2D[5]'s shapes (29 features, 4
//! parameters, batch 64), with tch on one thread: the generator's forward pass for the
//! proposal (one problem, no gradient), the critic on stored parameters (forward,
//! backward to its weights), then the generator through the critic with the critic's
//! weights frozen (forward through both, backward to the generator's). No
//! distributions, losses, optimizer or replay buffer: what is left is matrix products
//! and GELUs, the limit a step can approach. The allocator is set as GC sets it.
//! `OPOF_GC_BENCH_DEVICE=cuda` runs it on the GPU (`scripts/check-gpu.sh`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use opof_gc::network::{FcResNet, Params, Shape};
use tch::{Kind, Tensor};

const FEATURES: i64 = 29;
const PARAMETERS: i64 = 4;
const BATCH: i64 = 64;

struct Net {
    params: Params,
    trunk: FcResNet,
}

/// The device of `OPOF_GC_BENCH_DEVICE` (default: the CPU).
fn device() -> tch::Device {
    let text = std::env::var("OPOF_GC_BENCH_DEVICE").unwrap_or_else(|_| "cpu".into());
    opof_gc::device::parse(&text).unwrap()
}

fn net(inputs: i64, outputs: i64, latent: usize) -> Net {
    let mut params = Params::default();
    let shape = Shape {
        latent,
        blocks: 4,
        block_size: 2,
    };
    let trunk = FcResNet::new(&mut params, inputs as usize, outputs as usize, shape);
    params.finish();
    params.to_device(device());
    Net { params, trunk }
}

fn bare(c: &mut Criterion) {
    tch::set_num_threads(1);
    opof_gc::allocator::keep_freed_memory();
    tch::manual_seed(0);
    let mut g = c.benchmark_group("bare_network_step");
    g.throughput(Throughput::Elements(1));
    g.sample_size(20);
    for latent in [64, 128, 256, 512] {
        let generator = net(FEATURES, 2 * PARAMETERS, latent);
        let mut critic = net(FEATURES + PARAMETERS, 2, latent);
        let features = Tensor::rand([BATCH, FEATURES], (Kind::Float, device()));
        let stored = Tensor::rand([BATCH, PARAMETERS], (Kind::Float, device()));
        let one = features.narrow(0, 0, 1);
        g.bench_function(BenchmarkId::from_parameter(latent), |b| {
            b.iter(|| {
                let proposal = tch::no_grad(|| generator.trunk.forward(&generator.params, &one));
                let input = Tensor::cat(&[&features, &stored], 1);
                let loss = critic
                    .trunk
                    .forward(&critic.params, &input)
                    .sum(Kind::Float);
                let critic_grads =
                    Tensor::run_backward(&[loss], critic.params.tensors(), false, false);
                critic.params.set_requires_grad(false);
                let raw = generator.trunk.forward(&generator.params, &features);
                let proposed = raw.narrow(1, 0, PARAMETERS).sigmoid();
                let input = Tensor::cat(&[&features, &proposed], 1);
                let loss = critic
                    .trunk
                    .forward(&critic.params, &input)
                    .sum(Kind::Float);
                let generator_grads =
                    Tensor::run_backward(&[loss], generator.params.tensors(), false, false);
                critic.params.set_requires_grad(true);
                // A GPU runs its kernels asynchronously: time them, not their launch.
                if let tch::Device::Cuda(n) = device() {
                    tch::Cuda::synchronize(n as i64);
                }
                (proposal, critic_grads, generator_grads)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bare);
criterion_main!(benches);
