//! `Forest`: the random forest surrogate of SMAC3 (pyrfr's binary RSS forest,
//! `docs/original/algorithms.md` §4): bootstrapped trees grown breadth-first on every
//! feature, random thresholds
//! between the best cut's neighbours, and with `log_y` predictions that average each
//! leaf in the original scale and take mean and variance across trees.

use rand_chacha::{rand_core::SeedableRng, ChaCha8Rng};
use rand_distr::{Distribution, Uniform};
use rayon::prelude::*;

use opof_sdk::rand::{seq::SliceRandom, Rng};

/// Values closer than this on a feature are one value to the split search.
const SAME_VALUE: f64 = 1e-6;
/// Responses within this of the first make a node pure.
const PURITY: f64 = 1e-8;
/// pyrfr's depth and node limits (2²⁰ each).
const MAX_DEPTH: usize = 1 << 20;
const MAX_NODES: usize = 1 << 20;

/// A fitted forest.
#[derive(Clone, Debug)]
pub struct Forest {
    trees: Vec<Tree>,
}

#[derive(Clone, Debug)]
struct Tree {
    nodes: Vec<Node>,
}

#[derive(Clone, Debug)]
enum Node {
    Split {
        feature: usize,
        threshold: f64,
        left: usize,
        right: usize,
    },
    /// The responses of the leaf's distinct points.
    Leaf { values: Vec<f64> },
}

/// The best cut found on a node: feature, threshold and where the sorted points split.
struct Cut {
    feature: usize,
    threshold: f64,
    loss: f64,
}

impl Forest {
    /// Fits `trees` trees to rows `x` (all of one length) and responses `y`.
    /// Each tree draws from its own generator seeded from `rng`, so the forest is the
    /// same however the trees are scheduled on threads.
    pub fn fit(x: &[Vec<f64>], y: &[f64], trees: usize, rng: &mut ChaCha8Rng) -> Forest {
        assert_eq!(x.len(), y.len(), "one response per row");
        let seeds: Vec<u64> = (0..trees).map(|_| rng.gen()).collect();
        let trees = seeds
            .par_iter()
            .map(|&s| Tree::fit(x, y, &mut ChaCha8Rng::seed_from_u64(s)))
            .collect();
        Forest { trees }
    }

    /// The predictive mean and variance (across trees, at least `1e-10`) at `point`.
    pub fn predict(&self, point: &[f64]) -> (f64, f64) {
        let per_tree: Vec<f64> = self.trees.iter().map(|t| t.predict(point)).collect();
        let n = per_tree.len() as f64;
        let mean = per_tree.iter().sum::<f64>() / n;
        let var = per_tree.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        (
            mean,
            if var.is_nan() || var < 1e-10 {
                1e-10
            } else {
                var
            },
        )
    }
}

impl Tree {
    /// Grows a tree breadth-first. Each feature's points are sorted once; a node is a
    /// range of positions that holds the same points in every feature's order, and a
    /// split partitions each order stably, so no node ever sorts again.
    fn fit(x: &[Vec<f64>], y: &[f64], rng: &mut ChaCha8Rng) -> Tree {
        let n = x.len();
        let features = x.first().map_or(0, Vec::len);
        // Bootstrap: a point's weight is how often it was drawn.
        let mut weight = vec![0u32; n];
        if n > 0 {
            let pick = Uniform::new(0, n);
            for _ in 0..n {
                weight[pick.sample(rng)] += 1;
            }
        }
        let drawn: Vec<usize> = (0..n).filter(|&i| weight[i] > 0).collect();
        let mut sorted: Vec<Vec<usize>> = (0..features)
            .map(|f| {
                let mut order = drawn.clone();
                order.sort_by(|&a, &b| x[a][f].total_cmp(&x[b][f]));
                order
            })
            .collect();
        let mut nodes = vec![Node::Leaf { values: vec![] }];
        let mut queue = std::collections::VecDeque::from([(0usize, 0usize, drawn.len(), 0usize)]);
        let mut feature_order: Vec<usize> = (0..features).collect();
        let mut goes_left = vec![false; n];
        let mut scratch = Vec::with_capacity(drawn.len());
        while let Some((id, lo, hi, depth)) = queue.pop_front() {
            let points = if features > 0 {
                &sorted[0][lo..hi]
            } else {
                &drawn[lo..hi]
            };
            let total: u32 = points.iter().map(|&i| weight[i]).sum();
            let pure = points
                .iter()
                .all(|&i| (y[i] - y[points[0]]).abs() <= PURITY);
            let splittable = depth < MAX_DEPTH
                && points.len() >= 2
                && total >= 2
                && !pure
                && nodes.len() + 2 <= MAX_NODES;
            let cut = if splittable {
                feature_order.shuffle(rng);
                let node: Vec<&[usize]> = sorted.iter().map(|o| &o[lo..hi]).collect();
                best_cut(x, y, &weight, &node, &feature_order, rng)
            } else {
                None
            };
            let Some(cut) = cut else {
                nodes[id] = Node::Leaf {
                    values: points.iter().map(|&i| y[i]).collect(),
                };
                continue;
            };
            for &i in points {
                goes_left[i] = x[i][cut.feature] <= cut.threshold;
            }
            let left = points.iter().filter(|&&i| goes_left[i]).count();
            for order in &mut sorted {
                scratch.clear();
                scratch.extend(order[lo..hi].iter().filter(|&&i| goes_left[i]));
                scratch.extend(order[lo..hi].iter().filter(|&&i| !goes_left[i]));
                order[lo..hi].copy_from_slice(&scratch);
            }
            let (l, r) = (nodes.len(), nodes.len() + 1);
            nodes.push(Node::Leaf { values: vec![] });
            nodes.push(Node::Leaf { values: vec![] });
            nodes[id] = Node::Split {
                feature: cut.feature,
                threshold: cut.threshold,
                left: l,
                right: r,
            };
            queue.push_back((l, lo, lo + left, depth + 1));
            queue.push_back((r, lo + left, hi, depth + 1));
        }
        Tree { nodes }
    }

