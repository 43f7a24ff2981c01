//! Published values of Sekulić et al., Thermal Science 25(3A) 2021, for side-by-side reports.
//! The paper drove the model over a measured road; busdyn's default road is a synthetic
//! stand-in, so these are context, not targets.

/// Stiffness and damping changes of the paper's Tables 4, 6 and 7, per cent of nominal.
pub const STEPS_PCT: [f64; 5] = [-50.0, -25.0, 0.0, 25.0, 50.0];

/// Table 4: weighted r.m.s. driver acceleration (m/s²) against stiffness (damping nominal).
pub const TABLE4_AW_STIFFNESS: [f64; 5] = [0.362, 0.391, 0.418, 0.462, 0.502];
/// Table 4: weighted r.m.s. driver acceleration (m/s²) against damping (stiffness nominal).
pub const TABLE4_AW_DAMPING: [f64; 5] = [0.409, 0.406, 0.418, 0.450, 0.476];
/// Table 6: DLC [front, rear] against stiffness.
pub const TABLE6_DLC_STIFFNESS: [[f64; 5]; 2] = [
    [0.068, 0.070, 0.074, 0.078, 0.082],
    [0.062, 0.065, 0.070, 0.075, 0.081],
];
/// Table 6: DLC [front, rear] against damping.
pub const TABLE6_DLC_DAMPING: [[f64; 5]; 2] = [
    [0.067, 0.069, 0.074, 0.079, 0.084],
    [0.074, 0.069, 0.070, 0.073, 0.077],
];
/// Table 7: crest factor [front, rear] against stiffness.
pub const TABLE7_CF_STIFFNESS: [[f64; 5]; 2] = [
    [1.293, 1.299, 1.310, 1.327, 1.344],
    [1.364, 1.374, 1.381, 1.383, 1.382],
];
/// Table 7: crest factor [front, rear] against damping.
pub const TABLE7_CF_DAMPING: [[f64; 5]; 2] = [
    [1.354, 1.326, 1.310, 1.306, 1.298],
    [1.410, 1.395, 1.381, 1.369, 1.359],
];
