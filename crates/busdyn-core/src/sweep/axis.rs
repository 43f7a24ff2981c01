//! Sweep axes: what is varied and over which values, parsed from the `NAME=VALUES` text that
//! the CLI's `--vary` and Python's `sweep(vary=[...])` share.

use serde::Serialize;

use crate::error::{BusdynError, Result};
use crate::params::{BusParams, param_info, param_names};
use crate::road::RoadClass;

/// Parameter groups the paper varies together (DESIGN.md §6).
pub const GROUPS: &[(&str, &[&str])] = &[
    ("stiffness", &["c_fa", "c_ra"]),
    ("damping", &["b_fa", "b_ra"]),
    ("tyre_stiffness", &["c_ft", "c_rt"]),
    ("seat_stiffness", &["c_s"]),
    ("seat_damping", &["b_s"]),
];

/// What an axis changes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Target {
    /// One or several vehicle parameters changed together.
    Params(Vec<&'static str>),
    /// Forward speed, km/h.
    Speed,
    /// Seed of the synthetic road.
    Seed,
    /// ISO 8608 class of the synthetic road.
    Class,
}

/// How the numbers of a parameter axis are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ValueMode {
    /// Per cent change from the base value (the paper's −50 … +50 %).
    Percent,
    /// Scale factor on the base value (1 = nominal).
    Scale,
    /// Absolute values in the parameter's SI unit.
    Absolute,
}

/// One axis of a sweep grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Name as given (`stiffness`, `c_fa`, `speed_kmh`, `seed`, `class`).
    pub name: String,
    /// What it changes.
    pub target: Target,
    /// How numeric values are read (parameter axes; `Absolute` for speed and seed).
    pub mode: ValueMode,
    /// The numeric values (empty for a class axis).
    pub values: Vec<f64>,
    /// The classes of a class axis.
    pub classes: Vec<RoadClass>,
}

/// Every name an axis may have.
pub fn axis_names() -> Vec<String> {
    let mut v: Vec<String> = GROUPS.iter().map(|(g, _)| g.to_string()).collect();
    v.extend(param_names().into_iter().map(String::from));
    v.extend(["speed_kmh", "seed", "class"].map(String::from));
    v
}

impl Axis {
    /// Number of values.
    pub fn len(&self) -> usize {
        if self.target == Target::Class {
            self.classes.len()
        } else {
            self.values.len()
        }
    }

    /// True if the axis has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A parameter-group axis in per cent (what the paper's study uses).
    pub fn percent(name: &str, values: &[f64]) -> Result<Self> {
        let mut a = Self::parse(&format!("{name}=0"))?;
        a.values = values.to_vec();
        a.mode = ValueMode::Percent;
        a.check_values()?;
        Ok(a)
    }

    /// Parse `NAME=VALUES`. VALUES is a comma list (`-50,-25,0,25,50`) or an inclusive range
    /// `START:STOP:COUNT`; for parameters and groups a prefix picks the meaning: `pct:` (per cent
    /// change, the default), `scale:` (factor) or `abs:` (SI value). `speed_kmh` and `seed` take
    /// plain values, `class` takes letters (`A,B,C`).
    pub fn parse(spec: &str) -> Result<Self> {
        let (name, rest) = spec.split_once('=').ok_or_else(|| {
            BusdynError::invalid(
                "sweep axis",
                spec,
                "NAME=VALUES, e.g. stiffness=-50,-25,0,25,50 or c_fa=abs:300000:400000:5",
            )
        })?;
        let name = name.trim();
        let target = if let Some((_, members)) = GROUPS.iter().find(|(g, _)| *g == name) {
            Target::Params(members.to_vec())
        } else if let Some(info) = param_info(name) {
            Target::Params(vec![info.name])
        } else {
            match name {
                "speed_kmh" | "speed" => Target::Speed,
                "seed" => Target::Seed,
                "class" => Target::Class,
                _ => {
                    return Err(BusdynError::invalid(
                        "sweep axis name",
                        name,
                        format!("one of {}", axis_names().join(", ")),
                    ));
                }
            }
        };
        let rest = rest.trim();
        let mut axis = Self {
            name: name.to_string(),
            target: target.clone(),
            mode: ValueMode::Absolute,
            values: vec![],
            classes: vec![],
        };
        match target {
            Target::Class => {
                axis.classes = rest
                    .split(',')
                    .filter(|s| !s.trim().is_empty())
                    .map(str::parse)
                    .collect::<Result<_>>()?;
            }
            Target::Params(_) => {
                let (mode, body) = if let Some(b) = rest.strip_prefix("pct:") {
                    (ValueMode::Percent, b)
                } else if let Some(b) = rest.strip_prefix("scale:") {
                    (ValueMode::Scale, b)
                } else if let Some(b) = rest.strip_prefix("abs:") {
                    (ValueMode::Absolute, b)
                } else {
                    (ValueMode::Percent, rest)
                };
                axis.mode = mode;
                axis.values = parse_numbers(name, body)?;
            }
            Target::Speed | Target::Seed => axis.values = parse_numbers(name, rest)?,
        }
        axis.check_values()?;
        Ok(axis)
    }