    /// `ln(mean exp(v) + 1e-10)` over the leaf's values: `log_y` averaging.
    fn predict(&self, point: &[f64]) -> f64 {
        let mut id = 0;
        loop {
            match &self.nodes[id] {
                Node::Split {
                    feature,
                    threshold,
                    left,
                    right,
                } => {
                    id = if point[*feature] > *threshold {
                        *right
                    } else {
                        *left
                    }
                }
                Node::Leaf { values } => {
                    let mean =
                        values.iter().map(|v| v.exp()).sum::<f64>() / values.len().max(1) as f64;
                    return (mean + 1e-10).ln();
                }
            }
        }
    }
}

/// The weighted-variance-minimising cut over `features` (in that order; earlier
/// features win ties), or `None` if no feature separates the points. `sorted[f]`
/// holds the node's points sorted by feature `f`.
fn best_cut(
    x: &[Vec<f64>],
    y: &[f64],
    weight: &[u32],
    sorted: &[&[usize]],
    features: &[usize],
    rng: &mut ChaCha8Rng,
) -> Option<Cut> {
    let (mut w_all, mut s_all, mut ss_all) = (0.0, 0.0, 0.0);
    for &i in sorted[0] {
        let w = weight[i] as f64;
        w_all += w;
        s_all += w * y[i];
        ss_all += w * y[i] * y[i];
    }
    let mut best: Option<(Cut, f64, f64)> = None;
    for &f in features {
        let sorted = sorted[f];
        let (mut wl, mut sl, mut ssl) = (0.0, 0.0, 0.0);
        let mut k = 0;
        while k < sorted.len() {
            // One run of values within SAME_VALUE of its first.
            let start = x[sorted[k]][f];
            while k < sorted.len() && x[sorted[k]][f] - start <= SAME_VALUE {
                let i = sorted[k];
                let w = weight[i] as f64;
                wl += w;
                sl += w * y[i];
                ssl += w * y[i] * y[i];
                k += 1;
            }
            if k == sorted.len() {
                break;
            }
            let (wr, sr, ssr) = (w_all - wl, s_all - sl, ss_all - ssl);
            let loss = (ssl - sl * sl / wl) + (ssr - sr * sr / wr);
            if best.as_ref().is_none_or(|(b, _, _)| loss < b.loss) {
                let (lo, hi) = (x[sorted[k - 1]][f], x[sorted[k]][f]);
                best = Some((
                    Cut {
                        feature: f,
                        threshold: lo,
                        loss,
                    },
                    lo,
                    hi,
                ));
            }
        }
    }
    best.map(|(mut cut, lo, hi)| {
        // The threshold is uniform between just above the left value and the right one.
        let low = lo + SAME_VALUE;
        cut.threshold = if low < hi {
            rng.gen_range(low..hi)
        } else {
            (lo + hi) / 2.0
        };
        cut
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;

    #[test]
    fn a_step_function_is_learnt_and_uncertain_only_near_the_step() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let x: Vec<Vec<f64>> = (0..200).map(|i| vec![i as f64 / 200.0, 0.5]).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|r| if r[0] < 0.5 { -3.0 } else { -1.0 })
            .collect();
        let forest = Forest::fit(&x, &y, 10, &mut rng);
        let (low, low_var) = forest.predict(&[0.1, 0.5]);
        let (high, _) = forest.predict(&[0.9, 0.5]);
        assert!((low - (-3.0f64).exp().ln()).abs() < 1e-6, "{low}");
        assert!((high + 1.0).abs() < 1e-6, "{high}");
        assert_eq!(low_var, 1e-10, "every tree agrees far from the step");
    }

    #[test]
    fn predictions_average_leaves_in_the_original_scale() {
        // Two identical points with different responses cannot be split: one leaf.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let x = vec![vec![0.5], vec![0.5]];
        let y = vec![-1.0, -2.0];
        let forest = Forest::fit(&x, &y, 1, &mut rng);
        let (mean, _) = forest.predict(&[0.5]);
        let tree = &forest.trees[0];
        let Node::Leaf { values } = &tree.nodes[0] else {
            panic!("a single leaf expected")
        };
        let expected =
            (values.iter().map(|v: &f64| v.exp()).sum::<f64>() / values.len() as f64 + 1e-10).ln();
        assert!((mean - expected).abs() < 1e-12);
    }

    #[test]
    fn thresholds_separate_the_sides() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let x = vec![vec![0.2], vec![0.4]];
        let y = vec![0.0, 1.0];
        let cut = best_cut(&x, &y, &[1, 1], &[&[0, 1]], &[0], &mut rng).unwrap();
        assert!(cut.threshold > 0.2 && cut.threshold < 0.4);
        assert_eq!(cut.loss, 0.0);
    }
}
