//! DESPOT (Ye, Somani, Hsu, Lee, JAIR 2017) as the POMDP domain configures it
//! (`docs/original/pomdp.md` §6): K determinized scenarios, a random-action default policy
//! for lower bounds, the task's heuristic for upper bounds, λ = 0 (no pruning), trials
//! guided by the weighted excess uncertainty, and backups that only tighten the bounds.
//!
//! The model is any [`Model`]: a determinized step on a macro-action index. The search
//! is deterministic given its seed when it runs a fixed number of trials.

use std::{
    collections::BTreeMap,
    time::{Duration, Instant},
};

use opof_sdk::rand::{rngs::SmallRng, Rng, SeedableRng};

/// What DESPOT needs of a problem.
pub trait Model {
    /// A world state.
    type State: Clone;
    /// The key observation branches are told apart by.
    type Key: Ord + Clone;

    /// The number of actions.
    fn actions(&self) -> usize;

    /// Steps `state` with `action`, all its randomness drawn from `random` (a scenario's
    /// number at this depth): the same `(state, random, action)` always gives the same
    /// result. Returns the (discounted, within the action) reward, the observation key
    /// and whether the new state is terminal.
    fn step(&self, state: &mut Self::State, random: f64, action: usize) -> (f64, Self::Key, bool);

    /// An upper bound of the value of `state` (0 for a terminal one).
    fn upper_bound(&self, state: &Self::State) -> f64;
}

/// How long a search runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// Trials while the time of trials and backups, extrapolated by one more average
    /// trial, stays under this (the original's 100 ms).
    Time(Duration),
    /// Exactly this many trials (fewer if the root's gap closes): deterministic.
    Trials(u64),
}

/// The settings of a search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Tree levels `D`.
    pub depth: usize,
    /// The discount per level (`γ^L`).
    pub discount: f64,
    /// The target-gap fraction ξ of the weighted excess uncertainty.
    pub xi: f64,
    /// The budget.
    pub budget: Budget,
}

/// The chosen action and what the search learned.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// The action.
    pub action: usize,
    /// The root's lower bound: the estimated return of the best policy found.
    pub value: f64,
    /// The root's upper bound when the search stopped.
    pub upper: f64,
    /// V-node expansions.
    pub nodes: u64,
    /// The deepest node a trial step began at.
    pub depth: usize,
    /// Trials run.
    pub trials: u64,
}

/// A particle of the tree: a state, its weight and its scenario.
#[derive(Clone)]
struct Particle<S> {
    state: S,
    weight: f64,
    scenario: usize,
}

struct VNode<M: Model> {
    particles: Vec<Particle<M::State>>,
    depth: usize,
    default: (usize, f64),
    lower: f64,
    upper: f64,
    /// Q-nodes, one per action, once expanded.
    children: Vec<usize>,
    parent: Option<usize>,
}

struct QNode<M: Model> {
    step_reward: f64,
    lower: f64,
    upper: f64,
    children: BTreeMap<M::Key, usize>,
    parent: usize,
}

struct Search<'a, M: Model> {
    model: &'a M,
    config: Config,
    /// `streams[scenario][depth]`.
    streams: Vec<Vec<f64>>,
    /// The default policy's random actions.
    rng: SmallRng,
    vnodes: Vec<VNode<M>>,
    qnodes: Vec<QNode<M>>,
    nodes: u64,
    deepest: usize,
}

/// Searches from `scenarios` (the K states drawn from the belief, weighted 1/K) and
/// returns the action to take. `seed` seeds the scenario streams and the default
/// policy.
pub fn search<M: Model>(
    model: &M,
    scenarios: Vec<M::State>,
    config: &Config,
    seed: u64,
) -> Decision {
    let mut rng = SmallRng::seed_from_u64(seed);
    let k = scenarios.len().max(1);
    let streams = (0..k)
        .map(|_| (0..config.depth).map(|_| rng.gen::<f64>()).collect())
        .collect();
    let particles = scenarios
        .into_iter()
        .enumerate()
        .map(|(scenario, state)| Particle {
            state,
            weight: 1.0 / k as f64,
            scenario,
        })
        .collect();
    let mut search = Search {
        model,
        config: *config,
        streams,
        rng,
        vnodes: Vec::new(),
        qnodes: Vec::new(),
        nodes: 0,
        deepest: 0,
    };
    let root = search.new_vnode(particles, 0, None);
    let mut trials = 0u64;
    let mut used = Duration::ZERO;
    loop {
        let gap = search.gap(root);
        let more = match config.budget {
            Budget::Trials(n) => trials < n,
            Budget::Time(limit) => {
                trials == 0
                    || used.as_secs_f64() * (trials + 1) as f64 / (trials as f64)
                        < limit.as_secs_f64()
            }
        };
        if trials > 0 && (!more || gap <= 1e-6) {
            break;
        }
        let started = Instant::now();
        let leaf = search.trial(root);
        search.backup(leaf);
        used += started.elapsed();
        trials += 1;
    }
    search.decide(root, trials)
}

