//! The fuel/CO2 assessment chain, step by step against hand calculations and published figures,
//! then the scenario format (errors name the key and the line) and the whole chain end to end:
//! the worked example of docs/assessment.md (200 coach passes per lane per day, SNPK 4, worn
//! dampers raising DLC from 0.07/0.09 to 0.10/0.16) through `assess`.

use busdyn_core::assess::co2::{CO2_KG_PER_KG_DIESEL, co2_kg, co2_per_kg_fuel};
use busdyn_core::assess::cruise_fuel::{Cruise, l_per_100km};
use busdyn_core::assess::damage::{
    NORMAL_Z95, axle_damage_from_dlc, axle_damage_from_history, gaussian_repeatable_factor,
};
use busdyn_core::assess::dissipation::{
    DissipationInput, ElementPower, dissipation_from_simulation, scaled_to_iri,
};
use busdyn_core::assess::esal::{
    FrontAxle, esal_per_pass, load_equivalency, mesal, passes_in_year,
    repeatable_esal_from_histories, standard_loads_n,
};
use busdyn_core::assess::fuel_sensitivity::{span, zaabar_chatti_heavy_pct_per_iri};
use busdyn_core::assess::rolling_resistance::RollingResistance;
use busdyn_core::assess::roughness::{
    Hdm4Pavement, environmental_increment, iri_trajectory, structural_increment,
};
use busdyn_core::assess::{Assessment, Range, Scenario, assess};
use busdyn_core::metrics::road_load::gaussian_eisenmann_n;
use busdyn_core::model::{NQ, links};
use busdyn_core::params::G;
use busdyn_core::run::Simulation;
use busdyn_core::solver::SolverStats;
use busdyn_core::{BusParams, InitialState, Profile, Response, RunConfig, road, simulate};

use crate::common::Rng;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tolerance {tol})");
}

// ---------------------------------------------------------------------------------------------
// Step 1: damage factors.

#[test]
fn eisenmann_identity_and_gaussian_damage_factors_by_hand() {
    // E[(1 + sZ)^n] from the Gaussian moments E[Z²] = 1, E[Z⁴] = 3, E[Z⁶] = 15: n = 4 is
    // Eisenmann's 1 + 6s² + 3s⁴, n = 2 is 1 + s², n = 6 is 1 + 15s² + 45s⁴ + 15s⁶. The table
    // values (3 decimals) were evaluated by hand for DLC 0.05-0.30, with the fully repeatable
    // 95th percentile (1 + 1.645 s)^4 (2 decimals). (Φ6 at s = 0.15 is 1.36045: 1.360, where a
    // copy of this table in the project's notes printed 1.361.)
    let table = [
        (0.05, 1.015, 1.003, 1.038, 1.37),
        (0.10, 1.060, 1.010, 1.155, 1.84),
        (0.15, 1.137, 1.023, 1.360, 2.42),
        (0.20, 1.245, 1.040, 1.673, 3.12),
        (0.25, 1.387, 1.063, 2.117, 3.97),
        (0.30, 1.564, 1.090, 2.725, 4.98),
    ];
    for (s, p4, p2, p6, p95) in table {
        let s2 = s * s;
        let phi4 = gaussian_eisenmann_n(s, 4).unwrap();
        close(
            phi4,
            1.0 + 6.0 * s2 + 3.0 * s2 * s2,
            1e-14,
            "Eisenmann identity",
        );
        close(
            gaussian_eisenmann_n(s, 2).unwrap(),
            1.0 + s2,
            1e-14,
            "n = 2",
        );
        close(
            gaussian_eisenmann_n(s, 6).unwrap(),
            1.0 + 15.0 * s2 + 45.0 * s2 * s2 + 15.0 * s2 * s2 * s2,
            1e-13,
            "n = 6",
        );
        close(phi4, p4, 5e-4, "table Φ4");
        close(gaussian_eisenmann_n(s, 2).unwrap(), p2, 5e-4, "table Φ2");
        close(gaussian_eisenmann_n(s, 6).unwrap(), p6, 5e-4, "table Φ6");
        // The table rounds z95 to 1.645; busdyn uses the exact quantile (0.03 % lower at s = 0.3).
        close((1.0 + 1.645 * s).powi(4), p95, 5e-3, "table Φ95");
        let rep = gaussian_repeatable_factor(s, 4).unwrap();
        close(rep, (1.0 + 1.645 * s).powi(4), 3e-4 * rep, "exact z95");
        let d = axle_damage_from_dlc(65e3, s).unwrap();
        let f4 = d.for_exponent(4).unwrap();
        assert_eq!((f4.mean, f4.gaussian_mean), (phi4, phi4));
        assert!(d.crest_factor.is_none());
    }
    // z95 is the standard normal's 95 % quantile: Φ(1.6448536) = 0.95 (erf tables).
    close(NORMAL_Z95, 1.644_853_6, 1e-7, "z95");
}

#[test]
fn damage_factors_of_a_gaussian_history_match_the_gaussian_formulas() {
    // 400 000 Gaussian samples of DLC 0.1: the sample mean of (P/P_st)^4 has a standard error
    // of about 4s/sqrt(N) = 6e-4, the 95th percentile of (1 + sZ)^4 one of about 2e-3.
    let (st, s) = (108_547.6, 0.1);
    let mut rng = Rng(7);
    let p: Vec<f64> = (0..400_000).map(|_| st * (1.0 + s * rng.gauss())).collect();
    let d = axle_damage_from_history(&p, st).unwrap();
    close(d.dlc, s, 5e-4, "DLC");
    for f in &d.factors {
        let n = f.exponent;
        let exact_mean = gaussian_eisenmann_n(s, n).unwrap();
        let exact_p95 = gaussian_repeatable_factor(s, n).unwrap();
        close(f.mean, exact_mean, 3e-3 * exact_mean, "sample mean");
        close(
            f.gaussian_mean,
            exact_mean,
            3e-3 * exact_mean,
            "mean from DLC",
        );
        close(f.repeatable, exact_p95, 6e-3 * exact_p95, "sample 95th pct");
    }
    assert!(axle_damage_from_history(&p, -1.0).is_err());
    assert!(axle_damage_from_dlc(65e3, -0.1).is_err());
    assert!(axle_damage_from_dlc(0.0, 0.1).is_err());
    assert!(gaussian_repeatable_factor(f64::NAN, 4).is_err());
}

// ---------------------------------------------------------------------------------------------
// Step 2: ESAL.

/// The worked example's coach: 65 kN front (single tyres), 110 kN rear (dual), 80 kN standard.
const WORKED_STATIC_N: [f64; 2] = [65e3, 110e3];

fn worked_esal(dlc: [f64; 2]) -> (f64, f64, f64) {
    let eq = [0, 1].map(|j| load_equivalency(WORKED_STATIC_N[j], 80e3, 4));
    let mean = [0, 1].map(|j| gaussian_eisenmann_n(dlc[j], 4).unwrap());
    let rep = [0, 1].map(|j| gaussian_repeatable_factor(dlc[j], 4).unwrap());
    (
        esal_per_pass(eq, [1.0, 1.0]),
        esal_per_pass(eq, mean),
        esal_per_pass(eq, rep),
    )
}

#[test]
fn esal_per_pass_of_the_worked_example() {
    // By hand: (65/80)^4 = 0.436, (110/80)^4 = 3.574, static 4.01 per pass. Case A (DLC
    // 0.07/0.09): 4.20 (x1.047), fully repeatable 6.88 (x1.72). Case B, worn dampers
    // (0.10/0.16): 4.59 (x1.145), 9.90 (x2.47).
    close(load_equivalency(65e3, 80e3, 4), 0.436, 5e-4, "front");
    close(load_equivalency(110e3, 80e3, 4), 3.574, 5e-4, "rear");
    let (st, a_mean, a_rep) = worked_esal([0.07, 0.09]);
    let (_, b_mean, b_rep) = worked_esal([0.10, 0.16]);
    close(st, 4.01, 5e-3, "static ESAL");
    close(a_mean, 4.20, 5e-3, "A mean");
    close(a_mean / st, 1.047, 5e-4, "A ratio");
    close(a_rep, 6.88, 5e-3, "A repeatable");
    close(a_rep / st, 1.72, 5e-3, "A repeatable ratio");
    close(b_mean, 4.59, 5e-3, "B mean");
    close(b_mean / st, 1.145, 5e-4, "B ratio");
    close(b_rep, 9.90, 5e-3, "B repeatable");
    close(b_rep / st, 2.47, 5e-3, "B repeatable ratio");
    // 200 passes per lane per day = 73 000 a year: ΔYE4 0.029 (mean) and 0.22 (hot spots).
    let passes = passes_in_year(200.0, 0.0, 1).unwrap();
    assert_eq!(passes, 73_000.0);
    close(mesal(b_mean - a_mean, passes), 0.029, 5e-4, "ΔYE4 mean");
    close(mesal(b_rep - a_rep, passes), 0.22, 5e-3, "ΔYE4 repeatable");
    // Growth compounds from the second year: 3 % → 73 000·1.03² in year 3.
    close(
        passes_in_year(200.0, 3.0, 3).unwrap(),
        73_000.0 * 1.03 * 1.03,
        1e-9,
        "growth",
    );
    assert!(passes_in_year(200.0, 0.0, 0).is_err());
}

