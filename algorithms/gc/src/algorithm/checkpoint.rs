//! GC's saved state: a private format, `OPOFGC01` and three length-prefixed sections
//! (a JSON header with the spec, shapes and counters; libtorch's tensor archive of both
//! networks, their Adam moments and the temperatures; the replay buffer, or nothing).
//! A checkpoint is checked whole before anything is changed, so a bad one leaves the
//! algorithm as it was.

use std::io::Cursor;

use opof_sdk::{bail, Args, Error, Result, Spec};
use serde::{Deserialize, Serialize};
use tch::Tensor;

use super::{Counters, Gc, Last};
use crate::config::{self, Preset};

const CHECKPOINT_MAGIC: &[u8; 8] = b"OPOFGC01";

/// What a checkpoint header holds.
#[derive(Serialize, Deserialize)]
struct Header {
    spec: String,
    feature_len: usize,
    param_len: usize,
    counters: Counters,
    last: Last,
    adam_steps: [i64; 3],
    /// The Adam steps of the critics after the first (`critics` above 1).
    #[serde(default)]
    more_critic_steps: Vec<i64>,
    buffer: bool,
    /// The elites and what their calls scored (`elites.rs`).
    #[serde(default)]
    elites: super::elites::Elites,
    /// The answers' measured tallies, with `deploy=measured` (`measured.rs`).
    #[serde(default)]
    measured: super::measured::Measured,
    /// The problems trained on, with `holdout` (`holdout.rs`).
    #[serde(default)]
    holdout: super::holdout::Holdout,
}

/// The name of critic `i`'s tensors: the first is `critic`, as with one critic.
fn critic_name(i: usize) -> String {
    match i {
        0 => "critic".to_string(),
        i => format!("critic{i}"),
    }
}

fn section(out: &mut Vec<u8>, bytes: &[u8]) {
    out.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
    out.extend_from_slice(bytes);
}

fn read_section<'a>(bytes: &mut &'a [u8]) -> Option<&'a [u8]> {
    let len = u64::from_le_bytes(bytes.get(..8)?.try_into().ok()?) as usize;
    let data = bytes.get(8..8 + len)?;
    *bytes = &bytes[8 + len..];
    Some(data)
}

/// A spec without its `draw`, `deploy`, `pick_trust`, `race` and `device` arguments,
/// bound to `preset`'s signature: what the saved state depends on. `None` for a spec
/// that does not bind.
fn state_args(spec: &str, preset: Preset) -> Option<Args> {
    let mut parsed = Spec::parse(spec).ok()?;
    // What a checkpoint does not depend on: how `generate` draws, picks and deploys,
    // whether the elites race (their runs are kept either way), and where the tensors
    // were (a run trained on a GPU resumes on the CPU, and the other way).
    parsed.args.retain(|a| {
        !matches!(
            a.key.as_deref(),
            Some("draw" | "deploy" | "pick_trust" | "race" | "device")
        )
    });
    config::signature(preset).bind(&parsed).ok()
}

/// [`state_args`] in canonical form. A spec that does not parse as `preset`'s stays
/// as it is (and so matches only itself).
pub(super) fn state_spec(spec: &str, preset: Preset) -> String {
    state_args(spec, preset).map_or_else(|| spec.to_string(), |args| args.canonical())
}

/// Why a checkpoint of `saved` does not restore into `this`: the arguments in which
/// their states differ, and what to do.
fn spec_mismatch(saved: &str, this: &str, preset: Preset) -> String {
    let differing = match (state_args(saved, preset), state_args(this, preset)) {
        (Some(a), Some(b)) => (a.differences(&b).iter())
            .map(|(name, there, here)| format!("{name}={there} there, {here} here"))
            .collect::<Vec<_>>()
            .join("; "),
        _ => String::new(),
    };
    let differing = if differing.is_empty() {
        String::new()
    } else {
        format!(" ({differing})")
    };
    format!(
        "the checkpoint is of {saved}, this is {this}{differing}: resume or evaluate it with \
         the arguments it trained with (only draw, deploy, pick_trust, race and device may differ)"
    )
}

impl Gc {
    /// Every tensor of the state, by name: both networks' parameters (flat copies)
    /// and Adam moments, the temperatures and theirs. All but the network parameters
    /// share storage with the state, so `copy_` into them restores it; `load` assigns
    /// the parameters back.
    fn named_tensors(&self) -> Vec<(String, Tensor)> {
        let mut out = Vec::new();
        let mut parts = vec![(
            "generator".to_string(),
            self.generator.params.flat(),
            &self.generator_adam,
        )];
        for (i, critic) in self.critics.iter().enumerate() {
            parts.push((critic_name(i), critic.net.params.flat(), &critic.adam));
        }
        parts.push((
            "log_alpha".to_string(),
            self.log_alpha.shallow_clone(),
            &self.alpha_adam,
        ));
        if let Some(average) = &self.average {
            out.push(("generator_average".to_string(), average.flat()));
        }
        for (name, param, adam) in parts {
            out.push((name.clone(), param.detach()));
            out.push((format!("{name}.adam_m"), adam.m.shallow_clone()));
            out.push((format!("{name}.adam_v"), adam.v.shallow_clone()));
        }
        out
    }

