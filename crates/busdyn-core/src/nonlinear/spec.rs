//! The nonlinear settings of a vehicle: the `[nonlinear]` table of a parameter file, validated,
//! reachable by name for sweeps, with neutral defaults that leave the linear model unchanged.
//! See docs/nonlinear.md for every key, its unit and where plausible values come from.

use serde::{Deserialize, Serialize};

use super::table::Table;
use crate::error::{BusdynError, Result};

/// Damper force–velocity points (a dyno curve): compression (bump) velocities and forces
/// positive, rebound (extension) negative; it must contain the point (0, 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperTable {
    /// Compression rate of the damper, strictly increasing, m/s.
    pub velocity_m_s: Vec<f64>,
    /// Damper force at each velocity (compression positive), non-decreasing, N.
    pub force_n: Vec<f64>,
}

/// Spring force–deflection points (e.g. an air spring's progressive curve): compression
/// measured from any fixed reference (e.g. the design ride height), force pushing the ends
/// apart; forces strictly increasing. busdyn solves the static deflection that carries the
/// static load, which must lie within the tabulated forces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringTable {
    /// Compression, strictly increasing, m.
    pub deflection_m: Vec<f64>,
    /// Spring force at each deflection, strictly increasing, N.
    pub force_n: Vec<f64>,
}

/// Nonlinear characteristics of one suspension link (a front or rear axle's equivalent
/// suspension, or the seat suspension); every field's default is the linear link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SuspensionNonlinear {
    /// Rebound-to-compression damping ratio r = b_rebound / b_compression (1 = symmetric). The
    /// mean of the two equals the link's linear damping b: b_compression = 2b/(1+r),
    /// b_rebound = 2rb/(1+r).
    pub rebound_ratio: f64,
    /// Damper force–velocity table; replaces the linear damping b (then `rebound_ratio` must
    /// stay 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damper_table: Option<DamperTable>,
    /// Blow-off velocity, m/s: beyond ±this rate the damper force rises by `blowoff_ratio`
    /// times its characteristic's increase.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blowoff_velocity_m_s: Option<f64>,
    /// Slope ratio after blow-off, in [0, 1] (1 = no blow-off).
    pub blowoff_ratio: f64,
    /// Spring force–deflection table; replaces the linear stiffness c.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spring_table: Option<SpringTable>,
    /// Compression travel from static equilibrium before the bump stop engages, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bump_stop_gap_m: Option<f64>,
    /// Bump-stop contact stiffness, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bump_stop_stiffness_n_m: Option<f64>,
    /// Extension travel from static equilibrium before the rebound stop engages, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rebound_stop_gap_m: Option<f64>,
    /// Rebound-stop contact stiffness, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rebound_stop_stiffness_n_m: Option<f64>,
}

impl Default for SuspensionNonlinear {
    fn default() -> Self {
        Self {
            rebound_ratio: 1.0,
            damper_table: None,
            blowoff_velocity_m_s: None,
            blowoff_ratio: 1.0,
            spring_table: None,
            bump_stop_gap_m: None,
            bump_stop_stiffness_n_m: None,
            rebound_stop_gap_m: None,
            rebound_stop_stiffness_n_m: None,
        }
    }
}

/// Every nonlinear setting of the vehicle; `Nonlinear::default()` is the linear model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Nonlinear {
    /// Unilateral tyre contact on both axles: load = max(0, Z_st + Z_dyn), the wheel may lift off.
    pub tyre_lift_off: bool,
    /// The driver may separate from the seat cushion when the contact force would be negative.
    pub seat_separation: bool,
    /// Front axle suspension.
    pub front: SuspensionNonlinear,
    /// Rear axle suspension.
    pub rear: SuspensionNonlinear,
    /// Seat suspension (between body and seat).
    pub seat: SuspensionNonlinear,
}

/// The suspension links that carry [`SuspensionNonlinear`] settings, with their name prefixes.
pub const SUSPENSIONS: [&str; 3] = ["front", "rear", "seat"];

/// Name, unit and meaning of a numeric nonlinear setting (for sweeps and listings).
#[derive(Debug, Clone, Copy)]
pub struct NonlinearParamInfo {
    /// Key inside a suspension table (`rebound_ratio`).
    pub key: &'static str,
    /// SI unit or `1`.
    pub unit: &'static str,
    /// One-line description.
    pub description: &'static str,
}

