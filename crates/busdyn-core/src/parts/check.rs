//! The rules a parts description must keep, shared by the file reader and the builder: each
//! refusal names its place as a key path (`body[1].mass_kg`) that the reader turns into a file
//! line and the builder into the part's name.

use nalgebra::DMatrix;

use super::assembly::{self, Coordinate};
use super::{Body, Link, PartsModel, ROAD, Sensor, VehicleParts};
use crate::error::BusdynError;
use crate::model::{MAX_CONDITION, MAX_TIME_SCALE_SPREAD};

/// A rule the description breaks, at key path `path`.
#[derive(Debug)]
pub(super) struct Refusal {
    /// Key path in a parts file (`link[2].bottom`), the place of the error.
    pub(super) path: String,
    /// What the value is (`body "front_axle" mass_kg (kg)`).
    pub(super) what: String,
    /// The value as given.
    pub(super) value: String,
    /// What would have been accepted.
    pub(super) allowed: String,
}

impl Refusal {
    fn new(path: String, what: String, value: impl ToString, allowed: impl Into<String>) -> Self {
        // Numbers as a message shows them (`1e300`, not 301 digits); text as given.
        let value = value.to_string();
        let value = if value.parse::<f64>().is_ok() {
            crate::error::short_value(&value)
        } else {
            value
        };
        Self {
            path,
            what,
            value,
            allowed: allowed.into(),
        }
    }

    /// The error of a parts file `source`, at the line `line_of` gives for the path.
    pub(super) fn in_file(self, source: &str, line_of: impl Fn(&str) -> usize) -> BusdynError {
        BusdynError::file(
            source,
            line_of(&self.path),
            format!(
                "{}: {} = {}: {}",
                self.path, self.what, self.value, self.allowed
            ),
        )
    }

    /// The error of a description built in code.
    pub(super) fn in_builder(self) -> BusdynError {
        BusdynError::invalid(
            format!("vehicle parts {}", self.what),
            self.value,
            self.allowed,
        )
    }
}

type Checked<T> = std::result::Result<T, Refusal>;

/// The model named by a file's `model` key.
pub(super) fn model(name: &str) -> Checked<PartsModel> {
    match name {
        "in-plane" => Ok(PartsModel::InPlane),
        "full" => Err(Refusal::new(
            "model".into(),
            "model".into(),
            format!("\"{name}\""),
            "\"in-plane\" (bounce and pitch); the full model with roll comes in a later version",
        )),
        _ => Err(Refusal::new(
            "model".into(),
            "model".into(),
            format!("\"{name}\""),
            "\"in-plane\" (bounce and pitch)",
        )),
    }
}

/// Check every rule and return the vehicle.
pub(super) fn check(
    name: String,
    model: PartsModel,
    bodies: Vec<Body>,
    links: Vec<Link>,
    sensors: Vec<Sensor>,
) -> Checked<VehicleParts> {
    if name.trim().is_empty() {
        return Err(Refusal::new(
            "name".into(),
            "vehicle name".into(),
            "\"\"",
            "a name for the vehicle",
        ));
    }
    if bodies.is_empty() {
        return Err(Refusal::new(
            "body".into(),
            "bodies".into(),
            "none",
            "at least one [[body]] held by a [[link]] to the road",
        ));
    }
    check_bodies(&bodies)?;
    check_links(&bodies, &links)?;
    check_sensors(&bodies, &sensors)?;
    let parts = VehicleParts {
        name,
        model,
        bodies,
        links,
        sensors,
    };
    check_mechanism(&parts)?;
    Ok(parts)
}

/// Names become column names and sweep keys (`force_<link>_n`, `<link>.damping_n_s_m`).
fn check_name(kind: &str, i: usize, name: &str, seen: &[&str]) -> Checked<()> {
    let path = format!("{kind}[{i}].name");
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if !ok {
        return Err(Refusal::new(
            path,
            format!("{kind} name"),
            format!("\"{name}\""),
            "a name of letters, digits, `_` and `-` (it becomes part of column names)",
        ));
    }
    if seen.contains(&name) {
        return Err(Refusal::new(
            path,
            format!("{kind} name"),
            format!("\"{name}\""),
            format!("a name no other {kind} has (each {kind} needs its own)"),
        ));
    }
    Ok(())
}