#[test]
fn front_axle_treatment_switches_the_front_standard_load() {
    // Austroads: 53 kN on single tyres ≡ 80 kN on duals, so the 65 kN front axle counts
    // (65/53)^4 = 2.262 standard axles instead of 0.436.
    assert_eq!(
        standard_loads_n(FrontAxle::Standard, 80.0, 53.0),
        [80e3, 80e3]
    );
    let std = standard_loads_n(FrontAxle::SingleTyre, 80.0, 53.0);
    assert_eq!(std, [53e3, 80e3]);
    close(
        load_equivalency(65e3, std[0], 4),
        2.262,
        5e-4,
        "single tyre",
    );
    assert!(FrontAxle::SingleTyre.describe(80.0, 53.0).contains("53 kN"));
}

#[test]
fn repeatable_esal_from_histories_by_hand() {
    // 101 locations, no delay (dt 1 s, delay 0): front load 80·(1 + 0.1·k/100) kN, rear 80 kN.
    // numpy's 95th percentile of 101 ordered values is exactly the value at k = 95, so the
    // aggregate ESAL is (1.095)^4 + 1 = 2.43766; with a 53 kN front standard
    // (80·1.095/53)^4 + 1.
    let front: Vec<f64> = (0..=100)
        .map(|k| 80e3 * (1.0 + 0.1 * k as f64 / 100.0))
        .collect();
    let rear = vec![80e3; 101];
    let e = repeatable_esal_from_histories([&front, &rear], [80e3, 80e3], 1.0, 0.0, 4).unwrap();
    close(e, 1.095f64.powi(4) + 1.0, 1e-12, "80 kN standard");
    let e53 = repeatable_esal_from_histories([&front, &rear], [53e3, 80e3], 1.0, 0.0, 4).unwrap();
    close(
        e53,
        (80.0 * 1.095 / 53.0f64).powi(4) + 1.0,
        1e-12,
        "53 kN front",
    );
    // Constant loads: the static ESAL.
    let e0 = repeatable_esal_from_histories([&rear, &rear], [80e3, 80e3], 1.0, 0.0, 4).unwrap();
    close(e0, 2.0, 1e-12, "static");
    assert!(repeatable_esal_from_histories([&front, &rear], [80e3, 80e3], 1.0, 200.0, 4).is_err());
}

// ---------------------------------------------------------------------------------------------
// Step 3: HDM-4 roughness.

#[test]
fn hdm4_structural_term_table_by_hand() {
    // 134·e^(m·AGE)·(1 + SNPK)^-5 per MESAL/year, evaluated by hand (3 decimals).
    let table = [
        (2.0, [0.619, 0.694, 1.005]),
        (3.0, [0.147, 0.165, 0.238]),
        (4.0, [0.048, 0.054, 0.078]),
        (5.0, [0.019, 0.022, 0.031]),
        (6.0, [0.009, 0.010, 0.015]),
    ];
    let settings = [(0.023, 5.0), (0.023, 10.0), (0.06, 10.0)];
    for (snpk, row) in table {
        for ((m, age), expected) in settings.iter().zip(row) {
            let v = structural_increment(1.0, snpk, *m, 1.0, *age);
            close(v, expected, 5e-4, &format!("SNPK {snpk}, m {m}, AGE {age}"));
        }
    }
    // HDM-4 bounds SNPK below at 1.5; Kgm scales m inside the exponential.
    assert_eq!(
        structural_increment(1.0, 1.0, 0.023, 1.0, 5.0),
        structural_increment(1.0, 1.5, 0.023, 1.0, 5.0)
    );
    close(
        structural_increment(1.0, 4.0, 0.023, 2.0, 5.0),
        structural_increment(1.0, 4.0, 0.046, 1.0, 5.0),
        1e-15,
        "Kgm",
    );
    close(
        environmental_increment(2.0, 0.023, 1.0),
        0.046,
        1e-15,
        "m·RI",
    );
}

#[test]
fn iri_after_ten_years_of_the_worked_example() {
    // Worked example: m = 0.023, AGE from 5, 10 years, ΔIRI of case B over case A from the
    // difference of the two trajectories (each with its own full YE4). By hand (annual steps,
    // structural term at the age at the start of the year plus m·RI):
    //   SNPK 3: 0.052 mean, 0.40 hot-spot bound; SNPK 4: 0.017, 0.13; SNPK 5: 0.007, 0.05.
    let (_, a_mean, a_rep) = worked_esal([0.07, 0.09]);
    let (_, b_mean, b_rep) = worked_esal([0.10, 0.16]);
    let ye4 = |e: f64| vec![mesal(e, 73_000.0); 10];
    for (snpk, mean, rep) in [(3.0, 0.052, 0.40), (4.0, 0.017, 0.13), (5.0, 0.007, 0.05)] {
        let p = Hdm4Pavement {
            snpk,
            environment_m: 0.023,
            kgm: 1.0,
            kgp: 1.0,
            initial_age_years: 5.0,
        };
        let d = |ea: f64, eb: f64| {
            iri_trajectory(2.0, &ye4(eb), &p)[9] - iri_trajectory(2.0, &ye4(ea), &p)[9]
        };
        close(d(a_mean, b_mean), mean, 5e-4, &format!("SNPK {snpk} mean"));
        close(d(a_rep, b_rep), rep, 5e-3, &format!("SNPK {snpk} hot spot"));
        // A second method: the continuous form dD/dt = a·e^(m(5+t)) + m·D has
        // D(10) = a·e^(5m)·10·e^(10m); annual steps lag it by about 3 %.
        let a = structural_increment(mesal(b_mean - a_mean, 73_000.0), snpk, 0.023, 1.0, 0.0);
        let continuous = a * (5.0 * 0.023f64).exp() * 10.0 * (10.0 * 0.023f64).exp();
        let discrete = d(a_mean, b_mean);
        assert!(
            discrete < continuous && discrete > 0.95 * continuous,
            "{discrete} vs continuous {continuous}"
        );
    }
    // No load, no environment: IRI stays; environment alone compounds (1 + m)^t.
    let p = Hdm4Pavement {
        snpk: 4.0,
        environment_m: 0.023,
        kgm: 1.0,
        kgp: 1.0,
        initial_age_years: 5.0,
    };
    let t = iri_trajectory(2.0, &[0.0; 3], &p);
    close(t[2], 2.0 * 1.023f64.powi(3), 1e-12, "environment only");
}

// ---------------------------------------------------------------------------------------------
// Step 4: fuel.

fn worked_tyres() -> RollingResistance {
    RollingResistance {
        wheels: 6.0,
        wheel_diameter_m: 1.04,
        cr1: 1.0,
        kcr2: 1.0,
        texture_depth_mm: 0.7,
        deflection_mm: 0.25,
        snow_pct: 0.0,
        wet_pct: 0.0,
    }
}

fn worked_cruise(drag_area_m2: f64) -> Cruise {
    Cruise {
        drag_area_m2,
        air_density_kg_m3: 1.2,
        drivetrain_efficiency: 0.93,
        bsfc_marginal_g_kwh: 200.0,
        engine_offset_kw: 8.0,
        auxiliary_kw: 4.0,
    }
}

#[test]
fn hdm4_rolling_resistance_of_a_15_t_coach_by_hand() {
    // M = 15 t, 80 km/h, Tdsp 0.7 mm, DEF 0.25 mm, Nw 6, Dw 1.04 m, evaluated by hand:
    // IRI 1, 2, 3, 5 → CR2 0.973, 1.013, 1.053, 1.133; FR 1155, 1202, 1250, 1345 N; equivalent
    // f_r 0.0079, 0.0082, 0.0085, 0.0091; dFR/dIRI ≈ 47 N per m/km.
    let rr = worked_tyres();
    let v = 80.0 / 3.6;
    for (iri, cr2, fr, f_r) in [
        (1.0, 0.973, 1155.0, 0.0079),
        (2.0, 1.013, 1202.0, 0.0082),
        (3.0, 1.053, 1250.0, 0.0085),
        (5.0, 1.133, 1345.0, 0.0091),
    ] {
        close(rr.cr2(iri), cr2, 5e-4, "CR2");
        close(rr.force_n(15_000.0, v, iri), fr, 1.0, "FR");
        // (6e-5: FR/(M g) = 0.007848 at IRI 1 was printed as 0.0079.)
        close(
            rr.force_n(15_000.0, v, iri) / (15_000.0 * G),
            f_r,
            6e-5,
            "f_r",
        );
    }
    close(rr.force_per_iri_n(15_000.0, v), 47.5, 0.5, "dFR/dIRI");
    // FCLIM = 1 + 0.003·PCTDS + 0.002·PCTDW: 10 % snow and 20 % wet give 1.07.
    let wet = RollingResistance {
        snow_pct: 10.0,
        wet_pct: 20.0,
        ..rr
    };
    close(wet.fclim(), 1.07, 1e-15, "FCLIM");
}

