//! The runtime reproduces the independent rigid-body reference (Pinocchio)
//! and reports its unreachable poses as unreachable.

use crate::common;

use crate::common::assert_close;
use delta_runtime::kinematics::{forward_kinematics, inverse_kinematics};
use delta_runtime::{CartesianState, Error, Full, InverseDynamics, JointState, Simplified};

#[test]
fn runtime_matches_every_reachable_reference_vector() {
    let vectors = common::vectors::load();
    let mut checked = 0;
    for v in &vectors {
        let Some(r) = &v.reachable else { continue };
        let s = Simplified::<f64>::new(&v.params).unwrap().tau_mixed_ext(&r.state, r.h_ext).unwrap();
        let f = Full::<f64>::new(&v.params).unwrap().tau_mixed_ext(&r.state, r.h_ext).unwrap();
        assert_close(&s, &r.tau_s, 1e-9, 1e-9, &format!("M_s vector {} ({})", v.id, v.kind));
        assert_close(&f, &r.tau_f, 1e-9, 1e-9, &format!("M_f vector {} ({})", v.id, v.kind));
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} reachable vectors");
}

#[test]
fn runtime_reports_every_unreachable_reference_vector() {
    let vectors = common::vectors::load();
    let mut checked = 0;
    for v in vectors.iter().filter(|v| v.reachable.is_none()) {
        let f = Full::<f64>::new(&v.params).unwrap();
        if let Some(x) = v.x {
            assert!(matches!(inverse_kinematics(&v.params, x), Err(Error::Unreachable { .. })), "vector {}", v.id);
            let cs = CartesianState { x, xd: [0.0; 3], xdd: [0.0; 3] };
            assert!(matches!(f.tau_cartesian(&cs), Err(Error::Unreachable { .. })), "vector {}", v.id);
        }
        if let Some(th) = v.th {
            assert_eq!(forward_kinematics(&v.params, th), Err(Error::Unreachable { arm: None }), "vector {}", v.id);
            let js = JointState { th, thd: [0.0; 3], thdd: [0.0; 3] };
            assert_eq!(f.tau_joint(&js), Err(Error::Unreachable { arm: None }), "vector {}", v.id);
        }
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} unreachable vectors");
}
