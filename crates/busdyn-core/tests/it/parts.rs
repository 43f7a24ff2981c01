//! Vehicles from parts (docs/vehicles.md) against independent references: the IK-301 parts
//! file against today's 6-DoF `Model` (bit for bit), a quarter car against its closed-form
//! natural frequencies, a half car against M, C, K typed in here, the three-axle coach's static
//! loads against a hand reduction of its equilibrium, and faer's eigenvalues against
//! nalgebra's Schur form.

// Index loops read as the matrix entries they compare.
#![allow(clippy::needless_range_loop)]

use busdyn_core::BusParams;
use busdyn_core::model::Model;
use busdyn_core::params::G;
use busdyn_core::parts::{self, Assembly, Body, Link, Sensor, VehicleParts};
use nalgebra::{Complex, DMatrix};

fn assembled(name: &str) -> (VehicleParts, Assembly) {
    let p = parts::shipped(name).unwrap();
    let a = p.assemble().unwrap();
    (p, a)
}

/// Index in q of `body`'s bounce (`pitch` false) or pitch.
fn coord(p: &VehicleParts, a: &Assembly, body: &str, pitch: bool) -> usize {
    a.coordinates
        .iter()
        .position(|c| p.bodies()[c.body].name == body && c.pitch == pitch)
        .unwrap_or_else(|| panic!("no coordinate {body} {pitch}"))
}

/// Index of the tyre on link `link`.
fn tyre(p: &VehicleParts, a: &Assembly, link: &str) -> usize {
    a.tyres
        .iter()
        .position(|t| p.links()[t.link].name == link)
        .unwrap()
}