#[test]
fn cruise_model_reproduces_the_willans_table() {
    // Willans line, BSFC 200 g/kWh, P0 8 kW, aux 4 kW, η 0.93, f_r 0.0065, diesel 0.835 kg/L;
    // fuel (L/100 km) and the effect of +0.001 on f_r (%), evaluated by hand at 60/80/100 km/h.
    let table = [
        (15_000.0, 4.8, [(17.4, 6.1), (20.6, 5.1), (25.6, 4.1)]),
        (18_000.0, 4.8, [(18.7, 6.8), (22.0, 5.8), (27.0, 4.7)]),
        (15_000.0, 3.05, [(15.3, 6.9), (16.9, 6.2), (19.8, 5.3)]),
    ];
    for (m, cda, rows) in table {
        let c = worked_cruise(cda);
        for (kmh, (fc, pct)) in [60.0, 80.0, 100.0].into_iter().zip(rows) {
            let v = kmh / 3.6;
            let f = |fr: f64| c.fuel_g_per_km(m * G * fr + c.drag_n(v), v);
            let base = f(0.0065);
            close(
                l_per_100km(base, 0.835),
                fc,
                0.05,
                &format!("{m} kg {cda} m² {kmh} km/h"),
            );
            close(100.0 * (f(0.0075) / base - 1.0), pct, 0.06, "+0.001 f_r");
            // The marginal form gives the same difference.
            close(
                c.marginal_fuel_g_per_km(m * G * 0.001 * v, v),
                f(0.0075) - base,
                1e-9,
                "marginal",
            );
        }
    }
}

#[test]
fn mechanistic_route_gives_about_one_and_a_half_percent_per_iri_at_80_kmh() {
    // HDM-4 FR (dFR/dIRI ≈ 47 N) through the cruise model at 80 km/h, 15 t, C_d·A 4.8 m²,
    // IRI 2: +1.4 to +1.6 % fuel per m/km (inside Zaabar & Chatti's 1-2 % for heavy trucks).
    let (rr, c, v, m) = (worked_tyres(), worked_cruise(4.8), 80.0 / 3.6, 15_000.0);
    let base = c.fuel_g_per_km(rr.force_n(m, v, 2.0) + c.drag_n(v), v);
    let pct = 100.0 * c.marginal_fuel_g_per_km(rr.force_per_iri_n(m, v) * v, v) / base;
    assert!((1.4..=1.6).contains(&pct), "{pct} % per m/km");
}

#[test]
fn zaabar_chatti_speed_bands() {
    // Heavy trucks: +2 % per m/km at 56 km/h, +1 % at 96 km/h; read as 2.0 up to 60 km/h, 1.5
    // at 70-80 km/h, 1.0 from 90 km/h, linear in between.
    for (kmh, pct) in [
        (40.0, 2.0),
        (56.0, 2.0),
        (60.0, 2.0),
        (65.0, 1.75),
        (70.0, 1.5),
        (80.0, 1.5),
        (85.0, 1.25),
        (90.0, 1.0),
        (96.0, 1.0),
        (113.0, 1.0),
    ] {
        close(
            zaabar_chatti_heavy_pct_per_iri(kmh),
            pct,
            1e-12,
            &format!("{kmh} km/h"),
        );
    }
    // Bounds span the routes and the ±50 % band.
    let s = span(1.5, 50.0, &[1.63, 0.73, 0.087]);
    assert_eq!((s.central, s.lower, s.upper), (1.5, 0.087, 2.25));
    let s = span(1.5, 50.0, &[3.0]);
    assert_eq!((s.lower, s.upper), (0.75, 3.0));
}

#[test]
fn default_coach_fuel_is_near_the_emep_eea_coach_factor() {
    // EMEP/EEA Guidebook 2013, coaches ≤ 18 t, Euro VI, 50 % load, flat road:
    // 2904.67·1.0037^V·V^-0.681948 = 196.6 g/km at 80 km/h — an independent, measured-fleet
    // figure for the cruise model with busdyn's default coach (IK-301 mass 17.6 t, C_d·A 4.8 m²)
    // at IRI 2.3 m/km. Agreement within 5 % is a plausibility check of the defaults.
    let emep = 2904.67 * 1.0037f64.powf(80.0) * 80f64.powf(-0.681948);
    close(emep, 196.6, 0.1, "EMEP/EEA coach factor");
    let a = example_assessment();
    let g_km = a.bus_fuel_l_per_100km / 100.0 * 835.0;
    assert!((g_km / emep - 1.0).abs() < 0.05, "{g_km} g/km vs {emep}");
}

// ---------------------------------------------------------------------------------------------
// Step 4 (c): dissipation.

fn hand_simulation(duration_s: f64, dt_s: f64, body_amplitude: f64, road_rate: f64) -> Simulation {
    let p = BusParams::ik301();
    let model = busdyn_core::model::Model::new(&p).unwrap();
    let n = (duration_s / dt_s).round() as usize + 1;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt_s).collect();
    let mut r = Response {
        t_s: t.clone(),
        road_m: [vec![0.0; n], vec![0.0; n]],
        road_rate_m_s: [vec![road_rate; n], vec![0.0; n]],
        ..Response::default()
    };
    for j in 0..NQ {
        r.displacement[j] = vec![0.0; n];
        r.velocity[j] = vec![0.0; n];
        r.acceleration[j] = vec![0.0; n];
    }
    // Body heave at 2 Hz: ż = A·sin(2π·2t).
    r.velocity[2] = t
        .iter()
        .map(|t| body_amplitude * (2.0 * std::f64::consts::PI * 2.0 * t).sin())
        .collect();
    Simulation {
        model,
        run: RunConfig {
            duration_s,
            dt_s,
            ..RunConfig::default()
        },
        response: r,
        solver_stats: SolverStats::default(),
        nonlinear: None,
    }
}

#[test]
fn dissipated_power_by_hand() {
    // Body heave velocity A·sin(ωt) over whole periods: the front and rear suspensions and the
    // seat suspension each see |δ̇| = |ż|, so each dissipates b·A²/2 (the trapezoidal rule is
    // exact for sin² over whole periods). A constant road rate c under the still front axle
    // gives the front tyre b_ft·c². Cushion and rear tyre: nothing.
    let (a, c) = (0.05, 0.2);
    let sim = hand_simulation(3.0, 1e-3, a, c);
    let d = trapezoid_dissipation(&sim).unwrap();
    let p = BusParams::ik301();
    let power = |name: &str| {
        d.elements
            .iter()
            .find(|e| e.element == name)
            .unwrap()
            .power_w
    };
    close(
        power("front_suspension"),
        p.b_fa * a * a / 2.0,
        1e-9,
        "front suspension",
    );
    close(
        power("rear_suspension"),
        p.b_ra * a * a / 2.0,
        1e-9,
        "rear suspension",
    );
    close(
        power("seat_suspension"),
        p.b_s * a * a / 2.0,
        1e-9,
        "seat suspension",
    );
    close(power("front_tyre"), p.b_ft * c * c, 1e-9, "front tyre");
    assert_eq!((power("cushion"), power("rear_tyre")), (0.0, 0.0));
    close(d.speed_m_s, 80.0 / 3.6, 1e-12, "speed");
    let total = (p.b_fa + p.b_ra + p.b_s) * a * a / 2.0 + p.b_ft * c * c;
    close(d.total_w(), total, 1e-9, "total");
    close(
        d.energy_j_per_km(),
        total / (80.0 / 3.6) * 1e3,
        1e-6,
        "energy per km",
    );
    close(scaled_to_iri(100.0, 2.0, 3.0), 225.0, 1e-12, "IRI² scaling");
}

