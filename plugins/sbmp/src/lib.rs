//! `SBMPHyp[env, planner]`, the OPOF paper's motion-planning domain (facts in the
//! project's SBMP spec): the optimizer picks, per problem, the parameters of a
//! sampling-based planner (RRTConnect's range and experience weights, LBKPIECE1's range,
//! fractions and projection) moving a UR5, a Fetch or a Baxter from a start to a goal
//! configuration among obstacles; the objective rewards fast success.

pub mod collision;
pub mod dataset;
pub mod domain;
pub mod env;
pub mod motion;
pub mod parameters;
pub mod planner;
pub mod profile;
pub mod render;
pub mod robot;
pub mod space;

pub use domain::SbmpHyp;

opof_sdk::export_plugin! {
    domains: [SbmpHyp],
    algorithms: [],
}