/// The numeric settings of each suspension; by-name access uses `<suspension>_<key>`
/// (`front_rebound_ratio`, `rear_bump_stop_gap_m`).
pub const SUSPENSION_KEYS: &[NonlinearParamInfo] = &[
    NonlinearParamInfo {
        key: "rebound_ratio",
        unit: "1",
        description: "rebound/compression damping ratio",
    },
    NonlinearParamInfo {
        key: "blowoff_velocity_m_s",
        unit: "m/s",
        description: "damper blow-off velocity",
    },
    NonlinearParamInfo {
        key: "blowoff_ratio",
        unit: "1",
        description: "damper slope ratio after blow-off",
    },
    NonlinearParamInfo {
        key: "bump_stop_gap_m",
        unit: "m",
        description: "compression travel to the bump stop",
    },
    NonlinearParamInfo {
        key: "bump_stop_stiffness_n_m",
        unit: "N/m",
        description: "bump-stop stiffness",
    },
    NonlinearParamInfo {
        key: "rebound_stop_gap_m",
        unit: "m",
        description: "extension travel to the rebound stop",
    },
    NonlinearParamInfo {
        key: "rebound_stop_stiffness_n_m",
        unit: "N/m",
        description: "rebound-stop stiffness",
    },
];

/// Groups of nonlinear settings changed together, e.g. `rebound_ratio` on both axles.
pub const NONLINEAR_GROUPS: &[(&str, &[&str])] = &[
    (
        "rebound_ratio",
        &["front_rebound_ratio", "rear_rebound_ratio"],
    ),
    (
        "blowoff_velocity_m_s",
        &["front_blowoff_velocity_m_s", "rear_blowoff_velocity_m_s"],
    ),
    (
        "blowoff_ratio",
        &["front_blowoff_ratio", "rear_blowoff_ratio"],
    ),
    (
        "bump_stop_gap_m",
        &["front_bump_stop_gap_m", "rear_bump_stop_gap_m"],
    ),
    (
        "rebound_stop_gap_m",
        &["front_rebound_stop_gap_m", "rear_rebound_stop_gap_m"],
    ),
];

/// Every by-name numeric nonlinear setting (`front_rebound_ratio`, …), suspension by suspension.
pub fn nonlinear_param_names() -> Vec<&'static str> {
    NONLINEAR_NAMES.to_vec()
}

macro_rules! names {
    ($($s:literal),*) => { [$( concat!($s, "_rebound_ratio"), concat!($s, "_blowoff_velocity_m_s"),
        concat!($s, "_blowoff_ratio"), concat!($s, "_bump_stop_gap_m"),
        concat!($s, "_bump_stop_stiffness_n_m"), concat!($s, "_rebound_stop_gap_m"),
        concat!($s, "_rebound_stop_stiffness_n_m"), )*] };
}
const NONLINEAR_NAMES: [&str; 21] = names!("front", "rear", "seat");

/// Information on the nonlinear setting `name` (`front_rebound_ratio`), if there is one.
pub fn nonlinear_param_info(name: &str) -> Option<(&'static str, &'static NonlinearParamInfo)> {
    let full = NONLINEAR_NAMES.iter().find(|n| **n == name)?;
    let (susp, key) = full.split_once('_')?;
    let info = SUSPENSION_KEYS.iter().find(|k| k.key == key)?;
    let susp = SUSPENSIONS.iter().find(|s| **s == susp)?;
    Some((susp, info))
}

fn unknown(name: &str) -> BusdynError {
    BusdynError::invalid(
        "nonlinear parameter name",
        name,
        format!("one of {}", NONLINEAR_NAMES.join(", ")),
    )
}

