//! Sweep axes: what is varied and over which values, parsed from the `NAME=VALUES` text that
//! the CLI's `--vary` and Python's `sweep(vary=[...])` share.

use serde::Serialize;

use crate::error::{BusdynError, Result};
use crate::nonlinear::{NONLINEAR_GROUPS, Nonlinear, nonlinear_param_names};
use crate::params::{BusParams, param_info, param_names};
use crate::road::RoadClass;

/// Parameter groups the paper varies together (docs/sweeps.md, "Axes").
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
    /// One or several nonlinear settings changed together (`front_rebound_ratio`, …).
    Nonlinear(Vec<&'static str>),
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

/// The values of an axis: numbers, or ISO 8608 classes for a class axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum AxisValues {
    /// Numbers (per cent, factors or SI values for parameters; km/h; seeds).
    Numbers(Vec<f64>),
    /// Road classes.
    Classes(Vec<RoadClass>),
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
    /// The values, in grid order.
    pub values: AxisValues,
}

/// Every name an axis may have.
pub fn axis_names() -> Vec<String> {
    let mut v: Vec<String> = GROUPS.iter().map(|(g, _)| g.to_string()).collect();
    v.extend(param_names().into_iter().map(String::from));
    v.extend(NONLINEAR_GROUPS.iter().map(|(g, _)| g.to_string()));
    v.extend(nonlinear_param_names().into_iter().map(String::from));
    v.extend(["speed_kmh", "seed", "class"].map(String::from));
    v
}

/// What `NAME` names as an axis.
fn target_of(name: &str) -> Result<Target> {
    if let Some((_, members)) = GROUPS.iter().find(|(g, _)| *g == name) {
        return Ok(Target::Params(members.to_vec()));
    }
    if let Some(info) = param_info(name) {
        return Ok(Target::Params(vec![info.name]));
    }
    if let Some((_, members)) = NONLINEAR_GROUPS.iter().find(|(g, _)| *g == name) {
        return Ok(Target::Nonlinear(members.to_vec()));
    }
    if let Some(n) = nonlinear_param_names().into_iter().find(|n| *n == name) {
        return Ok(Target::Nonlinear(vec![n]));
    }
    match name {
        "speed_kmh" | "speed" => Ok(Target::Speed),
        "seed" => Ok(Target::Seed),
        "class" => Ok(Target::Class),
        _ => Err(BusdynError::invalid(
            "sweep axis name",
            name,
            format!("one of {}", axis_names().join(", ")),
        )),
    }
}

/// The forms VALUES may take for an axis of `target`, for error messages.
fn forms(target: &Target) -> &'static str {
    match target {
        Target::Params(_) => {
            "per cent changes (-50,0,50 or -50:50:5), `scale:` factors (scale:0.5,1,1.5) or \
             `abs:` SI values (abs:300000,400000)"
        }
        Target::Nonlinear(_) => {
            "values of the nonlinear setting (ratios, m, m/s; e.g. 1:4:7), or `pct:`/`scale:` \
             changes of the vehicle's setting"
        }
        Target::Speed => "speeds in km/h (60,80,100 or 40:120:5)",
        Target::Seed => "whole-number seeds (1,2,3 or 1:10:10)",
        Target::Class => "ISO 8608 class letters (A,B,C)",
    }
}

impl Axis {
    /// Number of values.
    pub fn len(&self) -> usize {
        match &self.values {
            AxisValues::Numbers(v) => v.len(),
            AxisValues::Classes(c) => c.len(),
        }
    }

    /// True if the axis has no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The numbers of a numeric axis (`None` for a class axis).
    pub fn numbers(&self) -> Option<&[f64]> {
        match &self.values {
            AxisValues::Numbers(v) => Some(v),
            AxisValues::Classes(_) => None,
        }
    }