/// Mechanical energy ½q̇ᵀMq̇ + ½Σc(e·q − ζ)² at sample k.
fn stored_energy(sim: &Simulation, k: usize) -> f64 {
    let r = &sim.response;
    let m = sim.model.mass.diagonal();
    let kinetic: f64 = (0..NQ).map(|j| 0.5 * m[j] * r.velocity[j][k].powi(2)).sum();
    let potential: f64 = links(&sim.model.params)
        .iter()
        .map(|l| {
            let mut d: f64 = (0..NQ).map(|j| l.e[j] * r.displacement[j][k]).sum();
            if let Some(g) = l.ground {
                d -= r.road_m[g][k];
            }
            0.5 * l.stiffness * d * d
        })
        .sum();
    kinetic + potential
}

#[test]
fn dissipated_energy_closes_the_energy_balance_of_a_run() {
    // Work done by the road on the tyres = change of stored energy + dissipated energy. The
    // road rate is constant on each output interval (the input is linear between samples), so
    // the road's work on interval k is ζ̇_k·∫F_tyre dt, F_tyre = c_t(ζ − z_a) + b_t(ζ̇_k − ż_a),
    // integrated by the trapezoidal rule; at 10 kHz the quadrature error is ~1e-6 of the work.
    let run = RunConfig {
        duration_s: 4.0,
        dt_s: 1e-4,
        initial: InitialState::Equilibrium,
        ..RunConfig::default()
    };
    let sim = simulate(&BusParams::ik301().into(), road::default_road(), &run).unwrap();
    let r = &sim.response;
    let p = &sim.model.params;
    let axle = [4, 5];
    let (ct, bt) = ([p.c_ft, p.c_rt], [p.b_ft, p.b_rt]);
    let n = r.len();
    let mut work = 0.0;
    for k in 0..n - 1 {
        for i in 0..2 {
            let rate = r.road_rate_m_s[i][k];
            let force = |s: usize| {
                ct[i] * (r.road_m[i][s] - r.displacement[axle[i]][s])
                    + bt[i] * (rate - r.velocity[axle[i]][s])
            };
            work += rate * 0.5 * run.dt_s * (force(k) + force(k + 1));
        }
    }
    let dissipated = trapezoid_dissipation(&sim).unwrap().total_w() * run.duration_s;
    let stored = stored_energy(&sim, n - 1) - stored_energy(&sim, 0);
    eprintln!(
        "road work {work:.6} J, stored {stored:.6} J, dissipated {dissipated:.6} J, imbalance {:.2e}",
        (work - stored - dissipated) / work
    );
    assert!(
        dissipated > 0.5 * work,
        "the run must dissipate most of the work"
    );
    close(work, stored + dissipated, 1e-5 * work, "energy balance");
}

#[test]
fn dissipation_grows_with_the_square_of_the_road_height() {
    // The model is linear and IRI proportional to the profile height: doubling the road
    // quadruples the dissipated power (the IRI² scaling of route c, exact for one road shape).
    let base = road::default_road();
    let double = Profile::new(
        base.distance_m.clone(),
        base.elevation_m.iter().map(|z| 2.0 * z).collect(),
        "default road x2",
    )
    .unwrap();
    let run = RunConfig {
        initial: InitialState::Equilibrium,
        ..RunConfig::default()
    };
    let p = BusParams::ik301();
    let d1 = trapezoid_dissipation(&simulate(&p.into(), base, &run).unwrap()).unwrap();
    let d2 = trapezoid_dissipation(&simulate(&p.into(), &double, &run).unwrap()).unwrap();
    close(d2.total_w(), 4.0 * d1.total_w(), 1e-9 * d2.total_w(), "x4");
}

// ---------------------------------------------------------------------------------------------
// Step 5: CO2.

#[test]
fn co2_of_diesel_by_two_routes_and_the_worked_example() {
    // EMEP/EEA Tier 3: 44.011/(12.011 + 1.008·1.86) = 3.1695 kg CO2/kg → 2.647 kg/L at 0.835.
    let emep = co2_per_kg_fuel(1.86, 0.0);
    close(emep, 3.1695, 5e-5, "EMEP/EEA");
    close(CO2_KG_PER_KG_DIESEL, emep, 5e-3, "rounded default");
    close(co2_kg(1.0, 0.835, 3.17), 2.647, 5e-4, "per litre");
    // IPCC 2006: 74 100 kg CO2/TJ at NCV 43.0 MJ/kg = 3.186 kg/kg, within 1 % of EMEP/EEA.
    let ipcc = 74_100.0e-6 * 43.0;
    close(ipcc, 3.186, 5e-4, "IPCC");
    assert!((ipcc / emep - 1.0).abs() < 0.01);
    // Worked example: 73 000 coaches × 0.25 L = 18 250 L per km per year; +1.5 % per m/km at
    // ΔIRI 0.017 m/km → +4.65 L and 12.3 kg CO2 a year.
    let fleet = 73_000.0 * 0.25;
    close(co2_kg(fleet, 0.835, 3.17) / 1e3, 48.3, 0.05, "fleet CO2 t");
    let extra = fleet * 0.015 * 0.017;
    close(extra, 4.65, 5e-3, "extra fuel");
    close(co2_kg(extra, 0.835, 3.17), 12.3, 0.05, "extra CO2");
}

// ---------------------------------------------------------------------------------------------
// The scenario.

fn example_assessment() -> Assessment {
    assess(&Scenario::example()).unwrap()
}

/// A scenario with given loads (no simulation): the worked example's cases A and B.
const WORKED: &str = r#"
years = 10
[traffic]
bus_passes_per_lane_per_day = 200.0
[pavement]
initial_iri_m_km = 2.0
snpk = 4.0
age_years = 5.0
[fuel]
bus_fuel_l_per_100km = 25.0
bus_pct_per_iri = 1.5
[[cases]]
name = "A good"
loads = { dlc_front = 0.07, dlc_rear = 0.09, static_front_kn = 65.0, static_rear_kn = 110.0 }
[[cases]]
name = "B worn dampers"
loads = { dlc_front = 0.10, dlc_rear = 0.16, static_front_kn = 65.0, static_rear_kn = 110.0 }
"#;

fn worked(edit: &[(&str, &str)]) -> Result<Scenario, busdyn_core::BusdynError> {
    let mut text = WORKED.to_string();
    for (from, to) in edit {
        assert!(text.contains(from), "{from} not in the scenario");
        text = text.replacen(from, to, 1);
    }
    Scenario::from_toml_str(&text, "worked.toml")
}

fn err(edit: &[(&str, &str)]) -> String {
    let e = match worked(edit) {
        Ok(s) => assess(&s).expect_err("an invalid scenario"),
        Err(e) => e,
    };
    e.to_string()
}

fn line_of(needle: &str, edit: &[(&str, &str)]) -> usize {
    let mut text = WORKED.to_string();
    for (from, to) in edit {
        text = text.replacen(from, to, 1);
    }
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle")
        + 1
}