fn finite(path: String, what: String, v: f64) -> Checked<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Refusal::new(path, what, v, "a finite number"))
    }
}

fn check_bodies(bodies: &[Body]) -> Checked<()> {
    let mut seen = Vec::new();
    for (i, b) in bodies.iter().enumerate() {
        check_name("body", i, &b.name, &seen)?;
        if b.name == ROAD {
            return Err(Refusal::new(
                format!("body[{i}].name"),
                "body name".into(),
                "\"road\"",
                "another name: \"road\" is the bottom of a tyre link",
            ));
        }
        seen.push(&b.name);
        let what = |key: &str, unit: &str| format!("body \"{}\" {key} ({unit})", b.name);
        let path = |key: &str| format!("body[{i}].{key}");
        finite(path("x_m"), what("x_m", "m"), b.x_m)?;
        let positive = [("mass_kg", "kg", Some(b.mass_kg))];
        let inertia = [("pitch_inertia_kg_m2", "kg m^2", b.pitch_inertia_kg_m2)];
        for (key, unit, v) in positive.into_iter().chain(inertia) {
            let Some(v) = v else { continue };
            finite(path(key), what(key, unit), v)?;
            if v <= 0.0 {
                return Err(Refusal::new(
                    path(key),
                    what(key, unit),
                    v,
                    "a positive number",
                ));
            }
        }
    }
    Ok(())
}

fn check_links(bodies: &[Body], links: &[Link]) -> Checked<()> {
    let names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
    let known = format!("one of the bodies ({})", names.join(", "));
    let mut seen = Vec::new();
    for (i, l) in links.iter().enumerate() {
        check_name("link", i, &l.name, &seen)?;
        seen.push(&l.name);
        let what = |key: &str| format!("link \"{}\" {key}", l.name);
        let path = |key: &str| format!("link[{i}].{key}");
        if !names.contains(&l.top.as_str()) {
            let allowed = if l.top == ROAD {
                format!("{known}: the road is a link's bottom, below its top body")
            } else {
                known.clone()
            };
            return Err(Refusal::new(path("top"), what("top"), &l.top, allowed));
        }
        if l.bottom != ROAD && !names.contains(&l.bottom.as_str()) {
            let allowed = format!("{known}, or \"road\" for a tyre");
            return Err(Refusal::new(
                path("bottom"),
                what("bottom"),
                &l.bottom,
                allowed,
            ));
        }
        if l.bottom == l.top {
            return Err(Refusal::new(
                path("bottom"),
                what("bottom"),
                &l.bottom,
                format!(
                    "a body other than its top \"{}\" (a link joins two bodies)",
                    l.top
                ),
            ));
        }
        finite(path("x_m"), what("x_m (m)"), l.x_m)?;
        for (key, v) in [
            ("stiffness_n_m", l.stiffness_n_m),
            ("damping_n_s_m", l.damping_n_s_m),
        ] {
            finite(path(key), what(key), v)?;
            if v < 0.0 {
                return Err(Refusal::new(
                    path(key),
                    what(key),
                    v,
                    "zero or a positive number",
                ));
            }
        }
    }
    for (i, b) in bodies.iter().enumerate() {
        if !links.iter().any(|l| l.top == b.name || l.bottom == b.name) {
            return Err(Refusal::new(
                format!("body[{i}]"),
                format!("body \"{}\"", b.name),
                "held by no link",
                "a body that a [[link]] holds (as its top or bottom)",
            ));
        }
    }
    if !links.iter().any(Link::is_tyre) {
        return Err(Refusal::new(
            "link".into(),
            "links".into(),
            "no tyre",
            "at least one link with bottom = \"road\" (a tyre)",
        ));
    }
    Ok(())
}

fn check_sensors(bodies: &[Body], sensors: &[Sensor]) -> Checked<()> {
    let mut seen = Vec::new();
    for (i, s) in sensors.iter().enumerate() {
        check_name("sensor", i, &s.name, &seen)?;
        seen.push(&s.name);
        let what = |key: &str| format!("sensor \"{}\" {key}", s.name);
        let path = |key: &str| format!("sensor[{i}].{key}");
        if !bodies.iter().any(|b| b.name == s.body) {
            let names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
            return Err(Refusal::new(
                path("body"),
                what("body"),
                &s.body,
                format!("one of the bodies ({})", names.join(", ")),
            ));
        }
        finite(path("x_m"), what("x_m (m)"), s.x_m)?;
        finite(path("height_m"), what("height_m (m)"), s.height_m)?;
    }
    Ok(())
}

