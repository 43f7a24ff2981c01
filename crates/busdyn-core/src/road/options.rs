//! A road as users describe it — a file, an ISO 8608 class or Gd(n0) with its settings, a bump,
//! a band-pass — and the [`Road`] built from that description: the profile together with the
//! synthetic recipe that can rebuild it, so sweeps can vary its seed or class. The command line
//! and Python build roads only through these two types.

use std::path::PathBuf;
use std::sync::Arc;

use super::{
    Bump, Iso8608, MovingAverageBandPass, Profile, ProfileFilter, RoadClass, RoadSource, RoadSpec,
    default_road,
};
use crate::defaults;
use crate::error::{BusdynError, Result};

/// A road profile and, when it has one, the synthetic recipe that rebuilds it.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    /// The profile the bus drives on (shared, never mutated).
    pub profile: Arc<Profile>,
    /// The recipe (ISO 8608 track, then at most one bump, then at most one band-pass) that
    /// rebuilds `profile`; `None` for measured profiles and for edits a recipe cannot express.
    pub recipe: Option<RoadSpec>,
    /// Profile filters applied, in order, to what the recipe builds (already applied to
    /// `profile`), so that a sweep rebuilding the road per seed or class filters every build
    /// the same way (e.g. the tyre footprint). Empty without a recipe: a fixed profile carries
    /// its filters in itself.
    pub filters: Vec<ProfileFilter>,
}

impl Road {
    /// The shipped default road (a synthetic stand-in for the paper's measured road).
    pub fn default_road() -> Self {
        static ROAD: std::sync::OnceLock<Arc<Profile>> = std::sync::OnceLock::new();
        Self {
            profile: Arc::clone(ROAD.get_or_init(|| Arc::new(default_road().clone()))),
            recipe: Some(RoadSpec::default_road()),
            filters: Vec::new(),
        }
    }

    /// A fixed profile without a recipe (measured, from arrays or edited).
    pub fn fixed(profile: Profile) -> Self {
        Self {
            profile: Arc::new(profile),
            recipe: None,
            filters: Vec::new(),
        }
    }

    /// A synthetic ISO 8608 road; `class` records the class it was made from, if any.
    pub fn iso8608(iso: Iso8608, class: Option<RoadClass>) -> Result<Self> {
        let profile = iso.generate()?;
        Ok(Self {
            profile: Arc::new(profile),
            recipe: Some(RoadSpec {
                iso,
                class,
                bump: None,
                bandpass: None,
                zero_start: false,
            }),
            filters: Vec::new(),
        })
    }

    /// This road with `bump` added to every track. The recipe survives only if it had no bump,
    /// no band-pass and no filter yet (a recipe applies one bump, then one band-pass, then the
    /// filters).
    pub fn with_bump(&self, bump: Bump) -> Result<Self> {
        let profile = bump.apply(&self.profile)?;
        let recipe = self
            .recipe
            .as_ref()
            .filter(|_| self.filters.is_empty())
            .filter(|s| s.bump.is_none() && s.bandpass.is_none() && !s.zero_start)
            .map(|s| RoadSpec {
                bump: Some(bump),
                ..s.clone()
            });
        Ok(Self {
            profile: Arc::new(profile),
            recipe,
            filters: Vec::new(),
        })
    }

    /// This road through the moving-average band-pass `filter`. The recipe survives only if it
    /// had no band-pass and no filter yet.
    pub fn with_bandpass(&self, filter: MovingAverageBandPass) -> Result<Self> {
        let profile = filter.apply(&self.profile)?;
        let recipe = self
            .recipe
            .as_ref()
            .filter(|_| self.filters.is_empty())
            .filter(|s| s.bandpass.is_none() && !s.zero_start)
            .map(|s| RoadSpec {
                bandpass: Some(filter),
                ..s.clone()
            });
        Ok(Self {
            profile: Arc::new(profile),
            recipe,
            filters: Vec::new(),
        })
    }

    /// This road through the wavelength filter `filter` (every track). A synthetic road keeps
    /// its recipe and records the filter, so sweeps filter every rebuild the same way.
    pub fn with_filter(&self, filter: ProfileFilter) -> Result<Self> {
        let profile = filter.apply(&self.profile)?;
        let filters = match &self.recipe {
            Some(_) => self.filters.iter().copied().chain([filter]).collect(),
            None => Vec::new(),
        };
        Ok(Self {
            profile: Arc::new(profile),
            recipe: self.recipe.clone(),
            filters,
        })
    }

    /// True if sweeps can rebuild this road with another seed or class.
    pub fn is_synthetic(&self) -> bool {
        self.recipe.is_some()
    }