#[test]
fn worked_example_end_to_end() {
    // The chain through `assess` reproduces the hand figures: ESAL per pass 4.20/6.88 and
    // 4.59/9.90; ΔIRI after 10 years 0.017 m/km (random) to 0.13 (repeatable); the fleet's
    // 18 250 L/yr at +1.5 % per m/km gives +4.65 L/yr at the ΔIRI of year 10.
    let a = assess(&worked(&[]).unwrap()).unwrap();
    let (ca, cb) = (&a.cases[0], &a.cases[1]);
    eprintln!(
        "ESAL per pass: static {:.4}, A {:.4}/{:.4}, B {:.4}/{:.4}; ΔYE4 {:.5}/{:.5}; ΔIRI(10) {:.5}/{:.5}; year-10 fuel {:.3} L",
        ca.esal_per_pass.static_loads,
        ca.esal_per_pass.random,
        ca.esal_per_pass.repeatable,
        cb.esal_per_pass.random,
        cb.esal_per_pass.repeatable,
        a.differences[0].years[0].figures.esal_mesal.central,
        a.differences[0].years[0].figures.esal_mesal.upper,
        a.differences[0].years[9].figures.delta_iri_m_km.central,
        a.differences[0].years[9].figures.delta_iri_m_km.upper,
        a.differences[0].years[9].figures.delta_fuel_l.central,
    );
    close(ca.esal_per_pass.random, 4.20, 5e-3, "A");
    close(ca.esal_per_pass.repeatable, 6.88, 5e-3, "A rep");
    close(cb.esal_per_pass.random, 4.59, 5e-3, "B");
    close(cb.esal_per_pass.repeatable, 9.90, 5e-3, "B rep");
    close(ca.esal_per_pass.static_loads, 4.01, 5e-3, "static");
    assert!(!ca.simulated && ca.self_effect.is_none() && ca.spatial_factors.is_none());
    let d = &a.differences[0];
    assert_eq!(
        (d.candidate.as_str(), d.reference.as_str()),
        ("B worn dampers", "A good")
    );
    let y10 = &d.years[9].figures;
    close(y10.delta_iri_m_km.central, 0.017, 5e-4, "ΔIRI random");
    close(y10.delta_iri_m_km.lower, 0.017, 5e-4, "ΔIRI lower");
    close(y10.delta_iri_m_km.upper, 0.13, 5e-3, "ΔIRI repeatable");
    close(
        d.total.delta_iri_m_km.central,
        y10.delta_iri_m_km.central,
        0.0,
        "total = end",
    );
    close(y10.esal_mesal.central, 0.029, 5e-4, "ΔYE4");
    // Fuel: 18 250 L/yr; year 10 uses the mean ΔIRI of the year, (ΔIRI_9 + ΔIRI_10)/2.
    close(a.bus_fuel_l_per_100km, 25.0, 1e-12, "given fuel");
    close(a.fuel_routes.bus.central, 1.5, 0.0, "given sensitivity");
    let fleet = 18_250.0;
    let rate10 = fleet * 0.015 * y10.delta_iri_m_km.central;
    close(rate10, 4.65, 0.05, "rate at year 10");
    let mid = 0.5 * (d.years[8].figures.delta_iri_m_km.central + y10.delta_iri_m_km.central);
    close(
        y10.delta_fuel_l.central,
        fleet * 0.015 * mid,
        1e-9,
        "year-10 fuel",
    );
    close(y10.delta_fuel_pct.central, 1.5 * mid, 1e-12, "year-10 %");
    close(
        y10.delta_co2_kg.central,
        y10.delta_fuel_l.central * 0.835 * 3.17,
        1e-9,
        "CO2",
    );
    close(
        y10.delta_co2_t.central,
        y10.delta_co2_kg.central / 1e3,
        1e-15,
        "t",
    );
    // The upper bound: repeatable loads with the highest sensitivity (1.5 % + 50 % = 2.25 %).
    let mid_up = 0.5 * (d.years[8].figures.delta_iri_m_km.upper + y10.delta_iri_m_km.upper);
    close(
        y10.delta_fuel_l.upper,
        fleet * 0.0225 * mid_up,
        1e-9,
        "upper fuel",
    );
    // The lower bound: random loads with the MIRAVEC elasticity 0.002 at IRI 2 (0.1 %).
    close(a.fuel_routes.bus.lower, 0.1, 1e-12, "MIRAVEC");
    close(
        y10.delta_fuel_l.lower,
        fleet * 0.001 * mid,
        1e-9,
        "lower fuel",
    );
    // Totals are the sums of the years.
    let sum: f64 = d.years.iter().map(|y| y.figures.delta_fuel_l.central).sum();
    close(d.total.delta_fuel_l.central, sum, 1e-9, "total fuel");
    // Other SNPKs of the table: 0.052 (3) and 0.007 (5).
    for (snpk, mean) in [("3.0", 0.052), ("5.0", 0.007)] {
        let s = worked(&[("snpk = 4.0", &format!("snpk = {snpk}"))]).unwrap();
        let a = assess(&s).unwrap();
        close(
            a.differences[0].years[9].figures.delta_iri_m_km.central,
            mean,
            5e-4,
            snpk,
        );
    }
}

fn assert_range(r: &Range, what: &str) {
    assert!(
        r.lower <= r.central && r.central <= r.upper && r.lower.is_finite() && r.upper.is_finite(),
        "{what}: {r:?}"
    );
}

#[test]
fn example_parses_and_evaluates_both_cases() {
    let s = Scenario::example();
    assert_eq!(s.validate().unwrap(), Vec::<String>::new());
    let a = example_assessment();
    assert_eq!(a.cases.len(), 2);
    assert_eq!(a.differences.len(), 1);
    assert_eq!(a.reference, "nominal");
    assert!(a.warnings.is_empty(), "{:?}", a.warnings);
    assert!(a.road.contains("default road"));
    let (nominal, worn) = (&a.cases[0], &a.cases[1]);
    assert!(nominal.simulated && worn.simulated);
    // IK-301 static loads (64 104.5 N, 108 547.6 N): static ESAL (64.1045/80)^4 + (108.5476/80)^4.
    close(
        nominal.esal_per_pass.static_loads,
        (64.1045f64 / 80.0).powi(4) + (108.5476f64 / 80.0).powi(4),
        1e-5,
        "static ESAL",
    );
    close(a.bus_mass_kg, (64_104.5 + 108_547.6) / G, 0.01, "mass");
    for c in &a.cases {
        // Simulated loads near Gaussian: the sample Φ_4 within 1 % of Eisenmann's from the DLC.
        for ax in &c.axles {
            let f = ax.for_exponent(4).unwrap();
            close(f.mean, f.gaussian_mean, 0.01 * f.mean, "near-Gaussian load");
            assert!(ax.dlc > 0.03 && ax.dlc < 0.12, "DLC {}", ax.dlc);
        }
        // Equal standard axles: the repeatable ESAL ratio is the aggregate spatial factor.
        let sf = c.spatial_factors.as_ref().unwrap();
        for (rd, s) in c.relative_damage.iter().zip(sf) {
            close(rd.repeatable, *s, 1e-12, "spatial factor");
        }
        // Self-effect at the initial IRI by hand: BSFC·P/η per distance, in L/100 km.
        let se = c.self_effect.as_ref().unwrap();
        let l100 = 200.0 * se.at_initial_iri_w / 1e3 / 0.93 / 80.0 / 835.0 * 100.0;
        close(se.fuel_l_per_100km, l100, 1e-12, "self-effect L/100 km");
        close(
            se.fuel_share_pct,
            100.0 * l100 / a.bus_fuel_l_per_100km,
            1e-9,
            "share",
        );
        for y in &c.years {
            for (r, w) in [
                (&y.figures.esal_mesal, "esal"),
                (&y.figures.iri_m_km, "iri"),
                (&y.figures.delta_fuel_l, "fuel"),
                (&y.figures.delta_co2_kg, "co2"),
            ] {
                assert_range(r, w);
            }
        }
    }
    // The difference is candidate minus reference for every central figure.
    let d = &a.differences[0];
    for (k, y) in d.years.iter().enumerate() {
        let (w, n) = (&worn.years[k].figures, &nominal.years[k].figures);
        close(
            y.figures.iri_m_km.central,
            w.iri_m_km.central - n.iri_m_km.central,
            1e-12,
            "ΔIRI",
        );
        close(
            y.figures.delta_fuel_l.central,
            w.delta_fuel_l.central - n.delta_fuel_l.central,
            1e-9,
            "Δfuel",
        );
        close(
            y.figures.self_effect_fuel_l.unwrap(),
            w.self_effect_fuel_l.unwrap() - n.self_effect_fuel_l.unwrap(),
            1e-9,
            "self-effect",
        );
        assert_range(&y.figures.delta_fuel_l, "difference fuel");
    }
    // Table: (10 years + total) rows for 2 cases and 1 difference, every column that long.
    let table = a.table();
    for (name, col) in &table {
        let len = match col {
            busdyn_core::sweep::ColumnData::Number(v) => v.len(),
            busdyn_core::sweep::ColumnData::Text(v) => v.len(),
        };
        assert_eq!(len, 33, "{name}");
    }
    assert!(table.iter().any(|(n, _)| n == "delta_co2_t_upper"));
    let json = serde_json::to_string(&a).unwrap();
    assert!(json.contains("\"self_effect_fuel_l\""));
}

#[test]
fn example_states_every_default_and_its_source() {
    // Every key the example writes that has a default holds the default (so the example
    // documents the defaults), and every default names its source.
    let s = Scenario::example();
    for setting in s.settings() {
        if setting.key == "reference" || setting.source.starts_with("scenario (required)") {
            continue;
        }
        assert_ne!(
            setting.source, "scenario",
            "{setting:?} differs from its default"
        );
    }
    let defaults = Scenario::defaults();
    assert!(defaults.len() > 30);
    for d in &defaults {
        assert!(!d.source.is_empty(), "{} has no source", d.key);
    }
    // And the example names each default's value in its text.
    for d in defaults.iter().filter(|d| !d.value.starts_with('(')) {
        let leaf = d.key.rsplit('.').next().unwrap();
        if leaf == "profile" {
            continue;
        }
        let written = busdyn_core::assess::EXAMPLE_TOML
            .lines()
            .any(|l| l.trim_start_matches("# ").starts_with(leaf));
        assert!(written, "the example does not show {}", d.key);
    }
}