impl SuspensionNonlinear {
    fn field(&mut self, key: &str) -> Option<FieldMut<'_>> {
        Some(match key {
            "rebound_ratio" => FieldMut::Plain(&mut self.rebound_ratio),
            "blowoff_ratio" => FieldMut::Plain(&mut self.blowoff_ratio),
            "blowoff_velocity_m_s" => FieldMut::Opt(&mut self.blowoff_velocity_m_s),
            "bump_stop_gap_m" => FieldMut::Opt(&mut self.bump_stop_gap_m),
            "bump_stop_stiffness_n_m" => FieldMut::Opt(&mut self.bump_stop_stiffness_n_m),
            "rebound_stop_gap_m" => FieldMut::Opt(&mut self.rebound_stop_gap_m),
            "rebound_stop_stiffness_n_m" => FieldMut::Opt(&mut self.rebound_stop_stiffness_n_m),
            _ => return None,
        })
    }

    /// Whether the model reads the numeric setting `key` given the link's other settings;
    /// `Err` says what it needs to be read (a blow-off ratio without a blow-off velocity, or a
    /// stop stiffness without its gap, changes nothing).
    pub fn reads(&self, key: &str) -> std::result::Result<(), &'static str> {
        let (needed, why) = match key {
            "rebound_ratio" => (
                self.damper_table.is_none(),
                "a damper_table replaces it (the table holds the asymmetry)",
            ),
            "blowoff_ratio" => (
                self.blowoff_velocity_m_s.is_some(),
                "it acts only beyond a blowoff_velocity_m_s, which the vehicle leaves unset",
            ),
            "blowoff_velocity_m_s" => (
                self.blowoff_ratio != 1.0,
                "it acts only with a blowoff_ratio other than 1, and the vehicle's is 1 (no blow-off)",
            ),
            "bump_stop_stiffness_n_m" => (
                self.bump_stop_gap_m.is_some(),
                "it acts only beyond a bump_stop_gap_m, which the vehicle leaves unset",
            ),
            "rebound_stop_stiffness_n_m" => (
                self.rebound_stop_gap_m.is_some(),
                "it acts only beyond a rebound_stop_gap_m, which the vehicle leaves unset",
            ),
            _ => (true, ""),
        };
        if needed { Ok(()) } else { Err(why) }
    }

    /// True if every setting is the linear default.
    pub fn is_linear(&self) -> bool {
        self.rebound_ratio == 1.0
            && self.damper_table.is_none()
            && (self.blowoff_velocity_m_s.is_none() || self.blowoff_ratio == 1.0)
            && self.spring_table.is_none()
            && self.bump_stop_gap_m.is_none()
            && self.rebound_stop_gap_m.is_none()
    }

    /// Check every value; errors carry the key that is wrong.
    fn validate(&self, prefix: &str) -> std::result::Result<(), (&'static str, BusdynError)> {
        let name = |k: &str| format!("nonlinear {prefix}.{k}");
        let pos = |key: &'static str, v: f64| {
            check_key(key, v).map_err(|allowed| (key, BusdynError::invalid(name(key), v, allowed)))
        };
        pos("rebound_ratio", self.rebound_ratio)?;
        pos("blowoff_ratio", self.blowoff_ratio)?;
        match self.blowoff_velocity_m_s {
            Some(v) => pos("blowoff_velocity_m_s", v)?,
            None if self.blowoff_ratio != 1.0 => {
                return Err((
                    "blowoff_velocity_m_s",
                    BusdynError::invalid(
                        name("blowoff_velocity_m_s"),
                        "missing",
                        "a blow-off velocity, m/s, whenever blowoff_ratio is not 1",
                    ),
                ));
            }
            None => {}
        }
        for (gap_key, k_key, gap, k) in [
            (
                "bump_stop_gap_m",
                "bump_stop_stiffness_n_m",
                self.bump_stop_gap_m,
                self.bump_stop_stiffness_n_m,
            ),
            (
                "rebound_stop_gap_m",
                "rebound_stop_stiffness_n_m",
                self.rebound_stop_gap_m,
                self.rebound_stop_stiffness_n_m,
            ),
        ] {
            match (gap, k) {
                (Some(g), Some(k)) => {
                    pos(gap_key, g)?;
                    pos(k_key, k)?;
                }
                (Some(_), None) => {
                    return Err((
                        k_key,
                        BusdynError::invalid(
                            name(k_key),
                            "missing",
                            format!("a stiffness, N/m, whenever {gap_key} is given"),
                        ),
                    ));
                }
                (None, Some(_)) => {
                    return Err((
                        gap_key,
                        BusdynError::invalid(
                            name(gap_key),
                            "missing",
                            format!("a travel, m, whenever {k_key} is given"),
                        ),
                    ));
                }
                (None, None) => {}
            }
        }
        if let Some(t) = &self.damper_table {
            if self.rebound_ratio != 1.0 {
                return Err((
                    "rebound_ratio",
                    BusdynError::invalid(
                        name("rebound_ratio"),
                        self.rebound_ratio,
                        "1 when a damper_table is given (the table holds the asymmetry)",
                    ),
                ));
            }
            self.damper_law_table(t, prefix)
                .map_err(|e| ("damper_table", e))?;
        }
        if let Some(t) = &self.spring_table {
            spring_law_table(t, prefix).map_err(|e| ("spring_table", e))?;
        }
        Ok(())
    }

    /// The validated damper table.
    pub(crate) fn damper_law_table(&self, t: &DamperTable, prefix: &str) -> Result<Table> {
        let what = format!("nonlinear {prefix}.damper_table");
        let table = Table::new(
            t.velocity_m_s.clone(),
            t.force_n.clone(),
            &what,
            "velocity_m_s",
        )?;
        if let Some(i) = table.y.windows(2).position(|w| w[1] < w[0]) {
            return Err(BusdynError::invalid(
                format!("{what} force_n"),
                format!(
                    "{} then {} (points {} and {})",
                    table.y[i],
                    table.y[i + 1],
                    i + 1,
                    i + 2
                ),
                "forces non-decreasing with velocity (a damper resists motion)",
            ));
        }
        if !table
            .x
            .iter()
            .zip(&table.y)
            .any(|(v, f)| *v == 0.0 && *f == 0.0)
        {
            return Err(BusdynError::invalid(
                format!("{what} points"),
                "no point (0, 0)",
                "a point at velocity 0 with force 0 (a damper at rest carries no force); \
                 rebound velocities and forces negative, compression positive",
            ));
        }
        Ok(table)
    }
}

