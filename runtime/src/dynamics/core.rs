//! The evaluation shared by M_s and M_f (see the module documentation of
//! [`crate::dynamics`] for the derivation each line follows).

use super::InverseDynamics;
use crate::error::Error;
use crate::geometry::{consistency_tol, singular_tol, SQRT3_2};
use crate::kinematics::{cartesian_to_mixed, joint_to_mixed};
use crate::params::Params;
use crate::real::{all_bounded, Real};
use crate::state::{CartesianState, JointState, MixedState};
use crate::vec3::V3;

/// Parameter-only coefficients of the shared Lagrangian form, prepared once.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Coeffs<T> {
    /// Translational mass `m_x`.
    pub mx: T,
    /// `g m_z`: weight of what the platform carries.
    pub gmz: T,
    /// Joint inertia `J`.
    pub j: T,
    /// Coupling `c` between joint rates and platform velocity (0 for M_s).
    pub c: T,
    /// `g K`: gravity moment coefficient of an arm.
    pub gk: T,
    /// `l1`.
    pub l1: T,
    /// Shrunk radius `r = r_f - r_e`.
    pub r: T,
    /// `l2^2`.
    pub l2sq: T,
    /// Largest accepted `|F_i|`.
    pub tol_residual: T,
    /// Smallest accepted `|det D|`.
    pub tol_det: T,
    /// Viscous friction per joint.
    pub fv: [T; 3],
    /// Coulomb friction per joint.
    pub fc: [T; 3],
}

impl<T: Real> Coeffs<T> {
    /// Coefficients from the model's masses and inertias and the geometry of
    /// `p` (computed in `T`, so that the counting scalar sees the prepare work).
    pub fn new(p: &Params, mx: T, mz: T, j: T, c: T, k: T) -> Self {
        let f = T::from_f64;
        let (l2, g) = (f(p.l2), f(p.g));
        Coeffs {
            mx,
            gmz: g * mz,
            j,
            c,
            gk: g * k,
            l1: f(p.l1),
            r: f(p.r_f) - f(p.r_e),
            l2sq: l2 * l2,
            tol_residual: consistency_tol::<T>() * l2 * l2,
            tol_det: singular_tol::<T>() * l2 * l2 * l2,
            fv: p.fv().map(f),
            fc: p.fc().map(f),
        }
    }
}

/// A hand-derived model: `COUPLED` is true for M_f (the `c` terms exist) and
/// false for M_s. Use the aliases [`super::Full`] and [`super::Simplified`].
#[derive(Clone, Copy, Debug)]
pub struct HandDerived<T, const COUPLED: bool> {
    pub(crate) params: Params,
    pub(crate) k: Coeffs<T>,
}

