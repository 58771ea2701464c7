//! The simulator on the generated forward dynamics: energy is conserved
//! without torques, an inverse-dynamics trajectory is reproduced from its
//! torques, and the tracking experiment is reproducible and shows M_f
//! feedforward tracking better than M_s on an M_f plant.

use delta_codegen::Model;
use delta_dynamics::lab::simulation::{generated, interpolate, simulate, Interpolation, Phase};
use delta_dynamics::lab::tracking::{track, Gains, Reference};
use delta_runtime::{ForwardDynamics, JointState, Params};

/// The D3-1200's joint angles at the platform position `x`.
fn angles(p: &Params, x: [f64; 3]) -> [f64; 3] {
    delta_runtime::kinematics::inverse_kinematics(p, x).unwrap()
}

/// Total energy `T + V` of `m` at `y`.
fn energy(m: &dyn ForwardDynamics<f64>, y: &Phase) -> f64 {
    let [t, v] = m.energy_joint(&y.th, &y.thd).unwrap();
    t + v
}

#[test]
fn energy_is_conserved_without_torques() {
    // Without torques the robot falls to the singular lower boundary of its
    // workspace: the D3-1200 does so from rest in 0.34 s. The D3-1200 scaled
    // by 3 in length (inertias by 9, masses kept) takes longer than a second
    // from these states, launched upwards with small joint rates (the free
    // motion's time scale grows with the square root of the size).
    let (p, starts) = scaled_robot_launched();
    let times: Vec<f64> = (0..=2000).map(|k| f64::from(k) * 0.5e-3).collect();
    for model in [Model::Simplified, Model::Full, Model::PaperForm] {
        let m = generated(model, &p).unwrap();
        for y0 in starts {
            let th = y0.th;
            let mut zero = |_: f64, _: &Phase| Ok([0.0; 3]);
            let run = simulate(m.as_ref(), y0, &times, 1, &mut zero).unwrap();
            assert!(run.stop.is_none(), "{model:?} from {th:?}: {:?}", run.stop);
            let e0 = energy(m.as_ref(), &y0);
            // Relative to the energy in play: the largest kinetic energy
            // reached or the initial total, whichever is larger (the zero of
            // V is arbitrary).
            let kinetic =
                |s: &delta_dynamics::lab::simulation::Sample| m.energy_joint(&s.phase.th, &s.phase.thd).unwrap()[0];
            let swing = run.samples.iter().map(kinetic).fold(0.0, f64::max);
            let drift = run.samples.iter().map(|s| (energy(m.as_ref(), &s.phase) - e0).abs()).fold(0.0, f64::max);
            let scale = swing.max(e0.abs());
            println!("{model:?} from {th:?}: energy drift {drift:e} J over 1 s of {scale} J ({:e})", drift / scale);
            assert!(swing > 1.0, "the robot moves");
            assert!(drift <= 1e-8 * scale, "{model:?}: drift {drift:e} J of {scale} J");
        }
    }
}

/// The D3-1200 scaled by 3 in length (inertias by 9, masses kept), and
/// three states launching it upwards.
fn scaled_robot_launched() -> (Params, [Phase; 3]) {
    let d = Params::d3_1200();
    let k = 3.0;
    let p = Params {
        r_f: k * d.r_f,
        r_e: k * d.r_e,
        l1: k * d.l1,
        l2: k * d.l2,
        a1: k * d.a1,
        a2: k * d.a2,
        i1: k * k * d.i1,
        i2: k * k * d.i2,
        ..d
    };
    let launch = |x: [f64; 3], v: f64| Phase { th: angles(&p, x), thd: [-v, -0.8 * v, -1.1 * v] };
    let starts = [launch([0.3, -0.15, -3.3], 0.5), launch([0.3, -0.15, -3.3], 1.5), launch([0.3, -0.15, -3.0], 1.0)];
    (p, starts)
}

#[test]
fn friction_takes_energy_out_at_every_step() {
    let (p, starts) = scaled_robot_launched();
    // The plant's friction is its parameters'.
    let p = p.with_friction([2.0, 1.0, 3.0], [0.5, 1.5, 1.0]);
    let times: Vec<f64> = (0..=2000).map(|k| f64::from(k) * 0.5e-3).collect();
    for model in [Model::Simplified, Model::Full, Model::PaperForm] {
        let m = generated(model, &p).unwrap();
        for y0 in starts {
            let mut zero = |_: f64, _: &Phase| Ok([0.0; 3]);
            let run = simulate(m.as_ref(), y0, &times, 1, &mut zero).unwrap();
            assert!(run.stop.is_none(), "{model:?}: {:?}", run.stop);
            let e: Vec<f64> = run.samples.iter().map(|s| energy(m.as_ref(), &s.phase)).collect();
            let scale = e[0].abs().max(1.0);
            // dE/dt = -sum(fv thd^2 + fc |thd|): never up, beyond rounding.
            for k in 1..e.len() {
                assert!(
                    e[k] <= e[k - 1] + 1e-12 * scale,
                    "{model:?}: energy rises at step {k}: {} -> {}",
                    e[k - 1],
                    e[k]
                );
            }
            assert!(e[0] - e[e.len() - 1] > 1.0, "{model:?}: friction dissipates ({} -> {})", e[0], e[e.len() - 1]);
        }
    }
}