fn rel(x: f64, y: f64) -> f64 {
    (x - y).abs() / y.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn ik301_parts_file_gives_the_models_matrices_bit_for_bit() {
    let (p, a) = assembled("ik301");
    let m = Model::new(&BusParams::ik301()).unwrap();
    // Today's q = [z_d, z_s, z, θ, z_fa, z_ra]; find each in the parts' q by name.
    let q: Vec<usize> = [
        ("driver", false),
        ("seat", false),
        ("body", false),
        ("body", true),
        ("front_axle", false),
        ("rear_axle", false),
    ]
    .iter()
    .map(|&(b, t)| coord(&p, &a, b, t))
    .collect();
    let u = [tyre(&p, &a, "front_tyre"), tyre(&p, &a, "rear_tyre")];
    assert_eq!(a.nq(), 6);
    assert_eq!(a.tyres.len(), 2);
    for i in 0..6 {
        for j in 0..6 {
            assert_eq!(a.mass[(q[i], q[j])], m.mass[(i, j)], "M {i} {j}");
            assert_eq!(a.damping[(q[i], q[j])], m.damping[(i, j)], "C {i} {j}");
            assert_eq!(a.stiffness[(q[i], q[j])], m.stiffness[(i, j)], "K {i} {j}");
        }
        for j in 0..2 {
            assert_eq!(a.input_stiffness[(q[i], u[j])], m.input_stiffness[(i, j)]);
            assert_eq!(a.input_damping[(q[i], u[j])], m.input_damping[(i, j)]);
        }
    }
    let x = |i: usize| if i < 6 { q[i] } else { 6 + q[i - 6] };
    for i in 0..12 {
        for j in 0..12 {
            assert_eq!(a.a[(x(i), x(j))], m.a[(i, j)], "A {i} {j}");
        }
        for j in 0..2 {
            assert_eq!(a.b0[(x(i), u[j])], m.b0[(i, j)], "B0 {i} {j}");
            assert_eq!(a.b1[(x(i), u[j])], m.b1[(i, j)], "B1 {i} {j}");
        }
    }
    // The rear tyre starts on the first profile point, the front one a wheelbase ahead.
    let bp = BusParams::ik301();
    assert_eq!(a.tyres[u[1]].lead_m, 0.0);
    assert!(rel(a.tyres[u[0]].lead_m, bp.wheelbase()) < 1e-15);
}

#[test]
fn ik301_parts_static_loads_equal_the_models() {
    let (p, a) = assembled("ik301");
    let m = Model::new(&BusParams::ik301()).unwrap();
    let s = &a.static_state;
    let loads = [
        s.tyre_loads_n[tyre(&p, &a, "front_tyre")],
        s.tyre_loads_n[tyre(&p, &a, "rear_tyre")],
    ];
    println!(
        "IK-301 static tyre loads from K q = -W: {loads:?} N (model {:?})",
        m.static_loads
    );
    for k in 0..2 {
        assert!(rel(loads[k], m.static_loads[k]) < 1e-12, "{loads:?}");
    }
    // Each suspension carries its tyre's load less its axle's weight; the seat carries the
    // driver and the seat, the cushion the driver.
    let f = |name: &str| s.link_forces_n[p.links().iter().position(|l| l.name == name).unwrap()];
    let bp = BusParams::ik301();
    assert!(rel(f("front_suspension"), loads[0] - bp.m_fa * G) < 1e-12);
    assert!(rel(f("rear_suspension"), loads[1] - bp.m_ra * G) < 1e-12);
    assert!(rel(f("seat_suspension"), (bp.m_d + bp.m_s) * G) < 1e-12);
    assert!(rel(f("cushion"), bp.m_d * G) < 1e-12);
}

/// Undamped natural frequencies, Hz, ascending, from the assembly's M and K.
fn undamped_hz(a: &Assembly) -> Vec<f64> {
    let s = a.mass.diagonal().map(|m| 1.0 / m.sqrt());
    let n = a.nq();
    let sym = DMatrix::from_fn(n, n, |i, j| s[i] * a.stiffness[(i, j)] * s[j]);
    let mut f: Vec<f64> = sym
        .symmetric_eigenvalues()
        .iter()
        .map(|w2| w2.sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    f.sort_by(f64::total_cmp);
    f
}

#[test]
fn quarter_car_natural_frequencies_match_the_closed_form() {
    let (p, a) = assembled("quarter_car");
    let (ms, mu) = (
        p.body("body").unwrap().mass_kg,
        p.body("wheel").unwrap().mass_kg,
    );
    let ks = p.link("suspension").unwrap().stiffness_n_m;
    let kt = p.link("tyre").unwrap().stiffness_n_m;
    // ω⁴ − (ks/ms + (ks + kt)/mu) ω² + ks kt/(ms mu) = 0 (two-mass characteristic polynomial).
    let b = ks / ms + (ks + kt) / mu;
    let c = ks * kt / (ms * mu);
    let disc = (b * b - 4.0 * c).sqrt();
    let two_pi = 2.0 * std::f64::consts::PI;
    let closed = [
        ((b - disc) / 2.0).sqrt() / two_pi,
        ((b + disc) / 2.0).sqrt() / two_pi,
    ];
    let f = undamped_hz(&a);
    println!("quarter car: {f:?} Hz, closed form {closed:?} Hz");
    for k in 0..2 {
        assert!(rel(f[k], closed[k]) < 1e-12, "{f:?} {closed:?}");
    }
    // Static: the tyre carries both masses, the suspension the body.
    let s = &a.static_state;
    assert!(rel(s.tyre_loads_n[0], (ms + mu) * G) < 1e-12);
    assert!(rel(s.link_forces_n[0], ms * G) < 1e-12);
}

#[test]
fn half_car_matches_matrices_written_by_hand() {
    let (p, a) = assembled("half_car");
    let body = p.body("body").unwrap();
    let xf = p.body("front_axle").unwrap().x_m;
    let xr = p.body("rear_axle").unwrap().x_m;
    // Arms from the CG: the front axle a ahead, the rear b behind.
    let (af, br) = (xf - body.x_m, body.x_m - xr);
    let l = |n: &str| p.link(n).unwrap().clone();
    let (sf, sr, tf, tr) = (
        l("front_suspension"),
        l("rear_suspension"),
        l("front_tyre"),
        l("rear_tyre"),
    );
    // q = [z, θ, z_f, z_r]: the usual half-car matrices (e.g. Gillespie, ch. 5).
    let hand = |kf: f64, kr: f64, ktf: f64, ktr: f64| {
        DMatrix::from_row_slice(
            4,
            4,
            &[
                kf + kr,
                af * kf - br * kr,
                -kf,
                -kr,
                af * kf - br * kr,
                af * af * kf + br * br * kr,
                -af * kf,
                br * kr,
                -kf,
                -af * kf,
                kf + ktf,
                0.0,
                -kr,
                br * kr,
                0.0,
                kr + ktr,
            ],
        )
    };
    let k = hand(
        sf.stiffness_n_m,
        sr.stiffness_n_m,
        tf.stiffness_n_m,
        tr.stiffness_n_m,
    );
    let c = hand(
        sf.damping_n_s_m,
        sr.damping_n_s_m,
        tf.damping_n_s_m,
        tr.damping_n_s_m,
    );
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        body.mass_kg,
        body.pitch_inertia_kg_m2.unwrap(),
        p.body("front_axle").unwrap().mass_kg,
        p.body("rear_axle").unwrap().mass_kg,
    ]));
    let order = [
        coord(&p, &a, "body", false),
        coord(&p, &a, "body", true),
        coord(&p, &a, "front_axle", false),
        coord(&p, &a, "rear_axle", false),
    ];
    let close = |x: f64, y: f64, scale: f64| (x - y).abs() <= 1e-12 * scale;
    for i in 0..4 {
        for j in 0..4 {
            let (pi, pj) = (order[i], order[j]);
            assert!(
                close(a.stiffness[(pi, pj)], k[(i, j)], k.amax()),
                "K {i} {j}"
            );
            assert!(close(a.damping[(pi, pj)], c[(i, j)], c.amax()), "C {i} {j}");
            assert_eq!(a.mass[(pi, pj)], m[(i, j)], "M {i} {j}");
        }
    }
    let (jf, jr) = (tyre(&p, &a, "front_tyre"), tyre(&p, &a, "rear_tyre"));
    for i in 0..4 {
        let want_f = if i == 2 { tf.stiffness_n_m } else { 0.0 };
        let want_r = if i == 3 { tr.stiffness_n_m } else { 0.0 };
        assert_eq!(a.input_stiffness[(order[i], jf)], want_f);
        assert_eq!(a.input_stiffness[(order[i], jr)], want_r);
    }
    assert_eq!(a.tyres[jr].lead_m, 0.0);
    assert!(rel(a.tyres[jf].lead_m, xf - xr) < 1e-15);
    println!("half car: undamped {:?} Hz", undamped_hz(&a));
}

