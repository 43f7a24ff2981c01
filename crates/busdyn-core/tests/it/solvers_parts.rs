//! The exact solver of any state size (`solver::FohDynamic`) against the paper model's
//! 12-state exact solver on the IK-301 parts file, and against an RK4 integration of the
//! three-axle coach's state space on a road with delayed tyre inputs.

use busdyn_core::BusParams;
use busdyn_core::excitation::WheelPath;
use busdyn_core::model::{Model, State};
use busdyn_core::parts;
use busdyn_core::road::default_road;
use busdyn_core::solver::{FohDiscretisation, FohDynamic};
use nalgebra::{DMatrix, DVector};

const STEP_S: f64 = 1e-3;

fn history(foh: &FohDynamic, u: &[f64]) -> Vec<Vec<f64>> {
    let mut h = Vec::new();
    foh.run(u, &DVector::zeros(foh.states()), &mut |k, x| {
        assert_eq!(k, h.len());
        h.push(x.to_vec());
    })
    .unwrap();
    h
}

#[test]
fn exact_any_size_reproduces_the_12_state_solver_on_the_ik301() {
    let params = BusParams::ik301();
    let model = Model::new(&params).unwrap();
    let asm = parts::shipped("ik301").unwrap().assemble().unwrap();
    let speed = 80.0 / 3.6;
    let n = 7001;
    let path = WheelPath {
        speed_m_s: speed,
        wheelbase_m: params.wheelbase(),
        front_start_m: None,
    };
    let input = path.sample(default_road(), STEP_S, n).unwrap();
    // The parts' road inputs (tyres front, rear, as the paper's [ζ1, ζ2]) are the same bits.
    let u = asm.road_inputs(default_road(), speed, STEP_S, n).unwrap();
    for (k, s) in input.samples.iter().enumerate() {
        assert_eq!([u[2 * k], u[2 * k + 1]], [s[0], s[1]], "sample {k}");
    }
    let mut today: Vec<State> = Vec::new();
    FohDiscretisation::from_model(&model, STEP_S)
        .unwrap()
        .run(&input, &State::zeros(), &mut |_, x| today.push(*x))
        .unwrap();
    let any = history(&FohDynamic::from_assembly(&asm, STEP_S).unwrap(), &u);
    assert_eq!(any.len(), today.len());
    let scale: Vec<f64> = (0..12)
        .map(|i| today.iter().map(|x| x[i].abs()).fold(0.0, f64::max))
        .collect();
    let (mut worst, mut bitwise) = (0.0f64, true);
    for (a, b) in any.iter().zip(&today) {
        for i in 0..12 {
            worst = worst.max((a[i] - b[i]).abs() / scale[i]);
            bitwise &= a[i] == b[i];
        }
    }
    println!(
        "IK-301, 7 s at 80 km/h: any-size exact against the 12-state one: largest difference {worst:e} of each state's peak, bit for bit: {bitwise}"
    );
    assert!(worst <= 1e-12, "{worst}");
}

/// Classical RK4 of ẋ = A x + B0 u + B1 u̇ with u linear between the samples, `sub` steps per
/// sample.
fn rk4(
    a: &DMatrix<f64>,
    b0: &DMatrix<f64>,
    b1: &DMatrix<f64>,
    u: &[f64],
    m: usize,
    sub: usize,
) -> Vec<DVector<f64>> {
    let samples = u.len() / m;
    let mut x = DVector::zeros(a.nrows());
    let mut out = vec![x.clone()];
    let h = STEP_S / sub as f64;
    for k in 0..samples - 1 {
        let u0 = DVector::from_column_slice(&u[k * m..(k + 1) * m]);
        let u1 = DVector::from_column_slice(&u[(k + 1) * m..(k + 2) * m]);
        let rate = (&u1 - &u0) / STEP_S;
        let f = |x: &DVector<f64>, t: f64| a * x + b0 * (&u0 + &rate * t) + b1 * &rate;
        for s in 0..sub {
            let t = s as f64 * h;
            let k1 = f(&x, t);
            let k2 = f(&(&x + &k1 * (h / 2.0)), t + h / 2.0);
            let k3 = f(&(&x + &k2 * (h / 2.0)), t + h / 2.0);
            let k4 = f(&(&x + &k3 * h), t + h);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        out.push(x.clone());
    }
    out
}

#[test]
fn exact_any_size_agrees_with_rk4_on_the_three_axle_coach() {
    let asm = parts::shipped("coach3").unwrap().assemble().unwrap();
    // 8.45 m in 380 samples: the tag axle's input is the front axle's 380 samples later.
    let (speed, n) = (8.45 / (380.0 * STEP_S), 5001);
    let u = asm.road_inputs(default_road(), speed, STEP_S, n).unwrap();
    let m = asm.tyres.len();
    // The tag axle (lead 0) meets the road the front axle (lead 8.45 m) met 8.45 m / V before.
    let lag = 380;
    let (front, tag) = (0, 2);
    assert_eq!(asm.tyres[tag].lead_m, 0.0);
    let mismatch = (0..n - lag)
        .map(|k| (u[(k + lag) * m + tag] - u[k * m + front]).abs())
        .fold(0.0, f64::max);
    assert!(mismatch < 1e-9, "delayed inputs {mismatch}");
    let exact = history(&FohDynamic::from_assembly(&asm, STEP_S).unwrap(), &u);
    let reference = rk4(&asm.a, &asm.b0, &asm.b1, &u, m, 8);
    let nx = asm.a.nrows();
    let mut worst = 0.0f64;
    for i in 0..nx {
        let peak = reference.iter().map(|x| x[i].abs()).fold(0.0, f64::max);
        for (e, r) in exact.iter().zip(&reference) {
            worst = worst.max((e[i] - r[i]).abs() / peak);
        }
    }
    println!(
        "coach, 5 s at 22.24 m/s (80.05 km/h): exact against RK4 (0.125 ms): largest difference {worst:e} of each state's peak"
    );
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn exact_any_size_refuses_bad_sizes_and_steps() {
    let asm = parts::shipped("quarter_car").unwrap().assemble().unwrap();
    assert!(FohDynamic::from_assembly(&asm, 0.0).is_err());
    let foh = FohDynamic::from_assembly(&asm, STEP_S).unwrap();
    let e = foh
        .run(&[0.0; 3], &DVector::zeros(3), &mut |_, _| {})
        .unwrap_err();
    assert!(e.to_string().contains("4 states"), "{e}");
    let bad = DMatrix::zeros(3, 2);
    assert!(FohDynamic::new(&asm.a, &bad, &bad, STEP_S).is_err());
    let road = default_road();
    let too_long = asm.road_inputs(road, 1000.0, STEP_S, 100_000).unwrap_err();
    assert!(
        too_long.to_string().contains("road profile too short"),
        "{too_long}"
    );
}
