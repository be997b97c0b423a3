//! Developer tools of the SBMP domain (`plugins/sbmp`), kept out of the plugin the host
//! loads: [`audit`] checks problems (the original's, or ours) against our collision
//! model, [`fit`] fits the primitives our robot models approximate meshes with. The
//! examples and scripts built on them: `audit_data` (audit a folder of the original's
//! problems), `describe_robot` (write a robot model from a URDF's meshes),
//! `ompl_oracle` (our validity check as a library OMPL's planners call).

pub mod audit;
pub mod fit;
