//! The emitted C of `generated/c` as the benchmarks call it: compiled by
//! build.rs (`c-bench` feature, `-O2`) into `libdelta_c`, with the prepared
//! coefficients in a buffer large enough for every model.

// Each benchmark uses part of it.
#![allow(dead_code)]

use delta_runtime::{MixedState, Params};

/// Room for the largest coefficient array of the emitted C (checked below).
pub const COEFFS: usize = 4096;

#[repr(C)]
pub struct CParams([f64; 21]);

#[repr(C, align(16))]
pub struct CCoeffs([f64; COEFFS]);

pub type Prepare = unsafe extern "C" fn(*const CParams, *mut CCoeffs) -> i32;
pub type Tau = unsafe extern "C" fn(
    *const CCoeffs,
    *const f64,
    *const f64,
    *const f64,
    *const f64,
    *const f64,
    *const f64,
    *mut f64,
) -> i32;

/// The mixed entry points of the three models, one signature.
macro_rules! tau_mixed {
    ($($name:ident),*) => {
        // Built by build.rs (cc) from generated/c; the search path comes from the build script.
        #[link(name = "delta_c", kind = "static")]
        unsafe extern "C" {
            $(
                pub fn $name(
                    k: *const CCoeffs,
                    x: *const f64,
                    xd: *const f64,
                    xdd: *const f64,
                    th: *const f64,
                    thd: *const f64,
                    thdd: *const f64,
                    tau: *mut f64,
                ) -> i32;
            )*
        }
    };
}

tau_mixed!(delta_s_tau_mixed, delta_f_tau_mixed, delta_fp_tau_mixed);

#[link(name = "delta_c", kind = "static")]
unsafe extern "C" {
    /// One pass of `delta_f_tau_mixed` over `n` states in C (benches/c/pass.c).
    pub fn delta_bench_f_mixed_pass(k: *const CCoeffs, st: *const [f64; 18], n: i32, failed: *mut i32) -> f64;
    pub fn delta_s_prepare(p: *const CParams, k: *mut CCoeffs) -> i32;
    pub fn delta_f_prepare(p: *const CParams, k: *mut CCoeffs) -> i32;
    pub fn delta_fp_prepare(p: *const CParams, k: *mut CCoeffs) -> i32;
}

/// A C model: prepared coefficients and its torque function.
pub struct CModel {
    k: Box<CCoeffs>,
    tau: Tau,
}

impl CModel {
    pub fn new(p: &Params, prepare: Prepare, tau: Tau) -> Self {
        let mut k = Box::new(CCoeffs([0.0; COEFFS]));
        let cp = CParams(p.fields().map(|f| f.1));
        // SAFETY: both pointers are valid; the coefficient buffer is larger
        // than any model's (build.rs refuses headers with more than COEFFS).
        let status = unsafe { prepare(&cp, &mut *k) };
        assert_eq!(status, 0, "C prepare failed");
        CModel { k, tau }
    }

    /// The prepared coefficients, for the C pass loop.
    pub fn coeffs(&self) -> *const CCoeffs {
        &*self.k
    }

    /// The status and the torques, as a C caller receives them.
    pub fn eval(&self, s: &MixedState<f64>) -> (i32, [f64; 3]) {
        let mut out = [0.0; 3];
        // SAFETY: every pointer refers to a live array of three doubles.
        let status = unsafe {
            (self.tau)(
                &*self.k,
                s.x.as_ptr(),
                s.xd.as_ptr(),
                s.xdd.as_ptr(),
                s.th.as_ptr(),
                s.thd.as_ptr(),
                s.thdd.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        (status, out)
    }
}