    /// Value `i` as text (`-25`, `B`), for labels and messages.
    pub fn value_label(&self, i: usize) -> String {
        match &self.values {
            AxisValues::Numbers(v) => format!("{}", v[i]),
            AxisValues::Classes(c) => c[i].to_string(),
        }
    }

    /// A numeric axis called `name` (a parameter, a group, `speed_kmh` or `seed`) over `values`,
    /// read as `mode` (speed and seed take [`ValueMode::Absolute`] only).
    pub fn numeric(name: &str, mode: ValueMode, values: Vec<f64>) -> Result<Self> {
        let target = target_of(name.trim())?;
        let ok_mode = match target {
            Target::Params(_) | Target::Nonlinear(_) => true,
            Target::Speed | Target::Seed => mode == ValueMode::Absolute,
            Target::Class => false,
        };
        if !ok_mode {
            return Err(BusdynError::invalid(
                format!("sweep axis {name}"),
                format!("{mode:?} numbers"),
                forms(&target),
            ));
        }
        let axis = Self {
            name: name.trim().to_string(),
            target,
            mode,
            values: AxisValues::Numbers(values),
        };
        axis.check_values()?;
        Ok(axis)
    }

    /// A numeric axis with the usual reading of its numbers: per cent for parameters and groups,
    /// values for nonlinear settings, km/h for speed, whole numbers for seeds.
    pub fn numbers_default(name: &str, values: Vec<f64>) -> Result<Self> {
        let mode = match target_of(name.trim())? {
            Target::Params(_) => ValueMode::Percent,
            _ => ValueMode::Absolute,
        };
        Self::numeric(name, mode, values)
    }

    /// A road-class axis.
    pub fn classes(values: Vec<RoadClass>) -> Result<Self> {
        let axis = Self {
            name: "class".into(),
            target: Target::Class,
            mode: ValueMode::Absolute,
            values: AxisValues::Classes(values),
        };
        axis.check_values()?;
        Ok(axis)
    }

    /// A parameter-group axis in per cent (what the paper's study uses).
    pub fn percent(name: &str, values: &[f64]) -> Result<Self> {
        Self::numeric(name, ValueMode::Percent, values.to_vec())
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
        Self::parse_values(name, rest)
    }

    /// The axis `name` over VALUES written as in [`Axis::parse`].
    pub fn parse_values(name: &str, values: &str) -> Result<Self> {
        let target = target_of(name)?;
        let rest = values.trim();
        match target {
            Target::Class => {
                let classes = rest
                    .split(',')
                    .filter(|s| !s.trim().is_empty())
                    .map(|s| {
                        s.parse::<RoadClass>().map_err(|_| {
                            BusdynError::invalid(
                                format!("sweep axis {name} values"),
                                short(rest),
                                forms(&target),
                            )
                        })
                    })
                    .collect::<Result<_>>()?;
                Self::classes(classes)
            }
            Target::Params(_) | Target::Nonlinear(_) => {
                // Nonlinear settings are ratios and travels: plain values are absolute.
                let plain = if matches!(target, Target::Params(_)) {
                    ValueMode::Percent
                } else {
                    ValueMode::Absolute
                };
                let (mode, body) = if let Some(b) = rest.strip_prefix("pct:") {
                    (ValueMode::Percent, b)
                } else if let Some(b) = rest.strip_prefix("scale:") {
                    (ValueMode::Scale, b)
                } else if let Some(b) = rest.strip_prefix("abs:") {
                    (ValueMode::Absolute, b)
                } else {
                    (plain, rest)
                };
                Self::numeric(name, mode, parse_numbers(name, body, &target)?)
            }
            Target::Speed | Target::Seed => Self::numeric(
                name,
                ValueMode::Absolute,
                parse_numbers(name, rest, &target)?,
            ),
        }
    }