/// The coach's static equilibrium reduced by hand: the driver and seat weigh on the body at
/// the seat; axle i hangs on its suspension (ks) over its tyre (kt); eliminating the axle gives
/// the suspension force S_i = −k_i (p_i + m_i g/kt_i) with k_i = ks kt/(ks + kt) and p_i the
/// body's displacement at the axle, z + r_i θ; the body's force and moment balance are two
/// equations in z and θ (Cramer's rule). Tyre load T_i = S_i + m_i g.
fn coach_loads_by_hand(p: &VehicleParts) -> [f64; 3] {
    let b = p.body("body").unwrap();
    let seat_x = p.body("seat").unwrap().x_m;
    let w_top = (p.body("driver").unwrap().mass_kg + p.body("seat").unwrap().mass_kg) * G;
    let (w_b, x_b) = (b.mass_kg * G, b.x_m);
    let axles = ["front", "drive", "tag"].map(|n| {
        let axle = p.body(&format!("{n}_axle")).unwrap();
        let ks = p.link(&format!("{n}_suspension")).unwrap().stiffness_n_m;
        let kt = p.link(&format!("{n}_tyre")).unwrap().stiffness_n_m;
        (axle.x_m - x_b, ks * kt / (ks + kt), axle.mass_kg * G, kt)
    });
    // Σ S_i = W, Σ r_i S_i = W_top (x_seat − x_b), S_i = −k_i (z + r_i θ + m_i g/kt_i).
    let (mut a11, mut a12, mut a22, mut r1, mut r2) = (0.0, 0.0, 0.0, w_b + w_top, 0.0);
    r2 += w_top * (seat_x - x_b);
    for &(r, k, wa, kt) in &axles {
        a11 += k;
        a12 += k * r;
        a22 += k * r * r;
        r1 += k * wa / kt;
        r2 += k * r * wa / kt;
    }
    // −[a11 a12; a12 a22] [z; θ] = [r1; r2]
    let det = a11 * a22 - a12 * a12;
    let z = -(r1 * a22 - a12 * r2) / det;
    let th = -(a11 * r2 - a12 * r1) / det;
    axles.map(|(r, k, wa, kt)| -k * (z + r * th + wa / kt) + wa)
}