/// The validated spring table.
pub(crate) fn spring_law_table(t: &SpringTable, prefix: &str) -> Result<Table> {
    let what = format!("nonlinear {prefix}.spring_table");
    let table = Table::new(
        t.deflection_m.clone(),
        t.force_n.clone(),
        &what,
        "deflection_m",
    )?;
    if let Some(i) = table.y.windows(2).position(|w| w[1] <= w[0]) {
        return Err(BusdynError::invalid(
            format!("{what} force_n"),
            format!(
                "{} then {} (points {} and {})",
                table.y[i],
                table.y[i + 1],
                i + 1,
                i + 2
            ),
            "forces strictly increasing with deflection (a stable spring)",
        ));
    }
    Ok(table)
}

/// The range rule of the numeric suspension setting `key`, the one the parameter file and
/// sweep axes share: `Err` says what is allowed.
fn check_key(key: &str, v: f64) -> std::result::Result<(), &'static str> {
    let (ok, allowed) = match key {
        "blowoff_ratio" => (
            (0.0..=1.0).contains(&v),
            "a slope ratio in [0, 1] (1 = no blow-off)",
        ),
        "rebound_ratio" => (
            v > 0.0,
            "a positive finite ratio (1 = symmetric; bus dampers 2 to 4)",
        ),
        "blowoff_velocity_m_s" => (v > 0.0, "a positive finite velocity, m/s"),
        "bump_stop_gap_m" | "rebound_stop_gap_m" => (
            v > 0.0,
            "a positive finite travel from static equilibrium, m",
        ),
        _ => (v > 0.0, "a positive finite stiffness, N/m"),
    };
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(allowed)
    }
}