#[test]
fn scenario_errors_name_the_key_and_the_line() {
    // (edit, key the message must name, text of the line it must point at)
    type Edit = &'static [(&'static str, &'static str)];
    let cases: [(Edit, &str, &str); 15] = [
        (&[("years = 10", "years = 0")], "years", "years = 0"),
        // A value of the wrong type names its key, not only "invalid type".
        (
            &[("[fuel]", "[fuel]\ndensity_kg_l = \"x\"")],
            "fuel.density_kg_l",
            "density_kg_l",
        ),
        (
            &[(
                "bus_passes_per_lane_per_day = 200.0",
                "bus_passes_per_lane_per_day = -5.0",
            )],
            "traffic.bus_passes_per_lane_per_day",
            "bus_passes_per_lane_per_day",
        ),
        (&[("snpk = 4.0", "snpk = -1.0")], "pavement.snpk", "snpk"),
        (
            &[("initial_iri_m_km = 2.0", "initial_iri_m_km = 0.0")],
            "pavement.initial_iri_m_km",
            "initial_iri_m_km",
        ),
        (
            &[("[fuel]", "[fuel]\ndensity_kg_l = 0.0")],
            "fuel.density_kg_l",
            "density_kg_l",
        ),
        (
            &[("[fuel]", "[vehicle]\ndrivetrain_efficiency = 1.5\n[fuel]")],
            "vehicle.drivetrain_efficiency",
            "drivetrain_efficiency",
        ),
        (
            &[("[fuel]", "[fuel]\nband_pct = 150.0")],
            "fuel.band_pct",
            "band_pct",
        ),
        (
            &[("dlc_front = 0.07", "dlc_front = 1.5")],
            "cases[0].loads.dlc_front",
            "dlc_front = 1.5",
        ),
        (
            &[(
                "name = \"A good\"",
                "name = \"A good\"\nscale = { damping = -1.0 }",
            )],
            "cases[0].scale.damping",
            "damping = -1.0",
        ),
        (
            &[(
                "name = \"A good\"",
                "name = \"A good\"\nscale = { dampng = 0.5 }",
            )],
            "cases[0].scale.dampng",
            "dampng",
        ),
        (
            &[("name = \"B worn dampers\"", "name = \"A good\"")],
            "cases[1].name",
            "name = \"A good\"\nloads = { dlc_front = 0.10",
        ),
        (
            &[("years = 10", "years = 10\nreference = \"C\"")],
            "reference",
            "reference",
        ),
        (
            &[("[fuel]", "[damage]\nexponent = 3\n[fuel]")],
            "damage.exponent",
            "exponent = 3",
        ),
        (
            &[("[fuel]", "[road]\nseed = 3\n[fuel]")],
            "road.seed",
            "seed = 3",
        ),
    ];
    for (edit, key, line_text) in cases {
        let msg = err(edit);
        let first_line = line_text.lines().next().unwrap();
        let line = line_of(first_line, edit);
        let line = if key == "cases[1].name" {
            // The duplicate is the second `name = "A good"`.
            let mut text = WORKED.to_string();
            for (f, t) in edit {
                text = text.replacen(f, t, 1);
            }
            text.lines()
                .enumerate()
                .filter(|(_, l)| l.contains("name = \"A good\""))
                .nth(1)
                .unwrap()
                .0
                + 1
        } else {
            line
        };
        assert!(msg.contains(key), "{msg} should name {key}");
        assert!(
            msg.contains(&format!("worked.toml:{line}:")),
            "{msg} should point at line {line}"
        );
    }
}

#[test]
fn unknown_and_missing_keys_are_errors_at_their_line() {
    for (edit, needle, line_text) in [
        (("years = 10", "years = 10\ncolour = 1"), "colour", "colour"),
        (("snpk = 4.0", "snpk = 4.0\nsnpq = 4.0"), "snpq", "snpq"),
        (
            ("name = \"A good\"", "name = \"A good\"\ndampers = \"worn\""),
            "dampers",
            "dampers",
        ),
    ] {
        let msg = err(&[edit]);
        let line = line_of(line_text, &[edit]);
        assert!(
            msg.contains(needle) && msg.contains("unknown field"),
            "{msg}"
        );
        assert!(
            msg.contains(&format!("worked.toml:{line}:")),
            "{msg} at {line}"
        );
    }
    let msg = err(&[("snpk = 4.0\n", "")]);
    assert!(msg.contains("snpk") && msg.contains("missing"), "{msg}");
    let msg = err(&[("years = 10", "years = 2.5")]);
    assert!(msg.contains("worked.toml:2:"), "{msg}");
    let msg = err(&[("years = 10", "years = -1")]);
    assert!(msg.contains("worked.toml:2:"), "{msg}");
    // No cases at all.
    let text = "cases = []\n".to_string() + WORKED.split("[[cases]]").next().unwrap();
    let msg = assess(&Scenario::from_toml_str(&text, "worked.toml").unwrap())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("cases"), "{msg}");
}

#[test]
fn models_outside_their_sources_range_warn_at_their_line() {
    for (edit, key, needle) in [
        (
            ("[fuel]", "[road]\nspeed_kmh = 40.0\n[fuel]"),
            "road.speed_kmh",
            "speed_kmh",
        ),
        (("snpk = 4.0", "snpk = 1.0"), "pavement.snpk", "snpk"),
        (
            ("age_years = 5.0", "age_years = 5.0\nenvironment_m = 0.2"),
            "pavement.environment_m",
            "environment_m",
        ),
        (
            ("[fuel]", "[damage]\nexponent = 6\n[fuel]"),
            "damage.exponent",
            "exponent",
        ),
        (
            ("dlc_rear = 0.16", "dlc_rear = 0.35"),
            "cases[1].loads.dlc_rear",
            "dlc_rear = 0.35",
        ),
        (
            ("[fuel]", "[fuel]\ndensity_kg_l = 0.9"),
            "fuel.density_kg_l",
            "density_kg_l",
        ),
    ] {
        let s = worked(&[edit]).unwrap();
        let w = assess(&s).unwrap().warnings;
        let line = line_of(needle, &[edit]);
        assert!(
            w.iter()
                .any(|m| m.contains(key) && m.starts_with(&format!("worked.toml:{line}:"))),
            "{key} at {line}: {w:?}"
        );
    }
    // A coach lighter than HDM-4's heavy vehicles.
    let s = worked(&[("[fuel]", "[vehicle]\nmass_kg = 2000.0\n[fuel]")]).unwrap();
    let w = assess(&s).unwrap().warnings;
    assert!(w.iter().any(|m| m.contains("2500 kg")), "{w:?}");
    // The plain worked example warns of nothing.
    assert!(assess(&worked(&[]).unwrap()).unwrap().warnings.is_empty());
}

#[test]
fn no_traffic_gives_no_change_and_no_nan() {
    let s = worked(&[(
        "bus_passes_per_lane_per_day = 200.0",
        "bus_passes_per_lane_per_day = 0.0",
    )])
    .unwrap();
    let a = assess(&s).unwrap();
    let t = &a.differences[0].total;
    assert_eq!(
        (
            t.esal_mesal.upper,
            t.delta_iri_m_km.upper,
            t.delta_fuel_l.upper,
            t.delta_fuel_pct.upper
        ),
        (0.0, 0.0, 0.0, 0.0)
    );
    // Environment alone still roughens the section: 2.0·1.023^10 after 10 years.
    close(
        a.cases[0].total.iri_m_km.central,
        2.0 * 1.023f64.powi(10),
        1e-12,
        "IRI",
    );
}