    /// The road of a sweep: the recipe (with this road's filters applied to every build) when
    /// there is one, the fixed profile otherwise.
    pub fn sweep_source(&self) -> RoadSource {
        match &self.recipe {
            Some(s) if self.filters.is_empty() => RoadSource::Synthetic(s.clone()),
            Some(s) => RoadSource::Filtered {
                base: Box::new(RoadSource::Synthetic(s.clone())),
                filters: self.filters.clone(),
            },
            None => RoadSource::Fixed((*self.profile).clone()),
        }
    }

    /// One-line description for summaries and file headers (names the synthetic default road
    /// as such).
    pub fn describe(&self) -> String {
        self.profile.describe()
    }
}

/// How the roughness of a synthetic ISO 8608 track is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Roughness {
    /// A class A–H, at its geometric-mean Gd(n0).
    Class(RoadClass),
    /// An explicit Gd(n0), m³.
    GdN0(f64),
}

/// The options of a road as a user gives them (command-line flags, Python keywords). Every
/// field is optional; what is left out takes its value from [`crate::defaults`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RoadOptions {
    /// A profile file (CSV, text ERD or OpenCRG, told apart by content); excludes a synthetic road.
    pub file: Option<PathBuf>,
    /// ISO 8608 class of a synthetic road.
    pub class: Option<RoadClass>,
    /// Gd(n0) of a synthetic road, m³ (instead of a class).
    pub gd_n0_m3: Option<f64>,
    /// Waviness w of a synthetic road.
    pub waviness: Option<f64>,
    /// Seed of a synthetic road.
    pub seed: Option<u64>,
    /// Length of a synthetic road, m.
    pub length_m: Option<f64>,
    /// Point spacing of a synthetic road, m.
    pub spacing_m: Option<f64>,
    /// Wheel tracks of a synthetic road: 1, or 2 correlated tracks whose average drives the
    /// model (docs/roads.md, Two tracks).
    pub tracks: Option<u8>,
    /// Distance between the two tracks of a synthetic two-track road, or between the wheel
    /// tracks sampled from an OpenCRG surface file, m.
    pub track_width_m: Option<f64>,
    /// Lowest spatial frequency of a synthetic road, cycles/m.
    pub n_min_cycles_m: Option<f64>,
    /// Highest spatial frequency of a synthetic road, cycles/m.
    pub n_max_cycles_m: Option<f64>,
    /// Height of a cosine bump to add, m (negative: a pothole).
    pub bump_height_m: Option<f64>,
    /// Base length of the bump, m.
    pub bump_length_m: Option<f64>,
    /// Centre of the bump along the profile, m.
    pub bump_at_m: Option<f64>,
    /// Moving-average band-pass (short, long) wavelengths, m.
    pub bandpass_m: Option<(f64, f64)>,
    /// Tyre contact length, m: the profile under the wheels is averaged over it (the
    /// fixed-footprint enveloping filter, [`ProfileFilter::TyreFootprint`]), applied last.
    pub tyre_contact_length_m: Option<f64>,
}

impl RoadOptions {
    /// The roughness of the synthetic road these options ask for, if any.
    pub fn roughness(&self) -> Result<Option<Roughness>> {
        match (self.class, self.gd_n0_m3) {
            (Some(c), None) => Ok(Some(Roughness::Class(c))),
            (None, Some(g)) => Ok(Some(Roughness::GdN0(g))),
            (None, None) => Ok(None),
            (Some(c), Some(g)) => Err(BusdynError::invalid(
                "ISO 8608 road",
                format!("class {c} and Gd(n0) {g} m^3"),
                "either a class or Gd(n0), not both",
            )),
        }
    }

    /// Options that only shape a synthetic road or a bump must not be given without one (they
    /// would be silently ignored), and a file excludes a synthetic road.
    pub fn check_applicable(&self) -> Result<()> {
        let synthetic = self.roughness()?.is_some();
        if self.file.is_some() && synthetic {
            return Err(BusdynError::invalid(
                "road",
                "a profile file and a synthetic class/Gd(n0)",
                "one of the two",
            ));
        }
        let shaping = [
            ("waviness", self.waviness.is_some()),
            ("seed", self.seed.is_some()),
            ("length", self.length_m.is_some()),
            ("spacing", self.spacing_m.is_some()),
            ("n_min", self.n_min_cycles_m.is_some()),
            ("n_max", self.n_max_cycles_m.is_some()),
            ("tracks", self.tracks.is_some()),
            // With a file the width places an OpenCRG surface's wheel tracks.
            (
                "track width",
                self.track_width_m.is_some() && self.file.is_none(),
            ),
        ];
        if let Some((name, _)) = shaping.iter().find(|(_, given)| *given && !synthetic) {
            return Err(BusdynError::invalid(
                format!("road option {name}"),
                "given",
                "only together with a synthetic road (a class or Gd(n0))",
            ));
        }
        if let Some(t) = self.tracks.filter(|t| !matches!(t, 1 | 2)) {
            return Err(BusdynError::invalid(
                "road tracks",
                t,
                "1 (one track) or 2 (correlated left and right tracks)",
            ));
        }
        if self.track_width_m.is_some() && self.file.is_none() && self.tracks != Some(2) {
            return Err(BusdynError::invalid(
                "road option track width",
                "given",
                "only together with two tracks",
            ));
        }
        let bump_shape = [
            ("bump length", self.bump_length_m.is_some()),
            ("bump position", self.bump_at_m.is_some()),
        ];
        if let Some((name, _)) = bump_shape
            .iter()
            .find(|(_, given)| *given && self.bump_height_m.is_none())
        {
            return Err(BusdynError::invalid(
                format!("road option {name}"),
                "given",
                "only together with a bump height",
            ));
        }
        Ok(())
    }