    fn check_values(&self) -> Result<()> {
        if self.is_empty() {
            return Err(BusdynError::invalid(
                format!("sweep axis {}", self.name),
                "no values",
                "at least one value",
            ));
        }
        let Some(numbers) = self.numbers() else {
            return Ok(());
        };
        for &v in numbers {
            let ok = match (&self.target, self.mode) {
                (Target::Speed, _) => v > 0.0 && v <= 400.0,
                (Target::Seed, _) => {
                    v >= 0.0 && v.fract() == 0.0 && v <= crate::defaults::MAX_SEED as f64
                }
                (Target::Params(_) | Target::Nonlinear(_), ValueMode::Percent) => v > -100.0,
                (Target::Params(_) | Target::Nonlinear(_), ValueMode::Scale) => v > 0.0,
                (Target::Params(_) | Target::Nonlinear(_), ValueMode::Absolute) => true,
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
                    format!(
                        "{allowed}; VALUES for {} are {}",
                        self.name,
                        forms(&self.target)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Apply value `i` of this axis to `params` (parameter axes only); `base` holds the values
    /// per cent and scale changes refer to.
    pub fn apply_params(&self, i: usize, base: &BusParams, params: &mut BusParams) -> Result<()> {
        if let Target::Params(names) = &self.target {
            for n in names {
                params.set(n, self.value_of(i, n, base.get(n))?)?;
            }
        }
        Ok(())
    }

    /// Apply value `i` of this axis to the nonlinear settings `nl` (nonlinear axes only);
    /// `base` holds the values per cent and scale changes refer to.
    pub fn apply_nonlinear(&self, i: usize, base: &Nonlinear, nl: &mut Nonlinear) -> Result<()> {
        if let Target::Nonlinear(names) = &self.target {
            for n in names {
                nl.set(n, self.value_of(i, n, base.relative_base(n))?)?;
            }
        }
        Ok(())
    }

    /// The value setting `n` takes at value `i` of this axis, from its base value `base`
    /// (`None`: unset, which only absolute values may replace).
    fn value_of(&self, i: usize, n: &str, base: Option<f64>) -> Result<f64> {
        let v = match &self.values {
            AxisValues::Numbers(v) => v[i],
            AxisValues::Classes(_) => unreachable!("parameter axes hold numbers"),
        };
        match (self.mode, base) {
            (ValueMode::Absolute, _) => Ok(v),
            (ValueMode::Percent, Some(b)) => Ok(b * (1.0 + v / 100.0)),
            (ValueMode::Scale, Some(b)) => Ok(b * v),
            (_, None) => Err(BusdynError::invalid(
                format!("sweep axis {}", self.name),
                self.values_text(),
                format!(
                    "absolute values (abs:) or a base value for it in the [nonlinear] table: a \
                     relative change needs one, and the base vehicle leaves {n} unset"
                ),
            )),
        }
    }

    /// Refuse this axis, before any case runs, when it cannot change the model — a nonlinear
    /// setting the model does not read (a blow-off ratio without a blow-off velocity, a stop
    /// stiffness without its gap) whatever the other axes `axes` set, a relative change of an
    /// unset setting, or relative changes of a zero base value — or when one of its values
    /// leaves the range a parameter file allows for the setting.
    pub fn check_against(&self, params: &BusParams, base: &Nonlinear, axes: &[Axis]) -> Result<()> {
        let names = match &self.target {
            Target::Params(n) | Target::Nonlinear(n) => n,
            _ => return Ok(()),
        };
        let nonlinear = matches!(self.target, Target::Nonlinear(_));
        for n in names {
            if nonlinear {
                self.check_read(n, base, axes)?;
            }
            let b = if nonlinear {
                base.relative_base(n)
            } else {
                params.get(n)
            };
            let mut values = Vec::with_capacity(self.len());
            for i in 0..self.len() {
                let new = self.value_of(i, n, b)?;
                let range = if nonlinear {
                    Nonlinear::check_value(n, new)
                } else {
                    crate::params::check_param(n, new)
                };
                range.map_err(|e| self.value_error(i, n, new, e))?;
                values.push(new);
            }
            if values.len() > 1 && values.iter().all(|v| *v == values[0]) {
                return Err(BusdynError::invalid(
                    format!("sweep axis {}", self.name),
                    self.values_text(),
                    format!(
                        "values that change {n}: every value gives {n} = {} (relative changes \
                         of a base value {} change nothing; give abs: values)",
                        values[0],
                        b.unwrap_or(f64::NAN)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Refuse a nonlinear axis on `n` when the model reads `n` neither with the base settings
    /// nor with any value another axis of `axes` gives (one other setting decides, so trying
    /// each other axis's values one at a time covers every combination).
    fn check_read(&self, n: &str, base: &Nonlinear, axes: &[Axis]) -> Result<()> {
        let Err(why) = base.reads(n) else {
            return Ok(());
        };
        for other in axes.iter().filter(|a| !std::ptr::eq(*a, self)) {
            for i in 0..other.len() {
                let mut nl = base.clone();
                if other.apply_nonlinear(i, base, &mut nl).is_ok() && nl.reads(n).is_ok() {
                    return Ok(());
                }
            }
        }
        Err(BusdynError::invalid(
            format!("sweep axis {}", self.name),
            self.values_text(),
            format!(
                "a setting the model reads: {n} changes nothing because {why}; give the vehicle \
                 what it needs in the [nonlinear] table of the parameter file \
                 (docs/nonlinear.md), or vary that setting too"
            ),
        ))
    }

    /// The error for value `i` of this axis giving setting `n` the value `new`, outside the
    /// range `e` states.
    fn value_error(&self, i: usize, n: &str, new: f64, e: BusdynError) -> BusdynError {
        let allowed = match &e {
            BusdynError::InvalidValue { name, allowed, .. } => format!("{name}: {allowed}"),
            other => other.to_string(),
        };
        let gives = if self.mode == ValueMode::Absolute {
            String::new()
        } else {
            format!("it gives {n} = {new}, but ")
        };
        BusdynError::invalid(
            format!("sweep axis {} value", self.name),
            self.value_label(i),
            format!("{gives}{allowed} (the range a parameter file allows)"),
        )
    }

    /// The values as text for messages (`0.2,0.5,5`), cut when long.
    fn values_text(&self) -> String {
        let all: Vec<String> = (0..self.len()).map(|i| self.value_label(i)).collect();
        let prefix = match (&self.target, self.mode) {
            (Target::Params(_) | Target::Nonlinear(_), ValueMode::Percent) => "pct:",
            (Target::Params(_) | Target::Nonlinear(_), ValueMode::Scale) => "scale:",
            (Target::Params(_), ValueMode::Absolute) => "abs:",
            _ => "",
        };
        short(&format!("{prefix}{}", all.join(",")))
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
            (Target::Nonlinear(_), ValueMode::Percent) => format!("{}_pct", self.name),
            (Target::Nonlinear(_), ValueMode::Scale) => format!("{}_scale", self.name),
            // Nonlinear names carry their unit already (`bump_stop_gap_m`) or are ratios.
            (Target::Nonlinear(_), ValueMode::Absolute) => self.name.clone(),
            (Target::Speed, _) => "speed_kmh".into(),
            (Target::Seed, _) => "seed".into(),
            (Target::Class, _) => "class".into(),
        }
    }
}

fn parse_numbers(name: &str, body: &str, target: &Target) -> Result<Vec<f64>> {
    let bad = |what: &str| {
        BusdynError::invalid(
            format!("sweep axis {name} values"),
            short(body),
            format!(
                "{what}; a comma list or a range START:STOP:COUNT of {}",
                forms(target)
            ),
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
                .map_err(|_| bad(&format!("`{}` is not a number", short(s.trim()))))
        })
        .collect()
}

/// `s` cut to its first 40 characters for messages (a value may be megabytes long).
fn short(s: &str) -> String {
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s.to_string()
    }
}