#[test]
fn coach_static_loads_sum_to_its_weight_and_equal_the_hand_solution() {
    let (p, a) = assembled("coach3");
    let loads: Vec<f64> = ["front_tyre", "drive_tyre", "tag_tyre"]
        .iter()
        .map(|n| a.static_state.tyre_loads_n[tyre(&p, &a, n)])
        .collect();
    let weight = p.total_mass_kg() * G;
    let hand = coach_loads_by_hand(&p);
    println!(
        "coach static tyre loads {loads:?} N (hand {hand:?}), sum {} N, weight {weight} N",
        loads.iter().sum::<f64>()
    );
    assert!(rel(loads.iter().sum(), weight) < 1e-12);
    for k in 0..3 {
        assert!(rel(loads[k], hand[k]) < 1e-10, "{loads:?} {hand:?}");
    }
    // The drive and tag axle are the rear-most tyres: the tag starts on the profile.
    let t = &a.tyres;
    assert_eq!(t[tyre(&p, &a, "tag_tyre")].lead_m, 0.0);
    assert!(rel(t[tyre(&p, &a, "drive_tyre")].lead_m, 1.45) < 1e-12);
    assert!(rel(t[tyre(&p, &a, "front_tyre")].lead_m, 8.45) < 1e-12);
}

fn sorted(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    v
}

#[test]
fn faer_eigenvalues_match_nalgebras_schur_for_every_shipped_vehicle() {
    for (name, _, _) in parts::SHIPPED {
        let (_, a) = assembled(name);
        let d = busdyn_core::freq::eigen::decompose_dynamic(&a.a).unwrap();
        let (values, vectors) = (d.values, d.vectors);
        let faer = sorted(values.iter().copied().collect());
        let schur = sorted(a.a.complex_eigenvalues().iter().copied().collect());
        let scale = a.a.norm();
        for (x, y) in faer.iter().zip(&schur) {
            assert!((x - y).norm() < 1e-10 * scale, "{name}: {x} vs {y}");
            assert!(x.re < 0.0, "{name}: unstable {x}");
        }
        // A v = λ v for every pair.
        let ac = a.a.map(|v| Complex::new(v, 0.0));
        let res = &ac * &vectors - &vectors * DMatrix::from_diagonal(&values);
        assert!(
            res.norm() < 1e-10 * scale,
            "{name}: residual {}",
            res.norm()
        );
        if name == &"coach3" {
            println!("coach eigenvalues {faer:?}");
            println!("coach undamped {:?} Hz", undamped_hz(&a));
        }
    }
}

#[test]
fn builder_gives_the_same_vehicle_as_the_file() {
    let built = VehicleParts::builder()
        .name("Quarter car (passenger car corner)")
        .body(Body::bounce("body", 250.0, 0.0))
        .body(Body::bounce("wheel", 35.0, 0.0))
        .link(Link::new(
            "suspension",
            "body",
            "wheel",
            0.0,
            16000.0,
            1000.0,
        ))
        .link(Link::new("tyre", "wheel", parts::ROAD, 0.0, 160000.0, 0.0))
        .sensor(Sensor::new("body", "body", 0.0, 0.0))
        .build()
        .unwrap();
    assert_eq!(built, parts::shipped("quarter_car").unwrap());
    let p = built.assemble().unwrap();
    assert_eq!(p.point_row(0, 1.0).as_slice(), &[1.0, 0.0]);
}

#[test]
fn every_shipped_file_reads_and_assembles() {
    for (name, _, _) in parts::SHIPPED {
        let (p, a) = assembled(name);
        assert_eq!(a.a.nrows(), 2 * a.nq(), "{name}");
        let sum: f64 = a.static_state.tyre_loads_n.iter().sum();
        assert!(rel(sum, p.total_mass_kg() * G) < 1e-12, "{name}");
        assert!(
            a.static_state.tyre_loads_n.iter().all(|&l| l > 0.0),
            "{name}"
        );
        println!(
            "{name}: loads {:?} N, undamped {:?} Hz",
            a.static_state.tyre_loads_n,
            undamped_hz(&a)
        );
    }
    assert!(
        parts::shipped("bus")
            .unwrap_err()
            .to_string()
            .contains("ik301, coach3")
    );
}
