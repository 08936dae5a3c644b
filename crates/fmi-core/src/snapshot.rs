//! A saved FMU state (GetFMUstate) and its versioned byte form
//! (SerializeFMUstate / DeSerializeFMUstate): the layer's values and state
//! machine around the model's own bytes. Decoding hostile bytes fails with a sentence,
//! never a panic, and never yields values a Set call could not have stored.

use crate::codec::{Reader, Writer, fnv1a};
use crate::description::{BaseType, Causality};
use crate::instance::{CallResult, MachineState, Standard, check_range};
use crate::model::Model;
use crate::values::Values;
use std::ffi::CString;

use MachineState as S;

/// A saved FMU state: everything that evolves, nothing that identifies
/// the instance (name, logger).
#[derive(Clone)]
pub struct Snapshot<M: Model> {
    /// Guards SetFMUstate against a pointer that a different model handed out.
    pub(crate) tag: u64,
    pub(crate) machine: MachineState,
    pub(crate) time_s: f64,
    pub(crate) stop_time_s: Option<f64>,
    pub(crate) values: Values,
    pub(crate) model: M,
}

const STATE_FORMAT_VERSION: u32 = 1;

pub(crate) fn guid_tag<M: Model>() -> u64 {
    fnv1a(M::INFO.guid.as_bytes())
}

/// A value store read from bytes must hold what a Set call could have put there: finite
/// Reals, Reals and Integers inside their XML bounds (inputs excepted where the model
/// accepts invalid inputs).
fn check_decoded_values<M: Model>(values: &Values) -> CallResult {
    let lenient = M::accepts_invalid_inputs(values);
    for v in M::INFO.variables {
        if lenient && v.causality == Causality::Input {
            continue;
        }
        let x = match v.base_type {
            BaseType::Real => values.real[v.index],
            BaseType::Integer => f64::from(values.integer[v.index]),
            _ => continue,
        };
        if !x.is_finite() {
            return Err(format!(
                "the serialized FMU state holds {} = {x}, which is not finite",
                v.name
            ));
        }
        check_range(v, x).map_err(|e| format!("the serialized FMU state is invalid: {e}"))?;
    }
    Ok(())
}

impl<M: Model> Snapshot<M> {
    /// The versioned byte form of a serialized FMU state: the standard's magic, format
    /// version, GUID fingerprint, payload length, payload, payload checksum;
    /// the payload ends with the model's layout version (`Model::STATE_LAYOUT`) and bytes.
    pub fn to_bytes(&self, standard: &Standard) -> Vec<u8> {
        let mut payload = Vec::new();
        let mut w = Writer(&mut payload);
        w.u8(self.machine.code());
        w.f64(self.time_s);
        w.u8(u8::from(self.stop_time_s.is_some()));
        w.f64(self.stop_time_s.unwrap_or(0.0));
        w.u32(self.values.real.len() as u32);
        self.values.real.iter().for_each(|&x| w.f64(x));
        w.u32(self.values.integer.len() as u32);
        self.values.integer.iter().for_each(|&x| w.i32(x));
        w.u32(self.values.boolean.len() as u32);
        self.values.boolean.iter().for_each(|&x| w.u8(u8::from(x)));
        w.u32(self.values.string.len() as u32);
        self.values.string.iter().for_each(|s| w.bytes(s.as_bytes()));
        let mut model = Vec::new();
        self.model.serialize(&mut model);
        w.u32(M::STATE_LAYOUT);
        w.bytes(&model);

        let mut out = Vec::with_capacity(payload.len() + 36);
        out.extend_from_slice(standard.state_magic);
        let mut w = Writer(&mut out);
        w.u32(STATE_FORMAT_VERSION);
        w.u64(guid_tag::<M>());
        w.bytes(&payload);
        w.u64(fnv1a(&payload));
        out
    }

    pub fn from_bytes(standard: &Standard, bytes: &[u8]) -> CallResult<Self> {
        let mut r = Reader::new(bytes);
        let magic = standard.state_magic;
        if r.take(magic.len()).ok() != Some(magic.as_slice()) {
            return Err(format!(
                "the bytes are not a serialized {} FMU state (wrong magic)",
                standard.prefix
            ));
        }
        let version = r.u32()?;
        if version != STATE_FORMAT_VERSION {
            return Err(format!(
                "serialized FMU state format version {version} is not supported (expected {STATE_FORMAT_VERSION})"
            ));
        }
        if r.u64()? != guid_tag::<M>() {
            return Err(format!(
                "the serialized FMU state belongs to a different FMU (not {})",
                M::INFO.guid
            ));
        }
        let payload = r.bytes()?;
        if r.u64()? != fnv1a(payload) {
            return Err("the serialized FMU state is corrupted (checksum mismatch)".into());
        }
        r.finish()?;

        let info = M::INFO;
        let mut r = Reader::new(payload);
        // GetFMUstate is refused in the fatal state, so no genuine state holds it; a
        // forged one must not be able to make the instance unusable.
        let machine = MachineState::from_code(r.u8()?)
            .filter(|&m| m != S::Fatal)
            .ok_or("invalid machine state code")?;
        let time_s = r.f64()?;
        let has_stop = r.u8()? != 0;
        let stop = r.f64()?;
        let count = |r: &mut Reader, expected: usize, what: &str| -> CallResult {
            let n = r.u32()? as usize;
            if n == expected {
                Ok(())
            } else {
                Err(format!("the state holds {n} {what} values, the model has {expected}"))
            }
        };
        count(&mut r, info.n_reals, "Real")?;
        let real = (0..info.n_reals).map(|_| r.f64()).collect::<CallResult<Vec<_>>>()?;
        count(&mut r, info.n_integers, "Integer")?;
        let integer = (0..info.n_integers).map(|_| r.i32()).collect::<CallResult<Vec<_>>>()?;
        count(&mut r, info.n_booleans, "Boolean")?;
        let boolean = (0..info.n_booleans)
            .map(|_| r.u8().map(|b| b != 0))
            .collect::<CallResult<Vec<_>>>()?;
        count(&mut r, info.n_strings, "String")?;
        let string = (0..info.n_strings)
            .map(|_| {
                r.bytes()
                    .and_then(|b| CString::new(b).map_err(|_| "a String value holds a NUL byte".to_string()))
            })
            .collect::<CallResult<Vec<_>>>()?;
        let values = Values {
            real,
            integer,
            boolean,
            string,
        };
        check_decoded_values::<M>(&values)?;
        let layout = r.u32()?;
        if layout != M::STATE_LAYOUT {
            return Err(format!(
                "the serialized FMU state holds model state layout {layout}; this build of {} reads layout {}",
                M::INFO.model_identifier,
                M::STATE_LAYOUT
            ));
        }
        let model = M::deserialize(&values, r.bytes()?)?;
        r.finish()?;
        Ok(Snapshot {
            tag: guid_tag::<M>(),
            machine,
            time_s,
            stop_time_s: has_stop.then_some(stop),
            values,
            model,
        })
    }
}
