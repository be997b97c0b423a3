//! The particle belief (`docs/original/pomdp.md` §2.2): a fixed number of equally weighted
//! particles, updated by sampling each live particle's successor, weighting it by the
//! observation's likelihood and resampling multinomially, on every update.

use opof_sdk::rand::{
    distributions::{Distribution, WeightedIndex},
    rngs::SmallRng,
    Rng,
};

use crate::task::Task;

/// Particles of the belief in both tasks.
pub const PARTICLES: usize = 10_000;

/// Particles drawn to estimate a belief's error against the true state.
pub const ERROR_SAMPLES: usize = 100;

/// A particle belief over the states of task `T`.
#[derive(Clone, Debug, PartialEq)]
pub struct Belief<T: Task> {
    particles: Vec<T::State>,
}

impl<T: Task> Belief<T>
where
    T::State: PartialEq + std::fmt::Debug,
{
    /// `count` independent draws from the task's prior.
    pub fn initial(task: &T, count: usize, rng: &mut SmallRng) -> Self {
        Belief {
            particles: (0..count).map(|_| task.sample_prior(rng)).collect(),
        }
    }

    /// A belief of these particles.
    pub fn from_particles(particles: Vec<T::State>) -> Self {
        Belief { particles }
    }

    /// The particles.
    pub fn particles(&self) -> &[T::State] {
        &self.particles
    }

    /// One particle, uniformly at random.
    pub fn sample<'a>(&'a self, rng: &mut SmallRng) -> &'a T::State {
        &self.particles[rng.gen_range(0..self.particles.len())]
    }

    /// Whether every particle is terminal.
    pub fn is_terminal(&self) -> bool {
        self.particles.iter().all(T::is_terminal)
    }

    /// Redraws all the particles uniformly, with replacement, from the live ones; a
    /// belief with none stays as it is.
    pub fn resample_non_terminal(&mut self, rng: &mut SmallRng) {
        if let Some(resampled) = self.resampled_live(rng) {
            self.particles = resampled;
        }
    }

    /// The belief [`resample_non_terminal`](Self::resample_non_terminal) makes, built
    /// without first copying this one (the same random draws).
    pub fn non_terminal_resampled(&self, rng: &mut SmallRng) -> Belief<T> {
        match self.resampled_live(rng) {
            Some(particles) => Belief { particles },
            None => Belief {
                particles: self.particles.clone(),
            },
        }
    }

    /// As many particles as now, drawn uniformly from the live ones; `None` if none is.
    fn resampled_live(&self, rng: &mut SmallRng) -> Option<Vec<T::State>> {
        let n = self.particles.len();
        if !self.particles.iter().any(T::is_terminal) {
            // Every particle is live (a decoded belief always is): the same draws
            // without the list of live ones.
            return Some(
                (0..n)
                    .map(|_| self.particles[rng.gen_range(0..n)].clone())
                    .collect(),
            );
        }
        let live: Vec<&T::State> = self
            .particles
            .iter()
            .filter(|p| !T::is_terminal(p))
            .collect();
        if live.is_empty() {
            return None;
        }
        Some(
            (0..n)
                .map(|_| live[rng.gen_range(0..live.len())].clone())
                .collect(),
        )
    }

    /// The update after `action` and `observation` (one primitive step). Terminal
    /// particles are dropped, each live one steps to a successor scored by the
    /// observation, and the belief is resampled from the successors by their softmax
    /// weights, even when all are equal (as the original, whose beliefs thin out in the
    /// dark; `docs/original/pomdp.md` §2.2).
    ///
    /// When no successor can explain the observation (every log-likelihood is −∞) the
    /// original's softmax is NaN and its resampler returns the first successor every time;
    /// this port does the same, so the belief collapses onto that successor (the faithful
    /// reading, `docs/original/pomdp.md` §2.2). A belief with no live particle is left as
    /// it is.
    pub fn update(
        &mut self,
        task: &T,
        action: T::Action,
        observation: &T::Observation,
        rng: &mut SmallRng,
    ) {
        let (successors, log_likelihoods): (Vec<T::State>, Vec<f32>) = self
            .particles
            .iter()
            .filter(|p| !T::is_terminal(p))
            .map(|p| {
                let step = task.step(p, action, Some(observation), rng);
                (step.next, step.log_likelihood)
            })
            .unzip();
        if successors.is_empty() {
            return;
        }
        let count = self.particles.len();
        let most = log_likelihoods
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max);
        if most == f32::NEG_INFINITY {
            self.particles = vec![successors[0].clone(); count];
            return;
        }
        let weights: Vec<f32> = log_likelihoods.iter().map(|l| (l - most).exp()).collect();
        let index = WeightedIndex::new(&weights).expect("the largest weight is 1");
        self.particles = (0..count)
            .map(|_| successors[index.sample(rng)].clone())
            .collect();
    }

    /// The mean of `error(particle)` over [`ERROR_SAMPLES`] uniformly drawn particles.
    pub fn error(&self, error: impl Fn(&T::State) -> f64, rng: &mut SmallRng) -> f64 {
        (0..ERROR_SAMPLES)
            .map(|_| error(self.sample(rng)))
            .sum::<f64>()
            / ERROR_SAMPLES as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light_dark::{Action, LightDark, State};
    use opof_sdk::rand::SeedableRng;

    fn task() -> LightDark {
        LightDark {
            goal: [3.0, 0.0],
            light_x: -3.0,
            start_mean: [0.0, 0.0],
        }
    }

    #[test]
    fn the_initial_belief_follows_the_prior() {
        let mut rng = SmallRng::seed_from_u64(1);
        let belief = Belief::initial(&task(), PARTICLES, &mut rng);
        assert_eq!(belief.particles().len(), PARTICLES);
        let mean_x: f32 = belief
            .particles()
            .iter()
            .map(|p| p.position[0])
            .sum::<f32>()
            / PARTICLES as f32;
        let var_x: f32 = belief
            .particles()
            .iter()
            .map(|p| (p.position[0] - mean_x).powi(2))
            .sum::<f32>()
            / PARTICLES as f32;
        assert!(
            mean_x.abs() < 0.05 && (var_x - 1.0).abs() < 0.05,
            "{mean_x} {var_x}"
        );
        assert!(!belief.is_terminal());
    }

    #[test]
    fn an_observation_in_the_light_concentrates_the_belief() {
        let mut rng = SmallRng::seed_from_u64(2);
        let t = LightDark {
            light_x: 0.0,
            ..task()
        };
        let mut belief = Belief::initial(&t, PARTICLES, &mut rng);
        // The robot, at (0, 0) after moving, is seen at (0.02, -0.01).
        belief.update(&t, Action::Move(0.0), &Some([0.02, -0.01]), &mut rng);
        let err = belief.error(
            |p| ((p.position[0] - 0.02).powi(2) + (p.position[1] + 0.01).powi(2)).sqrt() as f64,
            &mut rng,
        );
        assert!(err < 0.25, "{err}");
        // Every survivor is in the light: a dark particle cannot explain a sighting.
        assert!(belief.particles().iter().all(|p| t.in_light(p.position)));
    }

    #[test]
    fn darkness_keeps_every_particle_live_and_resamples_anyway() {
        let mut rng = SmallRng::seed_from_u64(3);
        let t = LightDark {
            light_x: 40.0,
            ..task()
        };
        let mut belief = Belief::initial(&t, 1000, &mut rng);
        belief.update(&t, Action::Move(0.0), &None, &mut rng);
        let distinct: std::collections::HashSet<[u32; 2]> = belief
            .particles()
            .iter()
            .map(|p| p.position.map(f32::to_bits))
            .collect();
        // A bootstrap of 1000 keeps about 63 % of them.
        assert!((550..720).contains(&distinct.len()), "{}", distinct.len());
    }

    #[test]
    fn an_impossible_observation_collapses_onto_the_first_successor() {
        let mut rng = SmallRng::seed_from_u64(4);
        let t = LightDark {
            light_x: 40.0,
            ..task()
        };
        let mut belief = Belief::initial(&t, 500, &mut rng);
        let first = belief.particles()[0];
        // Everyone is in the dark, yet the robot was seen.
        belief.update(&t, Action::Move(0.0), &Some([0.0, 0.0]), &mut rng);
        let expected = State {
            step: 1,
            position: [first.position[0] + 0.5, first.position[1]],
            ..first
        };
        assert!(belief.particles().iter().all(|p| *p == expected));
    }

    #[test]
    fn terminal_particles_are_dropped_and_resampling_keeps_the_live() {
        let mut rng = SmallRng::seed_from_u64(5);
        let t = task();
        let live = State {
            step: 0,
            position: [0.0, 0.0],
            terminal: false,
            failure: false,
        };
        let done = State {
            terminal: true,
            ..live
        };
        let mut belief = Belief::<LightDark>::from_particles(vec![done, live, done, done]);
        belief.resample_non_terminal(&mut rng);
        assert!(belief.particles().iter().all(|p| *p == live));
        let mut ended = Belief::<LightDark>::from_particles(vec![done; 3]);
        assert!(ended.is_terminal());
        ended.update(&t, Action::Stop, &None, &mut rng);
        assert_eq!(ended.particles(), &[done; 3]);
    }
}
