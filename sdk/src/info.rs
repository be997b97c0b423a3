//! What domains, algorithms and plugins say about themselves.

use serde::{Deserialize, Serialize};

use crate::{Error, FeatureSpec, ParameterSpace, Parameters, Result, Signature};

/// Everything the host and the algorithms need to know about a domain instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DomainInfo {
    /// The canonical spec of this instance (`RandomWalk2D[11]`).
    pub spec: String,
    /// One line on what the domain is.
    pub description: String,
    /// The composite parameter space, in order.
    pub parameters: Vec<ParameterSpace>,
    /// The feature tensors of every problem, in order.
    pub features: Vec<FeatureSpec>,
    /// The least and greatest objective a planner call can return.
    pub objective_range: [f64; 2],
    /// Published results on this instance (the paper's table), drawn in plots and
    /// compared against by `opof-host bench`; empty when none are known.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub references: Vec<Reference>,
    /// The planner's own default parameters, if it has such (its authors' settings, as
    /// OMPL's for a motion planner), as a point of [`parameters`](Self::parameters):
    /// the host evaluates them beside uniform random parameters, as the baseline a
    /// learned generator must beat to be worth it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub defaults: Option<crate::Parameters>,
}

impl DomainInfo {
    /// The [`defaults`](Self::defaults), checked against the parameter space: an error
    /// naming the domain if they do not fit it.
    pub fn checked_defaults(&self) -> Result<Option<&Parameters>> {
        let Some(defaults) = &self.defaults else {
            return Ok(None);
        };
        defaults.validate(&self.parameters).map_err(|e| {
            Error::new(format!(
                "domain {} declares default parameters that do not fit its space: {e}: fix the domain",
                self.spec
            ))
        })?;
        Ok(Some(defaults))
    }

    /// The [`defaults`](Self::defaults), checked, for an optimizer that starts its
    /// search there; `asker` (the option that asked, `gc[defaults=true]`) names who
    /// needs them in the error when the domain declares none.
    pub fn required_defaults(&self, asker: &str) -> Result<&Parameters> {
        self.checked_defaults()?.ok_or_else(|| {
            Error::new(format!(
                "{asker} starts from the domain's default parameters, but {} declares none: drop the option",
                self.spec
            ))
        })
    }

    /// The [`required_defaults`](Self::required_defaults) as a point of the unit cube
    /// that [`Parameters::from_unit`] maps back onto them, for an optimizer that
    /// searches the cube (`smac[defaults=true]`).
    pub fn defaults_in_unit_cube(&self, asker: &str) -> Result<Vec<f64>> {
        self.required_defaults(asker)?.to_unit(&self.parameters)
    }
}

/// A published result of an algorithm on a domain instance, with the budget it had.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// Where it comes from (`OPOF paper, Table 2`).
    pub source: String,
    /// The algorithm's spec name (`gc`, `smac`).
    pub algorithm: String,
    /// The mean evaluation objective reported.
    pub objective: f64,
    /// The training budget in planner calls.
    pub calls: u64,
    /// The planner workers it trained with.
    pub workers: usize,
    /// Its training wall time in hours, when reported.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hours: Option<f64>,
}

/// What an algorithm instance says about itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlgorithmInfo {
    /// The canonical spec of this instance (`random[batch=20]`).
    pub spec: String,
    /// One line on what the algorithm is.
    pub description: String,
    /// Whether `generate` depends on the problem (GC) or returns one fixed
    /// parameter value for every problem (SMAC, evolution strategies, random search).
    pub conditional: bool,
    /// The threads its learner keeps busy while a run trains (GC: its libtorch
    /// threads), which the host leaves free of planner workers by default; 0 for an
    /// algorithm whose `propose` and `observe` take little time next to planning.
    #[serde(default)]
    pub threads: usize,
}

/// What a plugin library provides, read by the host before anything is created.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The plugin's name (its crate name by default).
    pub plugin: String,
    /// The plugin's version.
    pub version: String,
    /// The version of `opof-sdk` the plugin was built against.
    pub sdk_version: String,
    /// The domains it provides; the first is the library's default.
    pub domains: Vec<ManifestEntry>,
    /// The algorithms it provides; the first is the library's default.
    pub algorithms: Vec<ManifestEntry>,
}

/// One domain or algorithm of a [`Manifest`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// Its name and parameters.
    pub signature: Signature,
    /// The spec used when only the library is named (`RandomWalk2D[11]`).
    pub default_spec: String,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FeatureKind, Tensor};

    fn info(defaults: Option<Parameters>) -> DomainInfo {
        DomainInfo {
            spec: "Line[2]".into(),
            description: "a test domain".into(),
            parameters: vec![ParameterSpace::Interval { count: 2 }],
            features: vec![FeatureSpec {
                name: "x".into(),
                kind: FeatureKind::Flat { len: 1 },
            }],
            objective_range: [-1.0, 0.0],
            references: Vec::new(),
            defaults,
        }
    }

    #[test]
    fn defaults_are_checked_against_the_space() {
        assert_eq!(info(None).checked_defaults().unwrap(), None);
        let fits = Parameters(vec![Tensor::new(vec![2, 1], vec![0.5, 0.25]).unwrap()]);
        let good = info(Some(fits.clone()));
        assert_eq!(good.checked_defaults().unwrap(), Some(&fits));
        let outside = Parameters(vec![Tensor::new(vec![2, 1], vec![0.5, 1.5]).unwrap()]);
        let err = info(Some(outside))
            .checked_defaults()
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("domain Line[2] declares default parameters"),
            "{err}"
        );
    }

    #[test]
    fn defaults_in_the_unit_cube_map_back_or_are_asked_for_by_name() {
        let fits = Parameters(vec![Tensor::new(vec![2, 1], vec![0.5, 0.25]).unwrap()]);
        let unit = info(Some(fits)).defaults_in_unit_cube("opt[x]").unwrap();
        assert_eq!(unit, vec![0.5, 0.25]);
        let err = info(None)
            .defaults_in_unit_cube("smac[defaults=true]")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("smac[defaults=true] starts from the domain's default parameters, but Line[2] declares none"),
            "{err}"
        );
    }
}