    /// True when no option changes the default road.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The ISO 8608 settings of the synthetic road, with every default filled in and the band's
    /// upper end clamped to the profile's Nyquist frequency 1/(2·spacing) unless given.
    pub fn iso8608(&self, roughness: Roughness) -> Iso8608 {
        let iso = iso8608(
            roughness,
            self.length_m.unwrap_or(defaults::ROAD_LENGTH_M),
            self.spacing_m.unwrap_or(defaults::ROAD_SPACING_M),
            self.seed.unwrap_or(defaults::ROAD_SEED),
            self.waviness.unwrap_or(defaults::WAVINESS),
            self.n_min_cycles_m,
            self.n_max_cycles_m,
        );
        Iso8608 {
            tracks: self.tracks.unwrap_or(defaults::ROAD_TRACKS),
            track_width_m: self.track_width_m.unwrap_or(defaults::TRACK_WIDTH_M),
            ..iso
        }
    }

    /// The bump these options add, with the default length and position filled in.
    pub fn bump(&self) -> Option<Bump> {
        self.bump_height_m.map(|h| Bump {
            height_m: h,
            length_m: self.bump_length_m.unwrap_or(defaults::BUMP_LENGTH_M),
            center_m: self.bump_at_m.unwrap_or(defaults::BUMP_AT_M),
        })
    }

    /// The band-pass these options apply.
    pub fn bandpass(&self) -> Option<MovingAverageBandPass> {
        self.bandpass_m
            .map(|(short_m, long_m)| MovingAverageBandPass { short_m, long_m })
    }

    /// The tyre-footprint filter these options apply.
    pub fn tyre_footprint(&self) -> Option<ProfileFilter> {
        self.tyre_contact_length_m
            .map(ProfileFilter::tyre_footprint)
    }

    /// Build the road: the file, the synthetic road or the default road, then the bump, then
    /// the band-pass, then the tyre footprint.
    pub fn build(&self) -> Result<Road> {
        self.check_applicable()?;
        if self.is_default() {
            return Ok(Road::default_road());
        }
        let mut road = match (&self.file, self.roughness()?) {
            (Some(path), _) => Road::fixed(super::crg::read_road_file(path, self.track_width_m)?),
            (None, Some(r)) => Road::iso8608(self.iso8608(r), class_of(r))?,
            (None, None) => Road::default_road(),
        };
        if let Some(b) = self.bump() {
            road = road.with_bump(b)?;
        }
        if let Some(f) = self.bandpass() {
            road = road.with_bandpass(f)?;
        }
        if let Some(f) = self.tyre_footprint() {
            road = road.with_filter(f)?;
        }
        Ok(road)
    }
}

fn class_of(r: Roughness) -> Option<RoadClass> {
    match r {
        Roughness::Class(c) => Some(c),
        Roughness::GdN0(_) => None,
    }
}

/// ISO 8608 settings from a roughness and the profile's layout; `n_min`/`n_max` default to the
/// ISO 8608 band, `n_max` clamped to the Nyquist frequency 1/(2·spacing) when not given.
pub fn iso8608(
    roughness: Roughness,
    length_m: f64,
    spacing_m: f64,
    seed: u64,
    waviness: f64,
    n_min: Option<f64>,
    n_max: Option<f64>,
) -> Iso8608 {
    let mut iso = Iso8608::class(RoadClass::A, length_m, spacing_m, seed);
    iso.gd_n0 = match roughness {
        Roughness::Class(c) => c.gd_n0(),
        Roughness::GdN0(g) => g,
    };
    iso.waviness = waviness;
    iso.n_min = n_min.unwrap_or(defaults::N_MIN_CYCLES_M);
    iso.n_max = n_max.unwrap_or(defaults::N_MAX_CYCLES_M.min(0.5 / spacing_m));
    iso
}
