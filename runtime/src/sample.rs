//! Consistent robot states for tests and benchmarks: a small deterministic
//! generator, so that every crate samples the same states from the same seed
//! without a random-number dependency.

use crate::kinematics::{arm_poses, cartesian_to_mixed, cramer, forward_kinematics};
use crate::params::Params;
use crate::state::{CartesianState, MixedState};

/// SplitMix64: a tiny, well-mixed 64-bit generator (not for cryptography).
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    /// Uniform in the ball of radius `r`.
    pub fn in_ball(&mut self, r: f64) -> [f64; 3] {
        loop {
            let v = [0; 3].map(|_| self.uniform(-1.0, 1.0));
            if v.iter().map(|a| a * a).sum::<f64>() <= 1.0 {
                return v.map(|a| a * r);
            }
        }
    }
}

/// Bounds of the sampled states.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Joint angles are drawn uniformly in this range (rad).
    pub th: (f64, f64),
    /// Largest platform speed (m/s).
    pub speed: f64,
    /// Largest platform acceleration (m/s^2).
    pub accel: f64,
    /// Smallest accepted `|det D| / l2^3` and `|d_i . w_i| / l2`: keeps the
    /// samples away from singular configurations.
    pub margin: f64,
}

impl Default for Limits {
    /// Joint angles in [-0.5, 1.5] rad, up to 5 m/s and 100 m/s^2, margin 0.05.
    fn default() -> Self {
        Limits { th: (-0.5, 1.5), speed: 5.0, accel: 100.0, margin: 0.05 }
    }
}

/// Draws attempted before [`consistent_state`] gives up.
pub const MAX_DRAWS: usize = 100_000;

/// Draws a reachable, well-conditioned mixed state: joint angles in
/// `limits.th`, forward kinematics, then random platform velocity and
/// acceleration mapped to the joints, so that `F = Fd = Fdd = 0`. `None` when
/// [`MAX_DRAWS`] draws found no such state (a robot whose workspace the limits
/// miss).
pub fn consistent_state(p: &Params, rng: &mut SplitMix64, limits: &Limits) -> Option<MixedState<f64>> {
    for _ in 0..MAX_DRAWS {
        let th = [0; 3].map(|_| rng.uniform(limits.th.0, limits.th.1));
        let Ok(x) = forward_kinematics(p, th) else { continue };
        if !well_conditioned(p, x, th, limits.margin) {
            continue;
        }
        let cs = CartesianState { x, xd: rng.in_ball(limits.speed), xdd: rng.in_ball(limits.accel) };
        if let Ok(s) = cartesian_to_mixed(p, &cs) {
            return Some(s);
        }
    }
    None
}

/// `n` states from `seed` (see [`consistent_state`]); fewer when the draws
/// run out.
pub fn consistent_states(p: &Params, seed: u64, n: usize, limits: &Limits) -> Vec<MixedState<f64>> {
    let mut rng = SplitMix64::new(seed);
    (0..n).map_while(|_| consistent_state(p, &mut rng, limits)).collect()
}

/// The distances of the pose `(x, th)` to the singular poses, relative:
/// `min_i |d_i . w_i| / l2` (0 where a rod is at right angles to its arm's
/// tangent, an arm's singularity) and `|det [d_1; d_2; d_3]| / l2^3` (0 where
/// the rods are coplanar, the platform's; 0 too below the singularity
/// tolerance of [`cramer`]).
pub fn singularity_margins(p: &Params, x: [f64; 3], th: [f64; 3]) -> (f64, f64) {
    let arms = arm_poses(p, x, th);
    let pivot = arms.iter().map(|a| a.d_dot_w().abs() / p.l2).fold(f64::INFINITY, f64::min);
    let det = cramer(p, arms.map(|a| a.d)).map_or(0.0, |(det, _)| det.abs() / p.l2.powi(3));
    (pivot, det)
}

fn well_conditioned(p: &Params, x: [f64; 3], th: [f64; 3], margin: f64) -> bool {
    let (pivot, det) = singularity_margins(p, x, th);
    // `det` is 0 exactly when `cramer` calls the pose singular.
    pivot >= margin && det >= margin && det > 0.0
}