enum FieldMut<'a> {
    Plain(&'a mut f64),
    Opt(&'a mut Option<f64>),
}

impl Nonlinear {
    /// True if every setting is neutral, i.e. the model is exactly the linear one.
    pub fn is_linear(&self) -> bool {
        !self.tyre_lift_off
            && !self.seat_separation
            && self.front.is_linear()
            && self.rear.is_linear()
            && self.seat.is_linear()
    }

    /// The suspension called `name` (`front`, `rear`, `seat`).
    pub fn suspension(&self, name: &str) -> Option<&SuspensionNonlinear> {
        match name {
            "front" => Some(&self.front),
            "rear" => Some(&self.rear),
            "seat" => Some(&self.seat),
            _ => None,
        }
    }

    fn suspension_mut(&mut self, name: &str) -> Option<&mut SuspensionNonlinear> {
        match name {
            "front" => Some(&mut self.front),
            "rear" => Some(&mut self.rear),
            "seat" => Some(&mut self.seat),
            _ => None,
        }
    }

    /// The nonlinear features in use, in words (for messages such as the exact solver's refusal).
    pub fn features(&self) -> Vec<String> {
        let mut f = Vec::new();
        if self.tyre_lift_off {
            f.push("tyre lift-off".to_string());
        }
        if self.seat_separation {
            f.push("seat separation".to_string());
        }
        for name in SUSPENSIONS {
            let s = self.suspension(name).expect("known");
            if s.rebound_ratio != 1.0 {
                f.push(format!("{name} asymmetric damper"));
            }
            if s.damper_table.is_some() {
                f.push(format!("{name} damper table"));
            }
            if s.blowoff_velocity_m_s.is_some() && s.blowoff_ratio != 1.0 {
                f.push(format!("{name} damper blow-off"));
            }
            if s.spring_table.is_some() {
                f.push(format!("{name} spring table"));
            }
            if s.bump_stop_gap_m.is_some() {
                f.push(format!("{name} bump stop"));
            }
            if s.rebound_stop_gap_m.is_some() {
                f.push(format!("{name} rebound stop"));
            }
        }
        f
    }

    /// The numeric setting called `name` (`front_rebound_ratio`, see
    /// [`nonlinear_param_names`]); `None` for an unknown name or an unset optional value.
    pub fn get(&self, name: &str) -> Option<f64> {
        let (susp, info) = nonlinear_param_info(name)?;
        let s = self.suspension(susp)?;
        match info.key {
            "rebound_ratio" => Some(s.rebound_ratio),
            "blowoff_ratio" => Some(s.blowoff_ratio),
            "blowoff_velocity_m_s" => s.blowoff_velocity_m_s,
            "bump_stop_gap_m" => s.bump_stop_gap_m,
            "bump_stop_stiffness_n_m" => s.bump_stop_stiffness_n_m,
            "rebound_stop_gap_m" => s.rebound_stop_gap_m,
            "rebound_stop_stiffness_n_m" => s.rebound_stop_stiffness_n_m,
            _ => None,
        }
    }

    /// The value a relative (`pct:`, `scale:`) change of setting `name` refers to: its value
    /// when the vehicle sets it, `None` when it is unset (an optional setting not given, or a
    /// ratio at its neutral 1, which is what a file leaving it out means).
    pub fn relative_base(&self, name: &str) -> Option<f64> {
        let (_, info) = nonlinear_param_info(name)?;
        let v = self.get(name)?;
        let neutral = matches!(info.key, "rebound_ratio" | "blowoff_ratio") && v == 1.0;
        (!neutral).then_some(v)
    }

    /// Whether the model reads the setting `name` given the vehicle's other settings (see
    /// [`SuspensionNonlinear::reads`]); `Err` says why it does not.
    pub fn reads(&self, name: &str) -> std::result::Result<(), &'static str> {
        let (susp, info) = nonlinear_param_info(name).ok_or("it is no nonlinear setting")?;
        self.suspension(susp).expect("known").reads(info.key)
    }

    /// Check `value` for the setting `name` against the range a parameter file allows
    /// (`blowoff_ratio` in [0, 1], travels and stiffnesses positive, …), naming it as
    /// `nonlinear front.blowoff_ratio`.
    pub fn check_value(name: &str, value: f64) -> Result<()> {
        let (susp, info) = nonlinear_param_info(name).ok_or_else(|| unknown(name))?;
        check_key(info.key, value).map_err(|allowed| {
            BusdynError::invalid(format!("nonlinear {susp}.{}", info.key), value, allowed)
        })
    }

    /// Set the numeric setting called `name` (not validated; call [`Nonlinear::validate`]).
    pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
        let (susp, info) = nonlinear_param_info(name).ok_or_else(|| unknown(name))?;
        let s = self.suspension_mut(susp).ok_or_else(|| unknown(name))?;
        match s.field(info.key).ok_or_else(|| unknown(name))? {
            FieldMut::Plain(v) => *v = value,
            FieldMut::Opt(v) => *v = Some(value),
        }
        Ok(())
    }

    /// Check every value and table.
    pub fn validate(&self) -> Result<()> {
        self.validate_keyed().map_err(|(_, _, e)| e)
    }

    /// Like [`Nonlinear::validate`], but also says which suspension and key is wrong.
    pub(crate) fn validate_keyed(
        &self,
    ) -> std::result::Result<(), (&'static str, &'static str, BusdynError)> {
        for name in SUSPENSIONS {
            self.suspension(name)
                .expect("known")
                .validate(name)
                .map_err(|(k, e)| (name, k, e))?;
        }
        Ok(())
    }
}