impl<T: Real, const COUPLED: bool> HandDerived<T, COUPLED> {
    /// The parameters the model was prepared for.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Mixed-form torques without the input prologue (finiteness and
    /// constraint consistency); singular poses are still reported. This is the
    /// per-evaluation work the operation-count benchmark measures.
    pub fn tau_mixed_trusted(&self, s: &MixedState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error> {
        self.eval::<false>(s, h_ext)
    }

    fn eval<const CHECK: bool>(&self, st: &MixedState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error> {
        let k = &self.k;
        let half = T::from_f64(0.5);
        let h3 = T::from_f64(SQRT3_2);
        let [x, y, z] = st.x;
        let [xdd, ydd, zdd] = st.xdd;
        let (th, thd, thdd) = (st.th, st.thd, st.thdd);
        let s = th.map(T::sin);
        let c = th.map(T::cos);

        // Radial coordinates X_i = x . e_r,i, with e_r = (1, 0), (-1/2, +-sqrt3/2).
        let (hx, hy) = (half * x, h3 * y);
        let xr = [x, hy - hx, -(hx + hy)];

        // d_i = x - j'_i, j'_i = rho_i e_r,i - l1 s_i e_z, rho_i = r + l1 c_i.
        let rho = [0, 1, 2].map(|i| k.r + k.l1 * c[i]);
        let (hr2, kr2) = (half * rho[1], h3 * rho[1]);
        let (hr3, kr3) = (half * rho[2], h3 * rho[2]);
        let d = [
            V3::new(x - rho[0], y, z + k.l1 * s[0]),
            V3::new(x + hr2, y - kr2, z + k.l1 * s[1]),
            V3::new(x + hr3, y + kr3, z + k.l1 * s[2]),
        ];
        if CHECK {
            for (i, di) in d.iter().enumerate() {
                let f = di.norm2() - k.l2sq;
                if !(f.abs() <= k.tol_residual) {
                    return Err(Error::Inconsistent { arm: i as u8 + 1, residual: f.to_f64() });
                }
            }
        }

        // Adjugate rows and determinant of D.
        let cr = [d[1].cross(d[2]), d[2].cross(d[0]), d[0].cross(d[1])];
        let det = d[0].dot(cr[0]);
        if !(det.abs() > k.tol_det) {
            return Err(Error::Singular);
        }

        // f = E_x - h_ext.
        let mut f = V3::new(k.mx * xdd, k.mx * ydd, k.mx * zdd + k.gmz);
        if COUPLED {
            let thd2 = thd.map(|v| v * v);
            let a = [0, 1, 2].map(|i| thdd[i] * s[i] + thd2[i] * c[i]);
            let b = [0, 1, 2].map(|i| thd2[i] * s[i] - thdd[i] * c[i]);
            // sum_i a_i e_r,i and sum_i b_i.
            let ax = a[0] - half * (a[1] + a[2]);
            let ay = h3 * (a[1] - a[2]);
            let bz = b[0] + b[1] + b[2];
            f = V3::new(f.x - k.c * ax, f.y - k.c * ay, f.z + k.c * bz);
        }
        if let Some(h) = h_ext {
            f = f - V3::from_array(h);
        }

        // l1 mu_i = l1 (f . adj_i) / det; l1 folded into the one division.
        let l1_over_det = k.l1 / det;
        let mut tau = [T::zero(); 3];
        let xddr = if COUPLED {
            let (hxdd, hydd) = (half * xdd, h3 * ydd);
            [xdd, hydd - hxdd, -(hxdd + hydd)]
        } else {
            [T::zero(); 3]
        };
        for i in 0..3 {
            let mut e_th = k.j * thdd[i] - k.gk * c[i];
            if COUPLED {
                e_th = e_th - k.c * (s[i] * xddr[i] + c[i] * zdd);
            }
            let q = s[i] * (xr[i] - k.r) + c[i] * z;
            // Joint friction acts at the motor, outside the Lagrangian.
            let friction = k.fv[i] * thd[i] + k.fc[i] * thd[i].sign();
            tau[i] = e_th - q * (f.dot(cr[i]) * l1_over_det) + friction;
        }
        // A finite input can still overflow (a rate of 1e300): refused, as
        // the generated code refuses it, never returned as a torque.
        if !crate::real::all_finite(&tau) {
            return Err(Error::InvalidInput);
        }
        Ok(tau)
    }
}

impl<T: Real, const COUPLED: bool> InverseDynamics<T> for HandDerived<T, COUPLED> {
    // Every input within INPUT_BOUND, as the generated code checks them:
    // the two implementations refuse the same rows (a finite 1e300 would
    // otherwise give a finite but meaningless torque here).
    fn tau_mixed_ext(&self, s: &MixedState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error> {
        if !s.is_bounded() || !h_ext.is_none_or(|h| all_bounded(&h)) {
            return Err(Error::InvalidInput);
        }
        self.eval::<true>(s, h_ext)
    }

    fn tau_joint_ext(&self, s: &JointState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error> {
        if !s.is_bounded() || !h_ext.is_none_or(|h| all_bounded(&h)) {
            return Err(Error::InvalidInput);
        }
        self.eval::<false>(&joint_to_mixed(&self.params, s)?, h_ext)
    }

    fn tau_cartesian_ext(&self, s: &CartesianState<T>, h_ext: Option<[T; 3]>) -> Result<[T; 3], Error> {
        if !s.is_bounded() || !h_ext.is_none_or(|h| all_bounded(&h)) {
            return Err(Error::InvalidInput);
        }
        self.eval::<false>(&cartesian_to_mixed(&self.params, s)?, h_ext)
    }
}
