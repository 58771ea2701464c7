//! The parameter-file form of [`Params`] (serde), with docs/model.md's keys and
//! defaults, and the joint friction as two arrays `fv = [..]`, `fc = [..]`.

use crate::params::Params;
use serde::Deserialize;

/// Parameters as written in a file: the keys of docs/model.md section 2 spelled
/// exactly as there; `I2`, `I3`, `kr`, `m_p` and `g` are optional. Unknown keys
/// are rejected by the deserializer, which names them.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsFile {
    /// See [`Params::r_f`].
    pub r_f: f64,
    /// See [`Params::r_e`].
    pub r_e: f64,
    /// See [`Params::l1`].
    pub l1: f64,
    /// See [`Params::l2`].
    pub l2: f64,
    /// See [`Params::a1`].
    pub a1: f64,
    /// See [`Params::a2`].
    pub a2: f64,
    /// See [`Params::m0`].
    pub m0: f64,
    /// See [`Params::m1`].
    pub m1: f64,
    /// See [`Params::m2`].
    pub m2: f64,
    /// See [`Params::i1`].
    #[serde(rename = "I1")]
    pub i1: f64,
    /// See [`Params::i2`]; `m2 l2^2 / 12` when absent.
    #[serde(rename = "I2", default)]
    pub i2: Option<f64>,
    /// See [`Params::i3`]; 0 when absent.
    #[serde(rename = "I3", default)]
    pub i3: Option<f64>,
    /// See [`Params::kr`]; 1 when absent.
    #[serde(default)]
    pub kr: Option<f64>,
    /// See [`Params::m_p`]; 0 when absent.
    #[serde(default)]
    pub m_p: Option<f64>,
    /// See [`Params::g`]; 9.81 when absent.
    #[serde(default)]
    pub g: Option<f64>,
    /// Viscous friction per joint, `[fv1, fv2, fv3]` (see [`Params::fv1`]); zero when absent.
    #[serde(default)]
    pub fv: Option<[f64; 3]>,
    /// Coulomb friction per joint, `[fc1, fc2, fc3]` (see [`Params::fc1`]); zero when absent.
    #[serde(default)]
    pub fc: Option<[f64; 3]>,
}

impl From<ParamsFile> for Params {
    fn from(f: ParamsFile) -> Self {
        Params {
            r_f: f.r_f,
            r_e: f.r_e,
            l1: f.l1,
            l2: f.l2,
            a1: f.a1,
            a2: f.a2,
            m0: f.m0,
            m1: f.m1,
            m2: f.m2,
            i1: f.i1,
            i2: f.i2.unwrap_or_else(|| Params::rod_inertia(f.m2, f.l2)),
            i3: f.i3.unwrap_or(0.0),
            kr: f.kr.unwrap_or(1.0),
            m_p: f.m_p.unwrap_or(0.0),
            g: f.g.unwrap_or(9.81),
            // The friction fields, set just below from the file's arrays.
            ..Params::d3_1200()
        }
        .with_friction(f.fv.unwrap_or_default(), f.fc.unwrap_or_default())
    }
}
