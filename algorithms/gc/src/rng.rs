//! libtorch has one random generator per process. [`seeded`] seeds it and holds it
//! until the returned guard drops, so a draw is reproducible even while other `Gc`
//! instances (a second run in the same host, or parallel tests) draw on other threads.

use std::sync::{Mutex, MutexGuard};

static TORCH_RNG: Mutex<()> = Mutex::new(());

/// Exclusive use of libtorch's generator, seeded; released on drop.
pub struct SeededRng(#[allow(dead_code)] MutexGuard<'static, ()>);

/// Waits for libtorch's generator, seeds it with `seed` and holds it until the guard
/// drops. Do not call it again on the same thread while holding a guard.
pub fn seeded(seed: u64) -> SeededRng {
    let held = TORCH_RNG
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    tch::manual_seed(seed as i64);
    SeededRng(held)
}

#[cfg(test)]
mod tests {
    use super::*;
    use tch::Tensor;

    fn draw(seed: u64) -> Vec<f32> {
        let _rng = seeded(seed);
        Vec::<f32>::try_from(Tensor::rand([64], tch::kind::FLOAT_CPU)).unwrap()
    }

    #[test]
    fn the_same_seed_gives_the_same_draw_while_other_threads_draw() {
        let first = draw(7);
        let others: Vec<_> = (0..4)
            .map(|t| {
                std::thread::spawn(move || {
                    for _ in 0..50 {
                        draw(100 + t);
                    }
                })
            })
            .collect();
        for _ in 0..50 {
            assert_eq!(draw(7), first);
        }
        for other in others {
            other.join().unwrap();
        }
        assert_ne!(draw(8), first);
    }
}
