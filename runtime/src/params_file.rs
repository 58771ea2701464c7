//! The parameter-file form of [`Params`] (serde): the keys, optional ones
//! and defaults of docs/model.md section 2, read from the parameter table
//! ([`PARAMS`]), with the joint friction as two arrays `fv = [..]`,
//! `fc = [..]`.

use crate::params::{FileDefault, Param, Params, PARAMS, PARAM_COUNT};
use core::fmt;
use serde::de::{self, Deserialize, Deserializer, MapAccess, Visitor};

/// Parameters as written in a file: the keys of docs/model.md section 2
/// spelled exactly as there, each at most once; those with a default
/// ([`FileDefault`]) may be left out. An unknown key, a missing required key
/// or a value of the wrong shape is a deserializer error that names the key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamsFile {
    given: [Option<f64>; PARAM_COUNT],
}

impl ParamsFile {
    /// The value the file gives `p`, if it gives one.
    pub fn given(&self, p: Param) -> Option<f64> {
        self.given[p.index()]
    }
}

impl From<ParamsFile> for Params {
    /// The file's values, and the table's default for each it leaves out
    /// (the required ones are all there: the deserializer makes sure).
    fn from(f: ParamsFile) -> Self {
        let mut p = Params::from_values(f.given.map(|v| v.unwrap_or(0.0)));
        for id in Param::ALL {
            if f.given(id).is_none() {
                p.set(id, p.file_default(id).unwrap_or(0.0));
            }
        }
        p
    }
}

/// How many keys a file may have: one per parameter, but one per array
/// for the per-joint ones.
const FILE_KEY_COUNT: usize = {
    let mut n = 0;
    let mut k = 0;
    while k < PARAM_COUNT {
        if !matches!(PARAMS[k].default, FileDefault::Joint(_, i) if i > 0) {
            n += 1;
        }
        k += 1;
    }
    n
};

/// The keys a file may have, in table order (for the unknown-key message).
const FILE_KEYS: [&str; FILE_KEY_COUNT] = {
    let mut keys = [""; FILE_KEY_COUNT];
    let (mut n, mut k) = (0, 0);
    while k < PARAM_COUNT {
        match PARAMS[k].default {
            FileDefault::Joint(key, 0) => {
                keys[n] = key;
                n += 1;
            }
            FileDefault::Joint(..) => {}
            _ => {
                keys[n] = PARAMS[k].name;
                n += 1;
            }
        }
        k += 1;
    }
    keys
};

/// One key of a file: a parameter's, or a per-joint array's (by the array's
/// first parameter).
enum Key {
    One(Param),
    Joint(Param),
}

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct KeyVisitor;
        impl Visitor<'_> for KeyVisitor {
            type Value = Key;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a parameter name")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Key, E> {
                for spec in &PARAMS {
                    match spec.default {
                        FileDefault::Joint(key, 0) if key == v => return Ok(Key::Joint(spec.id)),
                        FileDefault::Joint(..) => {}
                        _ if spec.name == v => return Ok(Key::One(spec.id)),
                        _ => {}
                    }
                }
                Err(E::unknown_field(v, &FILE_KEYS))
            }
        }
        d.deserialize_identifier(KeyVisitor)
    }
}

impl<'de> Deserialize<'de> for ParamsFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct FileVisitor;
        impl<'de> Visitor<'de> for FileVisitor {
            type Value = ParamsFile;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a table of robot parameters")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ParamsFile, A::Error> {
                let mut given = [None; PARAM_COUNT];
                while let Some(key) = map.next_key::<Key>()? {
                    let (first, values): (Param, &[f64]) = match key {
                        Key::One(p) => (p, &[map.next_value::<f64>()?]),
                        Key::Joint(p) => (p, &map.next_value::<[f64; 3]>()?),
                    };
                    if given[first.index()].is_some() {
                        let name = match first.spec().default {
                            FileDefault::Joint(key, _) => key,
                            _ => first.name(),
                        };
                        return Err(de::Error::duplicate_field(name));
                    }
                    for (k, &v) in values.iter().enumerate() {
                        given[first.index() + k] = Some(v);
                    }
                }
                if let Some(missing) =
                    PARAMS.iter().find(|s| s.default == FileDefault::Required && given[s.id.index()].is_none())
                {
                    return Err(de::Error::missing_field(missing.name));
                }
                Ok(ParamsFile { given })
            }
        }
        d.deserialize_map(FileVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_the_names_and_one_per_array() {
        assert_eq!(FILE_KEYS.len(), PARAM_COUNT - 4);
        assert_eq!(FILE_KEYS[..3], ["r_f", "r_e", "l1"]);
        assert_eq!(FILE_KEYS[FILE_KEY_COUNT - 2..], ["fv", "fc"]);
    }
}