/// An analytic joint trajectory about a pose in the middle of the workspace.
fn analytic(p: &Params, t: f64) -> JointState<f64> {
    let th0 = angles(p, [0.05, -0.05, -0.9]);
    let (a, w) = ([0.15, -0.1, 0.12], [9.0, 13.0, 7.0]);
    JointState {
        th: [0, 1, 2].map(|i| th0[i] + a[i] * (w[i] * t).sin()),
        thd: [0, 1, 2].map(|i| a[i] * w[i] * (w[i] * t).cos()),
        thdd: [0, 1, 2].map(|i| -a[i] * w[i] * w[i] * (w[i] * t).sin()),
    }
}

#[test]
fn inverse_dynamics_torques_reproduce_their_trajectory() {
    let p = Params::d3_1200();
    let m = generated(Model::Full, &p).unwrap();
    let times: Vec<f64> = (0..=600).map(|k| f64::from(k) * 0.5e-3).collect();
    let start = analytic(&p, 0.0);
    let y0 = Phase { th: start.th, thd: start.thd };
    let worst = |run: &delta_dynamics::lab::simulation::Run| {
        assert!(run.stop.is_none());
        assert_eq!(run.samples.len(), times.len());
        run.samples
            .iter()
            .map(|s| (0..3).map(|i| (s.phase.th[i] - analytic(&p, s.t).th[i]).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max)
    };
    // Torques at the integrator's own stage times: only RK4's error remains.
    let mut exact = |t: f64, _: &Phase| m.tau_joint(&analytic(&p, t)).map_err(|e| e.to_string());
    let run = simulate(m.as_ref(), y0, &times, 1, &mut exact).unwrap();
    let e_exact = worst(&run);
    // Torques sampled at 2 kHz and interpolated linearly, as a log gives them.
    let torques: Vec<[f64; 3]> = times.iter().map(|&t| m.tau_joint(&analytic(&p, t)).unwrap()).collect();
    let mut sampled = |t: f64, _: &Phase| Ok(interpolate(&times, &torques, t, Interpolation::Linear));
    let run = simulate(m.as_ref(), y0, &times, 1, &mut sampled).unwrap();
    let e_sampled = worst(&run);
    println!("over 0.3 s: {e_exact:e} rad with torques at the stage times, {e_sampled:e} rad from 2 kHz samples");
    assert!(e_exact <= 1e-8, "{e_exact:e}");
    assert!(e_sampled <= 1e-4, "{e_sampled:e}");
    // Held torques lag by half a sample: worse than linear, still close.
    let mut held = |t: f64, _: &Phase| Ok(interpolate(&times, &torques, t, Interpolation::Hold));
    let e_held = worst(&simulate(m.as_ref(), y0, &times, 1, &mut held).unwrap());
    assert!(e_held > e_sampled, "a hold is worse than linear interpolation: {e_held:e} vs {e_sampled:e}");
}

#[test]
fn leaving_the_workspace_stops_the_run_with_the_time() {
    let p = Params::d3_1200();
    let m = generated(Model::Full, &p).unwrap();
    let times: Vec<f64> = (0..=2000).map(|k| f64::from(k) * 1e-3).collect();
    // Large torques lift every arm: the platform is driven up through the
    // top of the workspace.
    let mut up = |_: f64, _: &Phase| Ok([-200.0; 3]);
    let y0 = Phase { th: angles(&p, [0.0, 0.0, -0.9]), thd: [0.0; 3] };
    let run = simulate(m.as_ref(), y0, &times, 1, &mut up).unwrap();
    let stop = run.stop.expect("the run stops");
    assert!(stop.t > 0.0 && stop.t < 2.0, "{stop:?}");
    assert!(!run.samples.is_empty() && run.samples.len() < times.len());
    assert!(run.samples.iter().all(|s| s.t <= stop.t));
    assert!(simulate(m.as_ref(), y0, &times, 0, &mut up).is_err(), "zero substeps");
    assert!(simulate(m.as_ref(), y0, &[0.0, 0.0], 1, &mut up).is_err(), "repeated time");
}

/// The analytic trajectory as a sampled reference.
fn reference(p: &Params) -> Reference {
    let times: Vec<f64> = (0..=1000).map(|k| f64::from(k) * 0.5e-3).collect();
    Reference { states: times.iter().map(|&t| analytic(p, t)).collect(), times }
}

#[test]
fn full_model_feedforward_tracks_better_than_the_simplified() {
    let p = Params::d3_1200();
    let plant = generated(Model::Full, &p).unwrap();
    let r = reference(&p);
    let gains = Gains { kp: [400.0; 3], kd: [20.0; 3] };
    let run = |ff: Option<Model>| {
        let model = ff.map(|m| generated(m, &p).unwrap());
        let t = track(plant.as_ref(), model.as_deref(), &r, gains, 1, &|_| ()).unwrap();
        assert!(t.run.stop.is_none());
        t.error.unwrap()
    };
    let (none, s, f, fp) =
        (run(None), run(Some(Model::Simplified)), run(Some(Model::Full)), run(Some(Model::PaperForm)));
    for j in 0..3 {
        println!(
            "joint {}: rms tracking error none {:e}, M_s {:e}, M_fp {:e}, M_f {:e} rad",
            j + 1,
            none.rms[j],
            s.rms[j],
            fp.rms[j],
            f.rms[j]
        );
        assert!(f.rms[j] * 100.0 < s.rms[j], "joint {j}: M_f {:e} vs M_s {:e}", f.rms[j], s.rms[j]);
        assert!(s.rms[j] < none.rms[j], "joint {j}: feedforward helps");
    }
    // With the plant's own model fed forward only the reference's
    // interpolation between samples is left.
    assert!(f.max_abs.iter().all(|e| *e < 1e-5), "{:?}", f.max_abs);
    // Reproducible: the same run gives the same numbers.
    assert_eq!(run(Some(Model::Simplified)), s);
}

#[test]
fn plant_errors_and_friction_change_what_the_feedforward_leaves() {
    // A plant that is not what the feedforward assumes: a payload it does
    // not know about, joint friction, or both. The M_f feedforward's error
    // then comes from the mismatch, not from the model.
    let p = Params::d3_1200();
    let r = reference(&p);
    let gains = Gains { kp: [400.0; 3], kd: [20.0; 3] };
    let (fv, fc) = ([0.5; 3], [0.3; 3]);
    let cases = [("payload", 0.3, [0.0; 3], [0.0; 3]), ("friction", 0.0, fv, fc), ("both", 0.3, fv, fc)];
    for (name, m_p, fv, fc) in cases {
        let plant = generated(Model::Full, &Params { m_p, ..p }.with_friction(fv, fc)).unwrap();
        let run = |ff: Model| {
            let model = generated(ff, &p).unwrap();
            let t = track(plant.as_ref(), Some(model.as_ref()), &r, gains, 1, &|_| ()).unwrap();
            assert!(t.run.stop.is_none());
            t.error.unwrap()
        };
        let (s, f) = (run(Model::Simplified), run(Model::Full));
        println!(
            "{name}: rms M_s {:.3e} {:.3e} {:.3e}, M_f {:.3e} {:.3e} {:.3e} rad",
            s.rms[0], s.rms[1], s.rms[2], f.rms[0], f.rms[1], f.rms[2]
        );
        for j in 0..3 {
            assert!(f.rms[j] > 1e-5, "{name}, joint {j}: the mismatch shows ({:e})", f.rms[j]);
        }
    }
}

#[test]
fn a_feedforward_that_knows_the_friction_compensates_it() {
    // The same friction plant, fed forward by M_f with and without the
    // plant's friction parameters: with them, only the reference's
    // interpolation is left, as without friction.
    let p = Params::d3_1200();
    let with = p.with_friction([0.5; 3], [0.3; 3]);
    let r = reference(&p);
    let gains = Gains { kp: [400.0; 3], kd: [20.0; 3] };
    let plant = generated(Model::Full, &with).unwrap();
    let run = |ff: &Params| {
        let model = generated(Model::Full, ff).unwrap();
        let t = track(plant.as_ref(), Some(model.as_ref()), &r, gains, 1, &|_| ()).unwrap();
        assert!(t.run.stop.is_none());
        t.error.unwrap()
    };
    let (blind, knowing) = (run(&p), run(&with));
    for j in 0..3 {
        println!("joint {}: rms M_f without friction {:.3e}, with {:.3e} rad", j + 1, blind.rms[j], knowing.rms[j]);
        assert!(knowing.max_abs[j] < 1e-5, "joint {j}: {:e}", knowing.max_abs[j]);
        assert!(blind.rms[j] > 100.0 * knowing.rms[j], "joint {j}");
    }
}
