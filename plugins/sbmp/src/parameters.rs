//! The planner settings an optimizer sets, each declared once with its range
//! (`docs/original/sbmp.md` §9): an `Interval` value `p` in (0, 1) is the setting
//! `lo + (hi − lo) · p`, linear, unclamped, as the original decodes it.

/// One planner setting and its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// Its name, as OMPL calls it.
    pub name: &'static str,
    /// The setting at `p = 0`.
    pub lo: f64,
    /// The setting at `p = 1`.
    pub hi: f64,
}

/// The longest motion a tree grows in one step (RRTConnect in the paper's release, and
/// LBKPIECE1).
pub const RANGE: Setting = Setting {
    name: "range",
    lo: 0.01,
    hi: 5.0,
};

/// LBKPIECE1's preference for expanding border cells.
pub const BORDER_FRACTION: Setting = Setting {
    name: "border_fraction",
    lo: 0.001,
    hi: 1.0,
};

/// The fraction of a lazily checked motion LBKPIECE1 keeps when it is only partly
/// valid.
pub const MIN_VALID_PATH_FRACTION: Setting = Setting {
    name: "min_valid_path_fraction",
    lo: 0.001,
    hi: 1.0,
};

/// LBKPIECE1's three settings, in the order of its first `Interval`.
pub const LBKPIECE1: [Setting; 3] = [RANGE, BORDER_FRACTION, MIN_VALID_PATH_FRACTION];

impl Setting {
    /// The setting an optimizer's value `p` stands for.
    pub fn decode(self, p: f32) -> f64 {
        self.lo + (self.hi - self.lo) * f64::from(p)
    }

    /// The optimizer's value that stands for `value`, clamped into [0, 1].
    pub fn encode(self, value: f64) -> f32 {
        ((value - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_map_the_unit_interval_onto_their_ranges() {
        assert_eq!(RANGE.decode(0.0), 0.01);
        assert!((RANGE.decode(1.0) - 5.0).abs() < 1e-12);
        assert!((BORDER_FRACTION.decode(0.5) - 0.5005).abs() < 1e-12);
        for setting in LBKPIECE1 {
            let value = (setting.lo + setting.hi) / 3.0;
            let round_trip = setting.decode(setting.encode(value));
            assert!((round_trip - value).abs() < 1e-6, "{}", setting.name);
        }
        assert_eq!(RANGE.encode(100.0), 1.0);
    }
}
