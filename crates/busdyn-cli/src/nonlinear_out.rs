//! Printing what only a nonlinear run has: loss of contact per tyre and at the seat, stop
//! impacts, damper force and travel per axle (core's `NonlinearSummary`).

use busdyn_core::Result;
use busdyn_core::run::NonlinearSummary;

use crate::out::Out;

/// Print the nonlinear section of `busdyn simulate`.
pub fn print_summary(out: &mut Out, nl: &NonlinearSummary) -> Result<()> {
    let e = &nl.events;
    writeln!(out)?;
    writeln!(out, "nonlinear model: {}", nl.features.join(", "))?;
    writeln!(
        out,
        "{:<46} {:>9} {:>9} {:>9}",
        "loss of contact (on the output samples)", "front", "rear", "seat"
    )?;
    writeln!(
        out,
        "{:<46} {:>9.4} {:>9.4} {:>9.4}",
        "  fraction of time airborne / separated",
        e.tyre_airborne_fraction[0],
        e.tyre_airborne_fraction[1],
        e.seat_separated_fraction
    )?;
    writeln!(
        out,
        "{:<46} {:>9} {:>9} {:>9}",
        "  lift-offs / separations", e.tyre_lift_offs[0], e.tyre_lift_offs[1], e.seat_separations
    )?;
    writeln!(
        out,
        "{:<46} {:>9} {:>9} {:>9}",
        "  bump-stop impacts",
        e.bump_stop_impacts[0],
        e.bump_stop_impacts[1],
        e.bump_stop_impacts[2]
    )?;
    writeln!(
        out,
        "{:<46} {:>9} {:>9} {:>9}",
        "  rebound-stop impacts",
        e.rebound_stop_impacts[0],
        e.rebound_stop_impacts[1],
        e.rebound_stop_impacts[2]
    )?;
    writeln!(
        out,
        "{:<46} {:>9.4} {:>9.4} {:>9.4}",
        "  fraction of time on the bump stop",
        e.bump_stop_fraction[0],
        e.bump_stop_fraction[1],
        e.bump_stop_fraction[2]
    )?;
    writeln!(
        out,
        "{:<32} {:>9} {:>9}",
        "damper force and travel per axle", "front", "rear"
    )?;
    let (f, r) = (&nl.front, &nl.rear);
    let rows: [(&str, f64, f64, usize); 5] = [
        (
            "max rebound force, N",
            f.damper_force_max_n,
            r.damper_force_max_n,
            0,
        ),
        (
            "max compression force, N",
            -f.damper_force_min_n,
            -r.damper_force_min_n,
            0,
        ),
        (
            "r.m.s. damper force, N",
            f.damper_force_rms_n,
            r.damper_force_rms_n,
            0,
        ),
        (
            "max extension, mm",
            1e3 * f.travel_extension_max_m,
            1e3 * r.travel_extension_max_m,
            1,
        ),
        (
            "max compression, mm",
            1e3 * f.travel_compression_max_m,
            1e3 * r.travel_compression_max_m,
            1,
        ),
    ];
    for (name, front, rear, d) in rows {
        writeln!(out, "  {name:<30} {front:>9.d$} {rear:>9.d$}")?;
    }
    Ok(())
}