    fn check_values(&self) -> Result<()> {
        if self.is_empty() {
            return Err(BusdynError::invalid(
                format!("sweep axis {}", self.name),
                "no values",
                "at least one value",
            ));
        }
        for &v in &self.values {
            let ok = match (&self.target, self.mode) {
                (Target::Speed, _) => v > 0.0 && v <= 400.0,
                (Target::Seed, _) => v >= 0.0 && v.fract() == 0.0 && v < 2f64.powi(53),
                (Target::Params(_), ValueMode::Percent) => v > -100.0,
                (Target::Params(_), ValueMode::Scale) => v > 0.0,
                (Target::Params(_), ValueMode::Absolute) => true,
                (Target::Class, _) => true,
            };
            if !ok || !v.is_finite() {
                let allowed = match (&self.target, self.mode) {
                    (Target::Speed, _) => "speeds in (0, 400] km/h",
                    (Target::Seed, _) => "non-negative whole numbers",
                    (_, ValueMode::Percent) => {
                        "changes above -100 % (a parameter must stay positive)"
                    }
                    (_, ValueMode::Scale) => "positive scale factors",
                    _ => "finite numbers",
                };
                return Err(BusdynError::invalid(
                    format!("sweep axis {} value", self.name),
                    v,
                    allowed,
                ));
            }
        }
        Ok(())
    }

    /// Apply value `i` of this axis to `params` (parameter axes only); `base` holds the values
    /// per cent and scale changes refer to.
    pub fn apply_params(&self, i: usize, base: &BusParams, params: &mut BusParams) -> Result<()> {
        if let Target::Params(names) = &self.target {
            let v = self.values[i];
            for n in names {
                let b = base.get(n).expect("known parameter");
                let new = match self.mode {
                    ValueMode::Percent => b * (1.0 + v / 100.0),
                    ValueMode::Scale => b * v,
                    ValueMode::Absolute => v,
                };
                params.set(n, new)?;
            }
        }
        Ok(())
    }

    /// The header label of this axis in result tables (`stiffness_pct`, `c_fa_n_m` for absolute
    /// values, `speed_kmh`).
    pub fn column_name(&self) -> String {
        match (&self.target, self.mode) {
            (Target::Params(_), ValueMode::Percent) => format!("{}_pct", self.name),
            (Target::Params(_), ValueMode::Scale) => format!("{}_scale", self.name),
            (Target::Params(names), ValueMode::Absolute) => {
                let unit = names
                    .first()
                    .and_then(|n| param_info(n))
                    .map_or(String::new(), |p| p.unit_tag());
                format!("{}_{unit}", self.name)
            }
            (Target::Speed, _) => "speed_kmh".into(),
            (Target::Seed, _) => "seed".into(),
            (Target::Class, _) => "class".into(),
        }
    }
}

fn parse_numbers(name: &str, body: &str) -> Result<Vec<f64>> {
    let bad = |what: &str| {
        BusdynError::invalid(
            format!("sweep axis {name} values"),
            body,
            format!("{what}; a comma list like -50,0,50 or a range START:STOP:COUNT like -50:50:5"),
        )
    };
    let body = body.trim();
    if body.is_empty() {
        return Err(bad("empty"));
    }
    if body.contains(':') {
        let parts: Vec<&str> = body.split(':').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(bad("a range needs three numbers"));
        }
        let start: f64 = parts[0].parse().map_err(|_| bad("not a number"))?;
        let stop: f64 = parts[1].parse().map_err(|_| bad("not a number"))?;
        let count: usize = parts[2]
            .parse()
            .map_err(|_| bad("COUNT must be a whole number"))?;
        if count == 0 {
            return Err(bad("empty range (COUNT = 0)"));
        }
        if count > 1_000_000 {
            return Err(bad("COUNT above 10^6"));
        }
        if count == 1 {
            return Ok(vec![start]);
        }
        return Ok((0..count)
            .map(|i| start + (stop - start) * i as f64 / (count - 1) as f64)
            .collect());
    }
    body.split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{}` is not a number", s.trim())))
        })
        .collect()
}
