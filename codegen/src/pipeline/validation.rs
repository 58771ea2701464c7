//! Consistent states for translation validation, computed from the geometry
//! of docs/model.md section 1 by the inverse kinematics written out below
//! (not the runtime's, which the generator does use elsewhere: a slip in
//! either then shows up as a disagreement, not as two agreeing errors): a
//! platform position drawn at random, inverse kinematics for the
//! angles, random platform velocity and acceleration, and the constraint
//! maps for the joint rates and accelerations.

use crate::derive::arms::ARM_AXES;
use crate::derive::ModelGraph;
use crate::optimize::Case;
use crate::signature::GROUPS;
use delta_runtime::params::Param;
use delta_runtime::Params;

/// The D3-1200 of docs/model.md section 2 in [`crate::signature::PARAMS`] order: the default robot
/// for validation and for folded parameters.
pub const D3_1200: Robot = Params::d3_1200().values();

pub use crate::elaborate::prepare::Robot;

/// Two more valid parameter sets, so that validation sees every parameter
/// matter: payload, rotor, gear, an off-centre passive mass and friction on
/// every joint; then another geometry with friction on two joints. The
/// tests check their models on the same robots.
pub const OTHER_ROBOTS: [Params; 2] = [
    Params {
        a2: 0.3,
        i2: 0.01,
        i3: 0.002,
        kr: 7.0,
        m_p: 0.5,
        g: 9.80665,
        fv1: 0.3,
        fv2: 0.2,
        fv3: 0.1,
        fc1: 0.5,
        fc2: 0.4,
        fc3: 0.6,
        ..Params::d3_1200()
    },
    Params {
        r_f: 0.2,
        r_e: 0.05,
        l1: 0.3,
        l2: 0.8,
        a1: 0.2,
        a2: 0.5,
        m1: 2.0,
        m2: 0.6,
        i1: 0.05,
        i2: 0.02,
        fv2: 0.15,
        fc1: 0.2,
        ..Params::d3_1200()
    },
];

/// A small deterministic generator (xorshift), so that runs repeat.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// A value in `[lo, hi)`.
    pub(crate) fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Parameter `id` of robot `p`.
pub(crate) fn param(p: &Robot, id: Param) -> f64 {
    p[id.index()]
}

/// A consistent mixed state `(x, xd, xdd, th, thd, thdd)` for `p`, or `None`
/// when the drawn position is unreachable or closer to a singularity than
/// `margin` (the projection of a rod on its arm's tangent, over `l2`).
pub(crate) fn state(p: &Robot, rng: &mut Rng, margin: f64) -> Option<[[f64; 3]; 6]> {
    let (r, l1, l2) = (param(p, Param::Rf) - param(p, Param::Re), param(p, Param::L1), param(p, Param::L2));
    let reach = r + l1;
    let x = [rng.next(-0.5, 0.5) * reach, rng.next(-0.5, 0.5) * reach, -rng.next(0.5, 1.1) * l2];
    let xd = [0; 3].map(|_| rng.next(-3.0, 3.0));
    let xdd = [0; 3].map(|_| rng.next(-60.0, 60.0));
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (mut th, mut thd, mut thdd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for i in 0..3 {
        let (ca, sa) = ARM_AXES[i];
        let a = x[0] * ca + x[1] * sa - r;
        let y = x[1] * ca - x[0] * sa;
        let k = (a * a + y * y + x[2] * x[2] + l1 * l1 - l2 * l2) / (2.0 * l1);
        let r2 = a * a + x[2] * x[2];
        let disc = r2 - k * k;
        if disc <= 0.0 {
            return None;
        }
        let dd = -disc.sqrt(); // z < 0: the elbow-out branch
        let (c, s) = ((k * a + dd * x[2]) / r2, (dd * a - k * x[2]) / r2);
        th[i] = s.atan2(c);
        let rho = r + l1 * c;
        let d = [x[0] - rho * ca, x[1] - rho * sa, x[2] + l1 * s];
        let w = [-s * ca, -s * sa, -c];
        let wp = [-c * ca, -c * sa, s];
        let dw = dot(d, w);
        if dw.abs() < margin * l2 {
            return None;
        }
        thd[i] = dot(d, xd) / (l1 * dw);
        let ddot = [xd[0] - l1 * thd[i] * w[0], xd[1] - l1 * thd[i] * w[1], xd[2] - l1 * thd[i] * w[2]];
        thdd[i] = (dot(d, xdd) + dot(ddot, ddot) - l1 * thd[i] * thd[i] * dot(d, wp)) / (l1 * dw);
    }
    Some([x, xd, xdd, th, thd, thdd])
}

/// The robots whose states validate an optimisation by default.
pub fn robots() -> Vec<Robot> {
    let mut v = vec![D3_1200];
    v.extend(OTHER_ROBOTS.map(|p| p.values()));
    v
}

/// `per_robot` validation cases for each parameter set, in the slot order of
/// `m.graph`. External forces and the torques of forward dynamics (when the
/// graph has them) are random too.
pub fn validation_cases(m: &ModelGraph, robots: &[Robot], per_robot: usize, seed: u64) -> Vec<Case> {
    let mut rng = Rng(seed | 1);
    let mut cases = Vec::new();
    for p in robots {
        let mut n = 0;
        let mut attempts = 0;
        while n < per_robot && attempts < 1000 * per_robot {
            attempts += 1;
            let Some(s) = state(p, &mut rng, 0.05) else { continue };
            let h = [0; 3].map(|_| rng.next(-30.0, 30.0));
            let tau = [0; 3].map(|_| rng.next(-60.0, 60.0));
            // The values of every input group, in `GROUPS` order.
            let values: Vec<(&str, f64)> =
                GROUPS.iter().zip(s.iter().chain([&h, &tau])).flat_map(|(g, v)| g.slots.into_iter().zip(*v)).collect();
            let value = |name: &String| values.iter().find(|(n, _)| n == name).map_or(f64::NAN, |v| v.1);
            let inputs = m.graph.inputs().iter().map(value).collect();
            let params = m
                .graph
                .params()
                .iter()
                .map(|name| Param::from_name(name).map_or(f64::NAN, |id| param(p, id)))
                .collect();
            cases.push(Case { inputs, params });
            n += 1;
        }
    }
    cases
}
