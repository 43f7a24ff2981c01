//! Road options shared by every subcommand that drives the bus, and `busdyn road`.

use std::path::PathBuf;

use busdyn_core::road::{self, Bump, Iso8608, MovingAverageBandPass, Profile, RoadClass, RoadSpec};
use busdyn_core::{BusdynError, Result};
use clap::Args;

use crate::output::write_atomically;

/// Where the road comes from: a CSV file, an ISO 8608 synthetic road, or the default road;
/// optionally with a bump added and a band-pass applied.
#[derive(Args, Debug, Clone, Default)]
pub struct RoadArgs {
    /// Road profile CSV (`distance_m,elevation_m[,elevation_right_m]`); default: the embedded
    /// default road.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["class", "gd_n0"])]
    pub road: Option<PathBuf>,
    /// Synthetic ISO 8608 road of class A–H (geometric-mean Gd(n0)).
    #[arg(long, value_name = "A-H")]
    pub class: Option<String>,
    /// Synthetic ISO 8608 road with this Gd(n0), m^3 (instead of --class).
    #[arg(
        long,
        value_name = "M3",
        conflicts_with = "class",
        allow_negative_numbers = true
    )]
    pub gd_n0: Option<f64>,
    /// Waviness w of the synthetic road [default: 2].
    #[arg(long, allow_negative_numbers = true)]
    pub waviness: Option<f64>,
    /// Seed of the synthetic road [default: 1].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Length of the synthetic road, m [default: 250].
    #[arg(long, allow_negative_numbers = true)]
    pub length: Option<f64>,
    /// Point spacing of the synthetic road, m [default: 0.05].
    #[arg(long, allow_negative_numbers = true)]
    pub spacing: Option<f64>,
    /// Add a cosine bump of this height, m (negative: a pothole).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub bump_height: Option<f64>,
    /// Bump base length, m [default: 8].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub bump_length: Option<f64>,
    /// Bump centre along the profile, m [default: 80].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub bump_at: Option<f64>,
    /// Moving-average band-pass SHORT,LONG wavelengths in m (the paper: 0.74,44.44).
    #[arg(long, value_name = "SHORT,LONG")]
    pub bandpass: Option<String>,
}

impl RoadArgs {
    /// Options that only shape a synthetic road or a bump must not be given without one: they
    /// would be silently ignored.
    pub fn check_applicable(&self) -> Result<()> {
        let synthetic = self.class.is_some() || self.gd_n0.is_some();
        let unused = [
            ("--waviness", self.waviness.is_some()),
            ("--seed", self.seed.is_some()),
            ("--length", self.length.is_some()),
            ("--spacing", self.spacing.is_some()),
        ];
        if let Some((flag, _)) = unused.iter().find(|(_, given)| *given && !synthetic) {
            return Err(BusdynError::invalid(
                flag.to_string(),
                "given",
                "only together with a synthetic road (--class or --gd-n0)",
            ));
        }
        let bump_shape = [
            ("--bump-length", self.bump_length.is_some()),
            ("--bump-at", self.bump_at.is_some()),
        ];
        if let Some((flag, _)) = bump_shape
            .iter()
            .find(|(_, given)| *given && self.bump_height.is_none())
        {
            return Err(BusdynError::invalid(
                flag.to_string(),
                "given",
                "only together with --bump-height",
            ));
        }
        Ok(())
    }

    fn bump(&self) -> Option<Bump> {
        self.bump_height.map(|h| Bump {
            height_m: h,
            length_m: self.bump_length.unwrap_or(8.0),
            center_m: self.bump_at.unwrap_or(80.0),
        })
    }

    /// True when no option changes the default road.
    pub fn is_default(&self) -> bool {
        self.road.is_none()
            && self.class.is_none()
            && self.gd_n0.is_none()
            && self.bump_height.is_none()
            && self.bandpass.is_none()
    }