    /// The state as checkpoint bytes.
    pub(super) fn save_state(&self) -> Result<Vec<u8>> {
        let header = Header {
            spec: self.spec.clone(),
            feature_len: self.feature_len,
            param_len: self.param_len,
            counters: self.counters.clone(),
            last: self.last.clone(),
            adam_steps: [
                self.generator_adam.t,
                self.critics[0].adam.t,
                self.alpha_adam.t,
            ],
            more_critic_steps: self.critics[1..].iter().map(|c| c.adam.t).collect(),
            buffer: self.config.save_buffer,
            elites: self.elites.clone(),
            measured: self.measured.clone(),
            holdout: self.holdout.clone(),
        };
        let mut tensors = Vec::new();
        // Saved from the CPU, so that any device reads them back.
        let on_cpu: Vec<(String, Tensor)> = (self.named_tensors().into_iter())
            .map(|(name, t)| (name, t.to_device(tch::Device::Cpu)))
            .collect();
        Tensor::save_multi_to_stream(&on_cpu, Cursor::new(&mut tensors))
            .map_err(|e| Error::new(format!("cannot save gc's tensors: {e}")))?;
        let mut out = CHECKPOINT_MAGIC.to_vec();
        section(&mut out, &serde_json::to_vec(&header).expect("plain data"));
        section(&mut out, &tensors);
        section(
            &mut out,
            &if self.config.save_buffer {
                self.buffer.to_bytes()
            } else {
                Vec::new()
            },
        );
        Ok(out)
    }

    /// Restores a state [`Gc::save_state`] wrote for the same spec and shapes.
    pub(super) fn load_state(&mut self, state: &[u8]) -> Result<()> {
        let bad = || Error::new("not a gc checkpoint, or a damaged one");
        let mut rest = state
            .strip_prefix(CHECKPOINT_MAGIC.as_slice())
            .ok_or_else(bad)?;
        let header: Header = serde_json::from_slice(read_section(&mut rest).ok_or_else(bad)?)
            .map_err(|e| {
                Error::new(format!(
                    "the gc checkpoint's header does not read ({e}): a damaged file, or one written by another version of gc"
                ))
            })?;
        // Arguments that only change how `generate` draws do not change the state: a
        // checkpoint trained with draw=sample evaluates with draw=mean.
        if state_spec(&header.spec, self.preset) != state_spec(&self.spec, self.preset) {
            bail!("{}", spec_mismatch(&header.spec, &self.spec, self.preset));
        }
        if header.feature_len != self.feature_len || header.param_len != self.param_len {
            bail!(
                "the checkpoint is of a domain with {} features and {} parameters; this one has {} and {}: \
                 resume or evaluate it on the domain it trained on",
                header.feature_len, header.param_len, self.feature_len, self.param_len
            );
        }
        let stored_critics = header.more_critic_steps.len() + 1;
        if stored_critics != self.critics.len() {
            let critics = |n: usize| format!("{n} critic{}", if n == 1 { "" } else { "s" });
            bail!(
                "the gc checkpoint holds {}, this gc trains {} (critics={}, judge={}): resume or \
                 evaluate it with the arguments it trained with (judge=false for a checkpoint \
                 without a judge, as in --algo 'gc[judge=false]')",
                critics(stored_critics),
                critics(self.critics.len()),
                self.config.critics,
                self.config.judge
            );
        }
        let e = &header.elites;
        if e.sets.len() != e.len() * self.param_len || e.correction.len() != e.len() {
            return Err(bad());
        }
        let tensors =
            Tensor::load_multi_from_stream(Cursor::new(read_section(&mut rest).ok_or_else(bad)?))
                .map_err(|e| Error::new(format!("cannot read gc's tensors: {e}")))?;
        let buffer = read_section(&mut rest).ok_or_else(bad)?;
        let mut stored: std::collections::HashMap<String, Tensor> = tensors.into_iter().collect();
        let _guard = tch::no_grad_guard();
        // Check every tensor before changing anything, so a bad checkpoint leaves the
        // algorithm as it was.
        let mut targets = Vec::new();
        for (name, target) in self.named_tensors() {
            let source = stored
                .remove(&name)
                .ok_or_else(|| Error::new(format!("the gc checkpoint lacks {name}")))?;
            if source.size() != target.size() {
                bail!(
                    "the gc checkpoint's {name} has shape {:?}, expected {:?}",
                    source.size(),
                    target.size()
                );
            }
            targets.push((name, target, source));
        }
        for (name, mut target, source) in targets {
            let critic = (0..self.critics.len()).find(|&i| name == critic_name(i));
            match (name.as_str(), critic) {
                ("generator", _) => self.generator.params.assign(&source),
                ("generator_average", _) => {
                    if let Some(average) = &mut self.average {
                        average.assign(&source);
                    }
                }
                (_, Some(i)) => self.critics[i].net.params.assign(&source),
                _ => target.copy_(&source),
            }
        }
        if header.buffer {
            self.buffer.load_bytes(buffer).ok_or_else(bad)?;
        }
        [
            self.generator_adam.t,
            self.critics[0].adam.t,
            self.alpha_adam.t,
        ] = header.adam_steps;
        for (critic, &t) in self.critics[1..].iter_mut().zip(&header.more_critic_steps) {
            critic.adam.t = t;
        }
        self.counters = header.counters;
        self.last = header.last;
        self.elites = header.elites;
        self.measured = header.measured;
        self.holdout = header.holdout;
        Ok(())
    }
}