impl<M: Model> Search<'_, M> {
    fn weight(&self, v: usize) -> f64 {
        self.vnodes[v].particles.iter().map(|p| p.weight).sum()
    }

    fn gap(&self, v: usize) -> f64 {
        self.vnodes[v].upper - self.vnodes[v].lower
    }

    fn weu(&self, v: usize) -> f64 {
        self.gap(v) - self.config.xi * self.weight(v) * self.gap(0)
    }

    /// The default policy from `depth`: one random action for the whole particle set,
    /// the successors grouped by observation, recursively to the horizon. Returns the
    /// value and the first action.
    fn rollout(
        &mut self,
        particles: &[Particle<M::State>],
        depth: usize,
        length: usize,
    ) -> (f64, usize) {
        if depth >= self.config.depth || length >= self.config.depth {
            return (0.0, 0);
        }
        let action = self.rng.gen_range(0..self.model.actions());
        let mut value = 0.0;
        let mut groups: BTreeMap<M::Key, Vec<Particle<M::State>>> = BTreeMap::new();
        for particle in particles {
            let mut next = particle.clone();
            let random = self.streams[particle.scenario][depth];
            let (reward, key, terminal) = self.model.step(&mut next.state, random, action);
            value += particle.weight * reward;
            if !terminal {
                groups.entry(key).or_default().push(next);
            }
        }
        for group in groups.values() {
            value += self.config.discount * self.rollout(group, depth + 1, length + 1).0;
        }
        (value, action)
    }

    /// A V-node with its bounds initialized (`docs/original/pomdp.md` §6.2).
    fn new_vnode(
        &mut self,
        particles: Vec<Particle<M::State>>,
        depth: usize,
        parent: Option<usize>,
    ) -> usize {
        let scale = self.config.discount.powi(depth as i32);
        let (value, action) = self.rollout(&particles, depth, 0);
        let lower = scale * value;
        let mut upper = scale
            * particles
                .iter()
                .map(|p| p.weight * self.model.upper_bound(&p.state))
                .sum::<f64>();
        if upper < lower || depth + 1 == self.config.depth {
            upper = lower;
        }
        self.vnodes.push(VNode {
            particles,
            depth,
            default: (action, lower),
            lower,
            upper,
            children: Vec::new(),
            parent,
        });
        self.vnodes.len() - 1
    }

    fn expand(&mut self, v: usize) {
        let depth = self.vnodes[v].depth;
        let scale = self.config.discount.powi(depth as i32);
        let particles = std::mem::take(&mut self.vnodes[v].particles);
        for action in 0..self.model.actions() {
            let mut reward_sum = 0.0;
            let mut groups: BTreeMap<M::Key, Vec<Particle<M::State>>> = BTreeMap::new();
            for particle in &particles {
                let mut next = particle.clone();
                let random = self.streams[particle.scenario][depth];
                let (reward, key, terminal) = self.model.step(&mut next.state, random, action);
                reward_sum += particle.weight * reward;
                if !terminal {
                    groups.entry(key).or_default().push(next);
                }
            }
            let q = self.qnodes.len();
            let step_reward = scale * reward_sum;
            self.qnodes.push(QNode {
                step_reward,
                lower: step_reward,
                upper: step_reward,
                children: BTreeMap::new(),
                parent: v,
            });
            for (key, group) in groups {
                let child = self.new_vnode(group, depth + 1, Some(q));
                let (lower, upper) = (self.vnodes[child].lower, self.vnodes[child].upper);
                let node = &mut self.qnodes[q];
                node.lower += lower;
                node.upper += upper;
                node.children.insert(key, child);
            }
            self.vnodes[v].children.push(q);
        }
        self.vnodes[v].particles = particles;
    }

    fn trial(&mut self, root: usize) -> usize {
        let mut cur = root;
        loop {
            self.deepest = self.deepest.max(self.vnodes[cur].depth);
            if self.gap(cur) == 0.0 {
                break;
            }
            if self.vnodes[cur].children.is_empty() {
                self.expand(cur);
                self.nodes += 1;
            }
            let children = &self.vnodes[cur].children;
            let mut best = children[0];
            for &q in &children[1..] {
                if self.qnodes[q].upper > self.qnodes[best].upper {
                    best = q;
                }
            }
            let mut next = None;
            let mut most = f64::NEG_INFINITY;
            for &child in self.qnodes[best].children.values() {
                let weu = self.weu(child);
                if weu >= most {
                    most = weu;
                    next = Some(child);
                }
            }
            let Some(next) = next else {
                break;
            };
            cur = next;
            if !(self.vnodes[cur].depth < self.config.depth && self.weu(cur) > 0.0) {
                break;
            }
        }
        cur
    }

    fn backup(&mut self, leaf: usize) {
        let mut v = leaf;
        loop {
            if !self.vnodes[v].children.is_empty() {
                let node = &self.vnodes[v];
                let (mut lower, mut upper) = (node.default.1, node.default.1);
                for &q in &node.children {
                    lower = lower.max(self.qnodes[q].lower);
                    upper = upper.max(self.qnodes[q].upper);
                }
                let node = &mut self.vnodes[v];
                node.lower = node.lower.max(lower);
                node.upper = node.upper.min(upper);
            }
            let Some(q) = self.vnodes[v].parent else {
                break;
            };
            let node = &self.qnodes[q];
            let lower = node.step_reward
                + node
                    .children
                    .values()
                    .map(|&c| self.vnodes[c].lower)
                    .sum::<f64>();
            let upper = node.step_reward
                + node
                    .children
                    .values()
                    .map(|&c| self.vnodes[c].upper)
                    .sum::<f64>();
            let node = &mut self.qnodes[q];
            node.lower = node.lower.max(lower);
            node.upper = node.upper.min(upper);
            v = node.parent;
        }
    }

    fn decide(&self, root: usize, trials: u64) -> Decision {
        let node = &self.vnodes[root];
        let mut action = node.default.0;
        let mut value = f64::NEG_INFINITY;
        for (a, &q) in node.children.iter().enumerate() {
            if self.qnodes[q].lower > value {
                value = self.qnodes[q].lower;
                action = a;
            }
        }
        if node.default.1 > value {
            (action, value) = node.default;
        }
        Decision {
            action,
            value,
            upper: node.upper,
            nodes: self.nodes,
            depth: self.deepest,
            trials,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain: action 1 moves one cell right (reward −1), action 0 stops: +10 at cell
    /// 3, −10 elsewhere. The best is three moves then stop.
    struct Chain;

    impl Model for Chain {
        type State = (u32, bool);
        type Key = u32;

        fn actions(&self) -> usize {
            2
        }

        fn step(&self, state: &mut (u32, bool), _random: f64, action: usize) -> (f64, u32, bool) {
            if action == 0 {
                state.1 = true;
                return (if state.0 == 3 { 10.0 } else { -10.0 }, 0, true);
            }
            state.0 += 1;
            (-1.0, state.0, false)
        }

        fn upper_bound(&self, state: &(u32, bool)) -> f64 {
            if state.1 {
                0.0
            } else {
                10.0
            }
        }
    }

    fn config(trials: u64) -> Config {
        Config {
            depth: 6,
            discount: 1.0,
            xi: 0.95,
            budget: Budget::Trials(trials),
        }
    }

    #[test]
    fn finds_the_best_plan_of_a_known_chain() {
        let decision = search(&Chain, vec![(0, false); 4], &config(200), 1);
        assert_eq!(decision.action, 1);
        assert!((decision.value - 7.0).abs() < 1e-9, "{decision:?}");
        // The bounds met: the value is exact.
        assert!(
            (decision.upper - decision.value).abs() < 1e-6,
            "{decision:?}"
        );
        let at_goal = search(&Chain, vec![(3, false); 4], &config(200), 1);
        assert_eq!((at_goal.action, at_goal.value), (0, 10.0));
    }

    #[test]
    fn bounds_only_tighten_and_a_fixed_trial_budget_is_deterministic() {
        let a = search(&Chain, vec![(0, false); 3], &config(3), 9);
        let b = search(&Chain, vec![(0, false); 3], &config(3), 9);
        assert_eq!(a, b);
        assert!(a.value <= a.upper + 1e-12);
        assert!(a.trials <= 3 && a.nodes >= 1);
    }

    #[test]
    fn a_time_budget_runs_at_least_one_trial() {
        let config = Config {
            budget: Budget::Time(Duration::ZERO),
            ..config(0)
        };
        let decision = search(&Chain, vec![(0, false); 2], &config, 0);
        assert_eq!(decision.trials, 1);
    }
}