    /// The synthetic recipe these options describe (ISO 8608 with optional bump and band-pass),
    /// or `None` for a file road; sweeps rebuild it for seed and class axes.
    pub fn synthetic_spec(&self) -> Result<Option<RoadSpec>> {
        if self.road.is_some() {
            return Ok(None);
        }
        if self.class.is_none() && self.gd_n0.is_none() {
            // A bump or band-pass on top of the default road makes it a fixed profile.
            let plain = self.bump_height.is_none() && self.bandpass.is_none();
            return Ok(plain.then(RoadSpec::default_road));
        }
        let class = self
            .class
            .as_deref()
            .map(str::parse::<RoadClass>)
            .transpose()?;
        let iso = self.iso()?;
        let bump = self.bump();
        let bandpass = self.bandpass.as_deref().map(parse_bandpass).transpose()?;
        Ok(Some(RoadSpec {
            iso,
            class,
            bump,
            bandpass,
            zero_start: false,
        }))
    }

    fn iso(&self) -> Result<Iso8608> {
        let gd = match (&self.class, self.gd_n0) {
            (Some(c), _) => c.parse::<RoadClass>()?.gd_n0(),
            (None, Some(g)) => g,
            (None, None) => RoadClass::A.gd_n0(),
        };
        let spacing = self.spacing.unwrap_or(0.05);
        let mut iso = Iso8608::class(
            RoadClass::A,
            self.length.unwrap_or(250.0),
            spacing,
            self.seed.unwrap_or(1),
        );
        iso.gd_n0 = gd;
        iso.waviness = self.waviness.unwrap_or(2.0);
        iso.n_max = iso.n_max.min(0.5 / spacing);
        Ok(iso)
    }

    /// Build the profile these options describe.
    pub fn build(&self) -> Result<Profile> {
        self.check_applicable()?;
        let mut p = if let Some(path) = &self.road {
            let text = std::fs::read_to_string(path).map_err(|e| BusdynError::Io {
                action: "read".into(),
                file: path.display().to_string(),
                message: e.to_string(),
            })?;
            road::profile_from_csv_str(&text, &path.display().to_string())?
        } else if self.class.is_some() || self.gd_n0.is_some() {
            self.iso()?.generate()?
        } else {
            road::default_road().clone()
        };
        if let Some(b) = self.bump() {
            p = b.apply(&p)?;
        }
        if let Some(spec) = &self.bandpass {
            p = parse_bandpass(spec)?.apply(&p)?;
        }
        Ok(p)
    }
}

fn parse_bandpass(spec: &str) -> Result<MovingAverageBandPass> {
    let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
    let bad = || {
        BusdynError::invalid(
            "--bandpass",
            spec,
            "two wavelengths in m, SHORT,LONG, e.g. 0.74,44.44",
        )
    };
    if parts.len() != 2 {
        return Err(bad());
    }
    let short: f64 = parts[0].parse().map_err(|_| bad())?;
    let long: f64 = parts[1].parse().map_err(|_| bad())?;
    Ok(MovingAverageBandPass {
        short_m: short,
        long_m: long,
    })
}

/// `busdyn road`: build a road and write it as CSV.
#[derive(Args, Debug)]
pub struct RoadCmdArgs {
    #[command(flatten)]
    pub road: RoadArgs,
    /// Regenerate the default road from its specification (what data/default_road.csv holds).
    #[arg(long, conflicts_with_all = ["road", "class", "gd_n0"])]
    pub regenerate_default: bool,
    /// Output CSV file; default: standard output.
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Run `busdyn road`.
pub fn run(a: &RoadCmdArgs) -> Result<()> {
    let (p, comment) = if a.regenerate_default {
        (
            road::generate_default_road()?,
            road::DEFAULT_ROAD_LABEL.to_string(),
        )
    } else {
        let p = a.road.build()?;
        let c = p.describe();
        (p, c)
    };
    let text = road::profile_to_csv_string(&p, &format!("busdyn road: {comment}"));
    match &a.out {
        Some(path) => write_atomically(path, text.as_bytes()),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
