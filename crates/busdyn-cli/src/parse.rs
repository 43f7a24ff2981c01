//! Value parsers for the flags: numbers and named choices. Each error names the flag, quotes
//! the value short (never 300 digits or a megabyte of text) and says what is allowed; named
//! choices list their values in `--help`. Negative numbers reach these parsers (the commands
//! allow them), so `--fs -5` gets busdyn's own check, not "unexpected argument".

use std::ffi::OsStr;
use std::marker::PhantomData;
use std::str::FromStr;

use busdyn_core::BusdynError;
use busdyn_core::error::short_value;
use clap::builder::{PossibleValue, TypedValueParser};
use clap::error::ErrorKind;

fn invalid(
    cmd: &clap::Command,
    arg: Option<&clap::Arg>,
    value: &OsStr,
    allowed: &str,
) -> clap::Error {
    let flag = arg.map_or("value".to_string(), |a| match a.get_long() {
        Some(l) => format!("--{l}"),
        None => a.get_id().to_string(),
    });
    let shown = short_value(&value.to_string_lossy());
    clap::Error::raw(
        ErrorKind::ValueValidation,
        format!("invalid value '{shown}' for '{flag}': {allowed}\n"),
    )
    .with_cmd(cmd)
}

/// A floating-point number; whether it is in range is the core's check.
#[derive(Clone, Copy, Debug, Default)]
pub struct Float;

impl TypedValueParser for Float {
    type Value = f64;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<f64, clap::Error> {
        value
            .to_str()
            .and_then(|s| s.trim().parse::<f64>().ok())
            .ok_or_else(|| invalid(cmd, arg, value, "a number"))
    }
}

/// A whole number in `min..=max` (bounds from busdyn-core).
#[derive(Clone, Copy, Debug)]
pub struct Int<T> {
    min: i128,
    max: i128,
    _t: PhantomData<fn() -> T>,
}

impl<T> Int<T> {
    /// Whole numbers from `min` to `max`.
    pub fn new(min: i128, max: i128) -> Self {
        Self {
            min,
            max,
            _t: PhantomData,
        }
    }
}

impl<T: TryFrom<i128> + Clone + Send + Sync + 'static> TypedValueParser for Int<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        let allowed = format!("a whole number from {} to {}", self.min, self.max);
        value
            .to_str()
            .and_then(|s| s.trim().parse::<i128>().ok())
            .filter(|v| (self.min..=self.max).contains(v))
            .and_then(|v| T::try_from(v).ok())
            .ok_or_else(|| invalid(cmd, arg, value, &allowed))
    }
}

/// One of a core type's names (`SolverKind::NAMES`, …), parsed by the core's `FromStr`.
#[derive(Clone, Copy, Debug)]
pub struct Choice<T> {
    names: &'static [&'static str],
    _t: PhantomData<fn() -> T>,
}

impl<T> Choice<T> {
    /// The values `names`, listed in `--help`.
    pub fn new(names: &'static [&'static str]) -> Self {
        Self {
            names,
            _t: PhantomData,
        }
    }
}

impl<T> TypedValueParser for Choice<T>
where
    T: FromStr<Err = BusdynError> + Clone + Send + Sync + 'static,
{
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        _arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        // The core's own message, so the command line and Python say the same thing.
        let text = value.to_string_lossy();
        text.parse::<T>().map_err(|e| {
            clap::Error::raw(ErrorKind::ValueValidation, format!("{e}\n")).with_cmd(cmd)
        })
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(self.names.iter().map(PossibleValue::new)))
    }
}