#[test]
fn json_scenarios_and_relative_files() {
    // A JSON scenario (what the Python layer passes for a dict) is the same scenario.
    let toml_s = worked(&[]).unwrap();
    let json = serde_json::to_string(&toml_s).unwrap();
    let from_json = Scenario::from_json_str(&json, "dict").unwrap();
    assert_eq!(from_json.cases, toml_s.cases);
    assert_eq!(from_json.pavement, toml_s.pavement);
    let bad = json.replace("\"snpk\":4.0", "\"snpk\":-4.0");
    let msg = assess(&Scenario::from_json_str(&bad, "dict").unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("pavement.snpk") && msg.contains("dict"),
        "{msg}"
    );
    // A parameter file next to the scenario, named relative to it.
    let dir = std::env::temp_dir().join(format!("busdyn-assess-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("soft.toml"),
        "preset = \"ik301\"\nc_fa = 175000.0\n",
    )
    .unwrap();
    let text = WORKED.replace(
        "name = \"A good\"",
        "name = \"A good\"\nparams_file = \"soft.toml\"",
    );
    let path = dir.join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    let s = Scenario::from_path(&path).unwrap();
    assert_eq!(s.case_params(0).unwrap().c_fa, 175_000.0);
    std::fs::write(dir.join("soft.toml"), "c_fa = 1\n").unwrap();
    assert!(Scenario::from_path(&path).unwrap().case_params(0).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scenarios_without_a_file_report_invalid_values_by_key() {
    // A scenario deserialised with no file behind it (what the Python layer builds from a dict)
    // has no lines: its errors are invalid values named by their key, not file errors.
    let json = serde_json::to_string(&worked(&[]).unwrap()).unwrap();
    let no_file = |from: &str, to: &str| -> busdyn_core::BusdynError {
        assert!(json.contains(from), "{from} not in {json}");
        let s: Scenario = serde_json::from_str(&json.replacen(from, to, 1)).unwrap();
        assess(&s).expect_err("an invalid scenario")
    };
    match no_file(
        "\"bus_passes_per_lane_per_day\":200.0",
        "\"bus_passes_per_lane_per_day\":-5.0",
    ) {
        busdyn_core::BusdynError::InvalidValue {
            name,
            value,
            allowed,
        } => {
            assert_eq!(name, "traffic.bus_passes_per_lane_per_day");
            assert_eq!(value, "-5");
            assert!(allowed.contains('0'), "{allowed}");
        }
        other => panic!("expected an invalid value, got {other:?}"),
    }
    match no_file("\"years\":10", "\"years\":0") {
        busdyn_core::BusdynError::InvalidValue { name, value, .. } => {
            assert_eq!((name.as_str(), value.as_str()), ("years", "0"));
        }
        other => panic!("expected an invalid value, got {other:?}"),
    }
    // A case's parameter error keeps its kind and gains the case.
    let e = no_file("\"set\":{}", "\"set\":{\"m\":-1.0}");
    let msg = e.to_string();
    assert!(
        matches!(e, busdyn_core::BusdynError::InvalidValue { .. })
            && msg.contains("cases[0]")
            && msg.contains("A good")
            && msg.contains("m"),
        "{msg}"
    );
    // The same scenario from a file still names the file and the line.
    let from_file = err(&[(
        "bus_passes_per_lane_per_day = 200.0",
        "bus_passes_per_lane_per_day = -5.0",
    )]);
    assert!(
        from_file.starts_with(&format!(
            "worked.toml:{}:",
            line_of("bus_passes_per_lane_per_day", &[])
        )),
        "{from_file}"
    );
}

#[test]
fn case_overrides_scale_groups_and_set_parameters() {
    let s = worked(&[(
        "name = \"A good\"",
        "name = \"A good\"\nscale = { damping = 0.5, c_fa = 2.0 }\nset = { b_ft = 0.0 }",
    )])
    .unwrap();
    let p = s.case_params(0).unwrap();
    let base = BusParams::ik301();
    assert_eq!(
        (p.b_fa, p.b_ra, p.c_fa, p.b_ft),
        (base.b_fa * 0.5, base.b_ra * 0.5, base.c_fa * 2.0, 0.0)
    );
    // A group and its member, or scale and set on one parameter, are refused.
    assert!(
        err(&[(
            "name = \"A good\"",
            "name = \"A good\"\nscale = { damping = 0.5, b_fa = 2.0 }"
        )])
        .contains("cases[0].scale")
    );
    assert!(
        err(&[(
            "name = \"A good\"",
            "name = \"A good\"\nscale = { damping = 0.5 }\nset = { b_fa = 1.0 }"
        )])
        .contains("cases[0].set.b_fa")
    );
    assert!(
        err(&[("name = \"A good\"", "name = \"A good\"\nset = { m = -1.0 }")]).contains("A good")
    );
    assert!(
        err(&[("name = \"A good\"", "name = \"A good\"\npreset = \"ik302\"")])
            .contains("cases[0].preset")
    );
}

#[test]
fn synthetic_roads_and_run_lengths() {
    // One simulated case on an ISO 8608 class B road: it evaluates, warns that there is no
    // difference, and its DLC is larger than on the class A default road.
    let text = r#"
years = 3
[traffic]
bus_passes_per_lane_per_day = 100.0
[pavement]
initial_iri_m_km = 4.0
snpk = 3.0
age_years = 0.0
[road]
class = "B"
seed = 2
length_m = 300.0
[[cases]]
name = "nominal"
"#;
    let a = assess(&Scenario::from_toml_str(text, "b.toml").unwrap()).unwrap();
    assert!(a.differences.is_empty());
    assert!(
        a.warnings.iter().any(|w| w.contains("only one case")),
        "{:?}",
        a.warnings
    );
    let example = example_assessment();
    assert!(a.cases[0].axles[1].dlc > example.cases[0].axles[1].dlc);
    assert_eq!(a.cases[0].years.len(), 3);
    // A run longer than the profile allows is an error that names the case and the profile.
    let long = text.replace("length_m = 300.0", "length_m = 300.0\nduration_s = 60.0");
    let msg = assess(&Scenario::from_toml_str(&long, "b.toml").unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("case \"nominal\"") && msg.contains("too short"),
        "{msg}"
    );
    // A missing profile file names the file.
    let file = text.replace(
        "class = \"B\"\nseed = 2\nlength_m = 300.0",
        "file = \"no-such.csv\"",
    );
    let msg = assess(&Scenario::from_toml_str(&file, "b.toml").unwrap())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("no-such.csv"), "{msg}");
    // Both a file and a class is refused.
    let both = text.replace("class = \"B\"", "class = \"B\"\nfile = \"x.csv\"");
    let msg = assess(&Scenario::from_toml_str(&both, "b.toml").unwrap())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("road.file"), "{msg}");
}

#[test]
fn traffic_section_and_axle_options_through_the_chain() {
    let base = assess(&worked(&[]).unwrap()).unwrap();
    let bd = &base.differences[0];
    // Other traffic: 100 000 L per km-year at 2 % per m/km bears the roughness too; its ESAL
    // raises both cases' IRI alike and cancels in the difference.
    let s = worked(&[(
        "bus_passes_per_lane_per_day = 200.0",
        "bus_passes_per_lane_per_day = 200.0\nother_fuel_l_per_km_year = 100000.0\nother_esal_mesal_per_year = 0.5",
    )])
    .unwrap();
    let a = assess(&s).unwrap();
    let d = &a.differences[0];
    let mid = |d: &busdyn_core::assess::Difference, y: usize| {
        0.5 * (d.years[y - 1].figures.delta_iri_m_km.central
            + d.years[y].figures.delta_iri_m_km.central)
    };
    close(
        d.years[9].figures.delta_iri_m_km.central,
        bd.years[9].figures.delta_iri_m_km.central,
        1e-12,
        "cancels",
    );
    assert!(
        a.cases[0].years[9].figures.iri_m_km.central
            > base.cases[0].years[9].figures.iri_m_km.central + 0.1
    );
    close(
        d.years[9].figures.delta_fuel_l.central,
        (18_250.0 * 1.5 + 100_000.0 * 2.0) / 100.0 * mid(d, 9),
        1e-9,
        "buses and other traffic",
    );
    close(
        d.years[9].figures.delta_fuel_pct.central,
        100.0 * d.years[9].figures.delta_fuel_l.central / (18_250.0 + 100_000.0),
        1e-12,
        "share of all traffic",
    );
    // Growth 3 %/yr: year 3 has 73 000·1.03² passes; a 2 km section doubles fuel and passes.
    let s = worked(&[
        (
            "bus_passes_per_lane_per_day = 200.0",
            "bus_passes_per_lane_per_day = 200.0\ngrowth_pct_per_year = 3.0",
        ),
        (
            "age_years = 5.0",
            "age_years = 5.0\nsection_length_km = 2.0",
        ),
    ])
    .unwrap();
    let a = assess(&s).unwrap();
    close(
        a.cases[0].years[2].figures.bus_passes,
        73_000.0 * 1.03 * 1.03,
        1e-6,
        "growth",
    );
    let y1 = &a.differences[0].years[0].figures;
    close(
        y1.delta_fuel_l.central,
        2.0 * bd.years[0].figures.delta_fuel_l.central,
        1e-9,
        "section length",
    );
    // Single-tyre front axle: (65/53)^4 + (110/80)^4 static standard axles per pass.
    let s = worked(&[("[fuel]", "[damage]\nfront_axle = \"single_tyre\"\n[fuel]")]).unwrap();
    let a = assess(&s).unwrap();
    close(
        a.cases[0].esal_per_pass.static_loads,
        (65.0f64 / 53.0).powi(4) + (110.0f64 / 80.0).powi(4),
        1e-12,
        "single tyre",
    );
    assert!(a.front_axle.contains("53 kN"));
}

#[test]
fn fuel_routes_and_self_effect_of_the_example_by_hand() {
    // Route (c): the power P simulated on the default road, whose own IRI (ASTM E1926, the
    // example leaves road.iri_m_km out) is 2.293 m/km, scaled to the section's 2.3 m/km as
    // P·(2.3/IRI_road)²; dP/dIRI = 2·P/IRI there, costing BSFC·dP/η per distance, as a share of
    // the bus's fuel; the self-effect of year 1 at the year's mean IRI, P·(IRI/IRI_road)², for
    // 73 000 passes.
    let a = example_assessment();
    let road_iri = road::ProfileIri::of(road::default_road(), None)
        .unwrap()
        .iri_m_km;
    close(
        road_iri,
        2.293,
        5e-4,
        "IRI of the default road (README, busdyn road info)",
    );
    let bus_g_km = a.bus_fuel_l_per_100km / 100.0 * 835.0;
    let g_km = |w: f64| 200.0 * w / 1e3 / 0.93 / 80.0;
    let nominal = &a.cases[0];
    let p = nominal.self_effect.as_ref().unwrap().total_w;
    let p_section = p * (2.3 / road_iri).powi(2);
    close(
        a.fuel_routes.dissipation.unwrap(),
        100.0 * g_km(2.0 * p_section / 2.3) / bus_g_km,
        1e-12,
        "route c",
    );
    let y1 = &nominal.years[0].figures;
    let iri_mid = 2.3 + 0.5 * y1.delta_iri_m_km.central;
    close(
        y1.self_effect_fuel_l.unwrap(),
        73_000.0 * g_km(p * (iri_mid / road_iri).powi(2)) / 835.0,
        1e-9,
        "self-effect year 1",
    );
    assert!(
        a.notes
            .iter()
            .any(|n| n.contains("simulated road's IRI 2.293 m/km") && n.contains("ASTM E1926")),
        "{:?}",
        a.notes
    );
    close(
        y1.self_effect_co2_kg.unwrap(),
        y1.self_effect_fuel_l.unwrap() * 0.835 * 3.17,
        1e-9,
        "CO2",
    );
    // Route (b) and the MIRAVEC bound at IRI 2.3; the bounds span every route and the band.
    let r = &a.fuel_routes;
    close(r.miravec, 100.0 * 0.002 / 2.3, 1e-12, "MIRAVEC");
    close(
        r.mechanistic,
        100.0 * 200.0 * r.rolling_resistance_per_iri_n / (3600.0 * 0.93) / bus_g_km,
        1e-9,
        "route b",
    );
    assert_eq!(r.zaabar_chatti, 1.5);
    assert_eq!((r.bus.central, r.bus.lower), (1.5, r.miravec));
    assert_eq!(r.bus.upper, 2.25f64.max(r.mechanistic));
}

/// A second method for the dissipated power, independent of the run's energy meter: each
/// element's b·δ̇² integrated by the trapezoidal rule from the sampled velocities.
///
/// The road input is the straight line between samples, so on the interval from t_k to t_k+1 the
/// road rate under a tyre is the constant `road_rate_m_s[k]`; each element's power b·δ̇² is
/// integrated over each interval by the trapezoidal rule with that interval's road rate, and the
/// energy is divided by the duration.
fn trapezoid_dissipation(sim: &Simulation) -> busdyn_core::Result<DissipationInput> {
    let r = &sim.response;
    let n = r.len();
    if n < 2 {
        return Err(busdyn_core::BusdynError::signal(
            "dissipated power",
            format!("needs at least 2 samples, got {n}"),
        ));
    }
    let dt = sim.run.dt_s;
    let duration = (n - 1) as f64 * dt;
    let elements = busdyn_core::model::links(&sim.model.params)
        .into_iter()
        .map(|link| {
            // Deflection rate e·q̇ at sample k, minus the road rate of interval `seg` for a tyre.
            let rate = |k: usize, seg: usize| -> f64 {
                let mut v: f64 = (0..busdyn_core::model::NQ)
                    .map(|j| link.e[j] * r.velocity[j][k])
                    .sum();
                if let Some(g) = link.ground {
                    v -= r.road_rate_m_s[g][seg];
                }
                v
            };
            let integral: f64 = (0..n - 1)
                .map(|k| rate(k, k).powi(2) + rate(k + 1, k).powi(2))
                .sum();
            ElementPower {
                element: link.name.to_string(),
                power_w: link.damping * 0.5 * dt * integral / duration,
            }
        })
        .collect();
    Ok(DissipationInput {
        elements,
        speed_m_s: sim.run.speed_m_s(),
    })
}

#[test]
fn run_dissipation_agrees_with_the_trapezoid_estimate() {
    // The run's energy meter integrates each interval exactly; the trapezoid on the sampled
    // rates is a second, independent estimate that must agree to its own O(dt²) error.
    let sim = simulate(
        &BusParams::ik301().into(),
        busdyn_core::road::default_road(),
        &RunConfig::default(),
    )
    .unwrap();
    let run = dissipation_from_simulation(&sim).unwrap();
    let trap = trapezoid_dissipation(&sim).unwrap();
    for (a, b) in run.elements.iter().zip(&trap.elements) {
        assert_eq!(a.element, b.element);
        let tol = 2e-3 * b.power_w.abs().max(1e-3);
        assert!(
            (a.power_w - b.power_w).abs() <= tol,
            "{}: {} vs {}",
            a.element,
            a.power_w,
            b.power_w
        );
    }
}

/// The IRI route (c) scales from: the scenario's `road.iri_m_km` when given; else the simulated
/// profile's own IRI; for a profile whose IRI cannot be computed (non-uniform spacing) the
/// section's initial IRI, with a warning that says so.
#[test]
fn the_simulated_roads_iri_is_given_computed_or_warned_about() {
    let text = |road: &str| {
        format!(
            "years = 1\n[traffic]\nbus_passes_per_lane_per_day = 100.0\n[pavement]\n\
             initial_iri_m_km = 3.0\nsnpk = 4.0\nage_years = 0.0\n[road]\n{road}\n\
             [[cases]]\nname = \"nominal\"\n"
        )
    };
    let note = |a: &Assessment| {
        a.notes
            .iter()
            .find(|n| n.contains("simulated road's IRI"))
            .cloned()
            .unwrap_or_default()
    };
    let given =
        assess(&Scenario::from_toml_str(&text("iri_m_km = 2.5"), "g.toml").unwrap()).unwrap();
    assert!(
        note(&given).contains("IRI 2.500 m/km (road.iri_m_km)"),
        "{}",
        note(&given)
    );

    // A profile every 0.05 m but with every tenth gap 0.06 m: simulated, but no IRI.
    let dir = std::env::temp_dir().join(format!("busdyn-assess-iri-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from("distance_m,elevation_m\n");
    let mut x = 0.0f64;
    for k in 0..6000 {
        csv.push_str(&format!("{x},{}\n", 0.002 * (0.7 * x).sin()));
        x += if k % 10 == 9 { 0.06 } else { 0.05 };
    }
    std::fs::write(dir.join("uneven.csv"), csv).unwrap();
    let path = dir.join("s.toml");
    std::fs::write(&path, text("file = \"uneven.csv\"\nduration_s = 5.0")).unwrap();
    let a = assess(&Scenario::from_path(&path).unwrap()).unwrap();
    assert!(
        a.warnings.iter().any(
            |w| w.contains("IRI of the simulated road could not be computed")
                && w.contains("non-uniform")
                && w.contains("road.iri_m_km")
        ),
        "{:?}",
        a.warnings
    );
    assert!(note(&a).contains("IRI 3.000 m/km"), "{}", note(&a));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn given_loads_beside_scale_or_set_are_refused_at_the_case_saying_which_to_keep() {
    for (edit, other) in [
        (
            "name = \"B worn dampers\"\nscale = { damping = 0.5 }",
            "scale",
        ),
        ("name = \"B worn dampers\"\nset = { b_fa = 5000.0 }", "set"),
    ] {
        let msg = err(&[("name = \"B worn dampers\"", edit)]);
        // The second case's table starts at its `[[cases]]` header.
        let text = WORKED.replacen("name = \"B worn dampers\"", edit, 1);
        let header = text
            .lines()
            .position(|l| l.contains("B worn dampers"))
            .unwrap();
        let line = header; // 1-based line of the `[[cases]]` line just above
        assert!(
            msg.starts_with(&format!("worked.toml:{line}: case \"B worn dampers\"")),
            "{msg} should point at line {line}"
        );
        for part in [
            format!("both `loads` and `{other}`"),
            "keep `loads`".to_string(),
            format!("keep `{other}` and drop `loads`"),
        ] {
            assert!(msg.contains(&part), "`{part}` missing in: {msg}");
        }
    }
    // Built in code or from a Python dict (no file): the case is named instead.
    let mut s = worked(&[]).unwrap();
    s.cases[0].scale.insert("stiffness".into(), 2.0);
    let json = serde_json::to_string(&s).unwrap();
    let s: Scenario = serde_json::from_str(&json).unwrap();
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("cases[0] (\"A good\")") && e.contains("loads and scale"),
        "{e}"
    );
}
