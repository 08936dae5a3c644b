//! The value store: every variable of a model, by base type, at the position the generated
//! code names. The layer reads and writes it for the importer's get and set calls; the model reads its inputs
//! and parameters from it and writes its outputs into it.

use crate::description::{BaseType, ModelInfo, Start};
use std::ffi::CString;

#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    pub string: Vec<CString>,
}

impl Values {
    /// All variables at their XML start values (0 / false / "" where the XML has none).
    pub fn from_starts(info: &ModelInfo) -> Self {
        let mut values = Values {
            real: vec![0.0; info.n_reals],
            integer: vec![0; info.n_integers],
            boolean: vec![false; info.n_booleans],
            string: vec![CString::default(); info.n_strings],
        };
        for v in info.variables {
            match (v.base_type, v.start) {
                (BaseType::Real, Start::Real(x)) => values.real[v.index] = x,
                (BaseType::Integer, Start::Integer(x)) => values.integer[v.index] = x,
                (BaseType::Boolean, Start::Boolean(x)) => values.boolean[v.index] = x,
                (BaseType::String, Start::String(s)) => {
                    // The build step rejects start strings with NUL bytes.
                    values.string[v.index] = CString::new(s).unwrap_or_default()
                }
                _ => {}
            }
        }
        values
    }
}