/// How a coordinate reads in a message: `bounce of "seat"`, `pitch of "body"`.
fn motion(parts: &VehicleParts, c: &Coordinate) -> String {
    let kind = if c.pitch { "pitch" } else { "bounce" };
    format!("{kind} of \"{}\"", parts.bodies[c.body].name)
}

/// Refuse a free mechanism (K singular or too ill-conditioned to solve), masses too far apart
/// for double precision, or time scales too far apart ([`MAX_CONDITION`],
/// [`MAX_TIME_SCALE_SPREAD`], the limits [`crate::model::Model::new`] applies).
fn check_mechanism(parts: &VehicleParts) -> Checked<()> {
    let coords = assembly::coordinates(parts);
    let (m, c, k) = assembly::mass_damping_stiffness(parts, &coords);
    let md = m.diagonal();
    let (lo, hi) = (md.argmin(), md.argmax());
    if hi.1 / lo.1 > MAX_CONDITION {
        return Err(Refusal::new(
            format!("body[{}]", coords[lo.0].body),
            format!(
                "masses and inertias (from {} to {})",
                motion(parts, &coords[lo.0]),
                motion(parts, &coords[hi.0])
            ),
            format!("{:e} to {:e}", lo.1, hi.1),
            format!(
                "masses and inertias within a factor {MAX_CONDITION:e} of each other: beyond it the model is numerically meaningless"
            ),
        ));
    }
    let eig = k.clone().symmetric_eigen();
    let (i_min, k_min) = eig.eigenvalues.argmin();
    let k_max = eig.eigenvalues.max();
    if k_min <= 0.0 || (k_max / k_min).is_nan() || k_max / k_min > MAX_CONDITION {
        let v = eig.eigenvectors.column(i_min);
        let vmax = v.amax();
        let free: Vec<String> = (0..v.len())
            .filter(|&i| v[i].abs() >= 0.3 * vmax)
            .map(|i| motion(parts, &coords[i]))
            .collect();
        let lead = coords[v.iamax()].body;
        return Err(Refusal::new(
            format!("body[{lead}]"),
            format!(
                "vehicle mechanism, free or nearly free ({})",
                free.join(" with ")
            ),
            format!("K's eigenvalues {k_min:.3e} to {k_max:.3e}"),
            format!(
                "links that hold every body's bounce and every pitching body's pitch to the road \
                 (K's eigenvalues, N/m and N m/rad, at most a factor {MAX_CONDITION:e} apart): add a link, give \
                 the links stiffness, or place them apart on a pitching body"
            ),
        ));
    }
    let spread = time_scale_spread(&md, &c, &k);
    if spread.is_nan() || spread > MAX_TIME_SCALE_SPREAD {
        return Err(Refusal::new(
            "link".into(),
            "time-scale spread of the vehicle (fastest rate over slowest frequency)".into(),
            format!("{spread:.1e}"),
            format!(
                "at most {MAX_TIME_SCALE_SPREAD:e}: beyond it the eigenvalues span more than the 16 digits of a double (check the dampings against the stiffnesses and masses)"
            ),
        ));
    }
    Ok(())
}

/// max(ω_max, β_max)/ω_min with ω² the eigenvalues of M^-½ K M^-½ and β those of M^-½ C M^-½.
fn time_scale_spread(md: &nalgebra::DVector<f64>, c: &DMatrix<f64>, k: &DMatrix<f64>) -> f64 {
    let s = md.map(|v| 1.0 / v.sqrt());
    let scaled =
        |x: &DMatrix<f64>| DMatrix::from_fn(x.nrows(), x.ncols(), |i, j| s[i] * x[(i, j)] * s[j]);
    let w2 = scaled(k).symmetric_eigenvalues();
    let beta = scaled(c).symmetric_eigenvalues().max();
    let (w_min, w_max) = (w2.min().max(0.0).sqrt(), w2.max().sqrt());
    w_max.max(beta) / w_min
}
