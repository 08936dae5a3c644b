//! Random sequences of FMI calls with random arguments, decoded from a byte string (the
//! fuzzer's input, or proptest's), run against one FMU with invariants checked after every
//! call. A violated invariant panics with the call trace; the FMU itself must never crash,
//! hang, return fmi2Fatal, fail without saying why, or hand back a non-finite Real.

use crate::session::{self, Session, Spec};
use fmi2::types::*;
use fmi2::{BaseType, LOG_CATEGORIES};
use fmi2_import::LoggerKind;
use fmi2_import::{Api, Vr};
use std::ffi::{CStr, CString};

/// A cursor over the input bytes; reads past the end give zeros.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, pos: 0 }
    }
    pub fn is_done(&self) -> bool {
        self.pos >= self.data.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }
    pub fn take(&mut self, n: usize) -> &'a [u8] {
        let start = self.pos.min(self.data.len());
        let end = (self.pos + n).min(self.data.len());
        self.pos += n;
        &self.data[start..end]
    }
}

const SPECIAL_REALS: [f64; 14] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN,
    1e300,
    -1e300,
    0.0,
    -0.0,
    5e-324,
    1.0,
    -1.0,
    1e6,
    -1e6,
];

const STEPS: [f64; 16] = [
    1e-3,
    1e-3,
    1e-2,
    5e-4,
    2.5e-4,
    0.1,
    1.0,
    1e-9,
    1e-300,
    0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    1e300,
    f64::MAX,
    7.3e-4,
];

struct Slot {
    state: Fmi2FmuState,
    /// All Reals (bits) when the state was taken, if they could be read then.
    reals: Option<Vec<u64>>,
    time_s: f64,
}

/// The interpreter of one program.
pub struct Runner<'a> {
    api: &'a Api,
    spec: &'a Spec,
    session: Option<Session<'a>>,
    slots: [Option<Slot>; 3],
    serialized: Vec<u8>,
    time_s: f64,
    /// Whether the FMU currently reports errors (fmi2SetDebugLogging can silence them).
    errors_reported: bool,
    logger: LoggerKind,
    all_reals: Vec<Vr>,
    trace: Vec<String>,
    stats: Stats,
}

/// What a program reached, to show that the programs exercise the FMU (a run that never
/// steps or restores would check little).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub calls: u64,
    pub errors: u64,
    pub steps_ok: u64,
    pub restores_compared: u64,
    pub deserialized_ok: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.calls += o.calls;
        self.errors += o.errors;
        self.steps_ok += o.steps_ok;
        self.restores_compared += o.restores_compared;
        self.deserialized_ok += o.deserialized_ok;
    }
}

impl<'a> Runner<'a> {
    pub fn new(api: &'a Api, spec: &'a Spec) -> Self {
        let all_reals = spec.info.reals.value_references.to_vec();
        Runner {
            api,
            spec,
            session: None,
            slots: [None, None, None],
            serialized: Vec::new(),
            time_s: 0.0,
            errors_reported: true,
            logger: LoggerKind::Recording,
            all_reals,
            trace: Vec::new(),
            stats: Stats::default(),
        }
    }

    fn fail(&self, what: &str) -> ! {
        let log = self.session.as_ref().map(|s| s.log()).unwrap_or_default();
        panic!(
            "invariant violated: {what}\ncalls:\n  {}\nlast log: {:?}",
            self.trace.join("\n  "),
            log.iter().rev().take(5).collect::<Vec<_>>()
        );
    }

    fn start(&mut self, b: &mut Bytes) {
        self.free_slots();
        self.session = None;
        self.logger = if b.u8().is_multiple_of(4) {
            LoggerKind::Null
        } else {
            LoggerKind::Recording
        };
        let logging_on = b.u8().is_multiple_of(2);
        let location = match b.u8() % 3 {
            0 => None,
            1 => Some("http://example.com/resources"),
            _ => Some("file:///tmp/does-not-exist/resources"),
        };
        self.trace.push(format!(
            "instantiate({:?}, loggingOn={logging_on}, {location:?})",
            self.logger
        ));
        self.session = session::instantiate_with(self.api, self.spec.guid(), "fuzz", self.logger, logging_on, location);
        if self.session.is_none() {
            self.fail("fmi2Instantiate with the right GUID returned NULL");
        }
        self.time_s = 0.0;
        self.errors_reported = true;
        // Most programs start initialized, or few would ever reach fmi2DoStep.
        if !b.u8().is_multiple_of(4) {
            let start = f64::from(b.u8() % 3);
            let s = self.session_mut();
            let ok = s.setup_experiment(start, None) == Fmi2Status::Ok
                && s.enter_initialization_mode() == Fmi2Status::Ok
                && s.exit_initialization_mode() == Fmi2Status::Ok;
            if !ok {
                self.fail("the standard initialization sequence failed");
            }
            self.time_s = start;
            self.trace.push(format!("initialized at t = {start}"));
        }
    }

    fn free_slots(&mut self) {
        for i in 0..self.slots.len() {
            if let Some(mut slot) = self.slots[i].take()
                && let Some(s) = &self.session
            {
                // SAFETY: the state came from this instance (or is NULL, which the FMU must accept) and is freed once.
                unsafe { (self.api.free_fmu_state)(s.component(), &mut slot.state) }.expect_known();
            }
        }
    }

    fn real(&self, b: &mut Bytes, vr: Vr) -> f64 {
        let var = self.spec.info.find(BaseType::Real, vr);
        match b.u8() % 8 {
            0 | 1 => SPECIAL_REALS[usize::from(b.u8()) % SPECIAL_REALS.len()],
            2 => f64::from_bits(b.u64()),
            3 => var.and_then(|v| v.min).map_or(0.0, |m| m - 1e-9),
            4 => var.and_then(|v| v.max).map_or(0.0, |m| m + 1e-9),
            _ => {
                let start = match var.map(|v| v.start) {
                    Some(fmi2::Start::Real(x)) => x,
                    _ => 0.0,
                };
                let scale = f64::from(b.u8()) / 255.0;
                start * (0.9 + 0.2 * scale) + (scale - 0.5) * 0.1
            }
        }
    }

    fn vr(&self, b: &mut Bytes, base: BaseType) -> Vr {
        let table = self.spec.info.table(base).value_references;
        match b.u8() % 8 {
            0 => b.u32(),
            1 => Vr::MAX,
            _ if table.is_empty() => b.u32(),
            k => table[(usize::from(k) * 37 + usize::from(b.u8())) % table.len()],
        }
    }

    /// Runs the program; panics on a violated invariant.
    pub fn run(mut self, data: &[u8]) -> Stats {
        let mut b = Bytes::new(data);
        self.start(&mut b);
        let mut ops = 0;
        while !b.is_done() && ops < 400 {
            ops += 1;
            self.op(&mut b);
        }
        self.free_slots();
        self.stats
    }

    fn op(&mut self, b: &mut Bytes) {
        let code = b.u8() % 24;
        let log_before = self.session.as_ref().map_or(0, |s| s.callbacks().len());
        let (name, status): (String, Fmi2Status) = match code {
            0..=3 => {
                let n = usize::from(b.u8() % 5);
                let vrs: Vec<Vr> = (0..n).map(|_| self.vr(b, BaseType::Real)).collect();
                let values: Vec<f64> = vrs.iter().map(|&vr| self.real(b, vr)).collect();
                let s = self.session_mut().set_real(&vrs, &values).expect_known();
                (format!("fmi2SetReal({vrs:?}, {values:?})"), s)
            }
            4 | 5 => {
                let all = b.u8().is_multiple_of(2);
                let vrs: Vec<Vr> = if all {
                    self.all_reals.clone()
                } else {
                    (0..usize::from(b.u8() % 4))
                        .map(|_| self.vr(b, BaseType::Real))
                        .collect()
                };
                let mut values = vec![0.0; vrs.len()];
                let s = self.session_mut().get_real(&vrs, &mut values).expect_known();
                // Inputs hold what the importer set (a model with a lenient input mode
                // may take NaN); everything the FMU computes must be finite.
                let computed_non_finite = vrs.iter().zip(&values).any(|(&vr, x)| {
                    let input = self
                        .spec
                        .info
                        .find(BaseType::Real, vr)
                        .is_some_and(|v| v.causality == fmi2::Causality::Input);
                    !input && !x.is_finite()
                });
                if s == Fmi2Status::Ok && computed_non_finite {
                    self.fail(&format!("fmi2GetReal({vrs:?}) returned fmi2OK with {values:?}"));
                }
                (format!("fmi2GetReal({} vrs)", vrs.len()), s)
            }
            6..=9 => {
                let h = match b.u8() % 4 {
                    0 => f64::from(b.u8()) * 1e-4 + 1e-5,
                    1 => STEPS[usize::from(b.u8()) % STEPS.len()],
                    _ => 1e-3,
                };
                let t = match b.u8() % 8 {
                    0 => self.time_s + 1e-3,
                    1 => f64::NAN,
                    2 => -1.0,
                    _ => self.time_s,
                };
                // the program may restore an earlier state at any point
                let s = self.session_mut().do_step_as(t, h, false).expect_known();
                if matches!(s, Fmi2Status::Ok | Fmi2Status::Warning) {
                    self.time_s = t + h;
                    self.stats.steps_ok += 1;
                }
                (format!("fmi2DoStep({t}, {h})"), s)
            }
            10 => {
                let i = usize::from(b.u8()) % self.slots.len();
                let mut state = self.slots[i].as_ref().map_or(std::ptr::null_mut(), |s| s.state);
                let c = self.session_mut().component();
                // SAFETY: `state` is a valid out-pointer; the FMU must refuse a call in the wrong state itself.
                let s = unsafe { (self.api.get_fmu_state)(c, &mut state) }.expect_known();
                if s == Fmi2Status::Ok {
                    let mut reals = vec![0.0; self.all_reals.len()];
                    let all = self.all_reals.clone();
                    let readable = self.session_mut().get_real(&all, &mut reals) == Fmi2Status::Ok;
                    self.session_mut().callbacks().clear();
                    let bits = readable.then(|| reals.iter().map(|x| x.to_bits()).collect());
                    self.slots[i] = Some(Slot {
                        state,
                        reals: bits,
                        time_s: self.time_s,
                    });
                }
                (format!("fmi2GetFMUstate(slot {i})"), s)
            }
            11 => {
                let i = usize::from(b.u8()) % self.slots.len();
                let c = self.session_mut().component();
                let state = self.slots[i].as_ref().map_or(std::ptr::null_mut(), |s| s.state);
                // SAFETY: the state is one this instance made (or NULL, which the FMU must refuse).
                let s = unsafe { (self.api.set_fmu_state)(c, state) }.expect_known();
                if s == Fmi2Status::Ok
                    && let Some(slot) = &self.slots[i]
                {
                    self.time_s = slot.time_s;
                    if let Some(expected) = slot.reals.clone() {
                        let mut reals = vec![0.0; self.all_reals.len()];
                        let all = self.all_reals.clone();
                        if self.session_mut().get_real(&all, &mut reals) != Fmi2Status::Ok {
                            self.fail("fmi2GetReal fails after restoring a state in which it worked");
                        }
                        let bits: Vec<u64> = reals.iter().map(|x| x.to_bits()).collect();
                        if bits != expected {
                            self.fail("fmi2SetFMUstate did not restore the Real values bit for bit");
                        }
                        self.stats.restores_compared += 1;
                    }
                }
                (format!("fmi2SetFMUstate(slot {i})"), s)
            }
            12 => {
                let i = usize::from(b.u8()) % self.slots.len();
                let c = self.session_mut().component();
                let mut state = self.slots[i].take().map_or(std::ptr::null_mut(), |s| s.state);
                // SAFETY: the state came from this instance (or is NULL, which the FMU must accept) and is freed once.
                let s = unsafe { (self.api.free_fmu_state)(c, &mut state) }.expect_known();
                if !state.is_null() {
                    self.fail("fmi2FreeFMUstate did not set the pointer to NULL");
                }
                (format!("fmi2FreeFMUstate(slot {i})"), s)
            }
            13 => {
                let i = usize::from(b.u8()) % self.slots.len();
                let c = self.session_mut().component();
                let state = self.slots[i].as_ref().map_or(std::ptr::null_mut(), |s| s.state);
                let mut size = 0usize;
                // SAFETY: the state came from this instance (or is NULL, which the FMU must refuse); `size` is a valid out-pointer.
                let mut s = unsafe { (self.api.serialized_fmu_state_size)(c, state, &mut size) }.expect_known();
                if s == Fmi2Status::Ok {
                    let mut bytes = vec![0u8; size];
                    // SAFETY: the buffer holds the `size` bytes the FMU asked for.
                    s = unsafe { (self.api.serialize_fmu_state)(c, state, bytes.as_mut_ptr().cast(), size) }
                        .expect_known();
                    if s == Fmi2Status::Ok {
                        self.serialized = bytes;
                    }
                }
                (format!("fmi2SerializeFMUstate(slot {i})"), s)
            }
            14 => {
                // Deserialize the last serialized bytes, maybe damaged, into a slot.
                let i = usize::from(b.u8()) % self.slots.len();
                let mut bytes = self.serialized.clone();
                match b.u8() % 4 {
                    0 if !bytes.is_empty() => {
                        let at = b.u32() as usize % bytes.len();
                        bytes[at] ^= b.u8() | 1;
                    }
                    1 => bytes.truncate(b.u32() as usize % (bytes.len() + 1)),
                    2 => {
                        let n = usize::from(b.u8());
                        bytes = b.take(n).to_vec();
                    }
                    _ => {}
                }
                let intact = bytes == self.serialized && !bytes.is_empty();
                let c = self.session_mut().component();
                let mut state = self.slots[i].as_ref().map_or(std::ptr::null_mut(), |s| s.state);
                // SAFETY: the bytes (valid or damaged, which the FMU must refuse) are readable for their length; `state` is NULL or a state of this instance, which the FMU may overwrite.
                let s = unsafe { (self.api.de_serialize_fmu_state)(c, bytes.as_ptr().cast(), bytes.len(), &mut state) }
                    .expect_known();
                if s == Fmi2Status::Ok {
                    self.stats.deserialized_ok += 1;
                    // A fresh state (or the slot's, overwritten): its Reals are unknown here.
                    self.slots[i] = Some(Slot {
                        state,
                        reals: None,
                        time_s: f64::NAN,
                    });
                    // Bytes that deserialize serialize back to themselves.
                    let mut size = 0usize;
                    // SAFETY: the state came from this instance; `size` is a valid out-pointer.
                    unsafe { (self.api.serialized_fmu_state_size)(c, state, &mut size) }.expect_known();
                    let mut again = vec![0u8; size];
                    // SAFETY: the buffer holds the `size` bytes the FMU asked for.
                    unsafe { (self.api.serialize_fmu_state)(c, state, again.as_mut_ptr().cast(), size) }.expect_known();
                    if again != bytes {
                        self.fail("a deserialized state does not serialize back to the same bytes");
                    }
                } else if intact {
                    self.fail("fmi2DeSerializeFMUstate rejected bytes that fmi2SerializeFMUstate wrote");
                }
                (
                    format!("fmi2DeSerializeFMUstate({} bytes, intact {intact})", bytes.len()),
                    s,
                )
            }
            15 => {
                let s = self.session_mut().reset().expect_known();
                if s == Fmi2Status::Ok {
                    self.time_s = 0.0;
                    self.errors_reported = true;
                }
                ("fmi2Reset".into(), s)
            }
            16 => ("fmi2Terminate".into(), self.session_mut().terminate().expect_known()),
            17 => {
                let start = match b.u8() % 4 {
                    0 => f64::NAN,
                    1 => -1.0,
                    2 => 1e300,
                    _ => 0.0,
                };
                let stop = match b.u8() % 3 {
                    0 => None,
                    1 => Some(start + 10.0),
                    _ => Some(start - 1.0),
                };
                let s = self.session_mut().setup_experiment(start, stop).expect_known();
                if s == Fmi2Status::Ok {
                    self.time_s = start;
                }
                (format!("fmi2SetupExperiment({start}, {stop:?})"), s)
            }
            18 => (
                "fmi2EnterInitializationMode".into(),
                self.session_mut().enter_initialization_mode().expect_known(),
            ),
            19 => (
                "fmi2ExitInitializationMode".into(),
                self.session_mut().exit_initialization_mode().expect_known(),
            ),
            20 => {
                let base = [BaseType::Integer, BaseType::Boolean, BaseType::String][usize::from(b.u8() % 3)];
                let n = usize::from(b.u8() % 3);
                let vrs: Vec<Vr> = (0..n).map(|_| self.vr(b, base)).collect();
                let set = b.u8().is_multiple_of(2);
                let c = self.session_mut().component();
                let s = match (base, set) {
                    (BaseType::String, true) => {
                        let owned: Vec<CString> = (0..n)
                            .map(|_| CString::new(format!("s{}", b.u8())).unwrap_or_default())
                            .collect();
                        let ptrs: Vec<Fmi2String> = owned.iter().map(|s| s.as_ptr()).collect();
                        // SAFETY: `vrs` and `ptrs` hold `n` elements, each string NUL-terminated and alive for the call.
                        unsafe { (self.api.set_string)(c, vrs.as_ptr(), n, ptrs.as_ptr()) }.expect_known()
                    }
                    (BaseType::String, false) => {
                        let mut out = vec![std::ptr::null(); n];
                        // SAFETY: `vrs` and `out` hold the number of elements passed; the FMU writes only `out`.
                        let s = unsafe { (self.api.get_string)(c, vrs.as_ptr(), n, out.as_mut_ptr()) }.expect_known();
                        if s == Fmi2Status::Ok {
                            for p in out {
                                if p.is_null() {
                                    self.fail("fmi2GetString returned fmi2OK with a NULL string");
                                }
                                // SAFETY: the FMU returned fmi2OK, so the pointer is a NUL-terminated string it owns until the next call.
                                let _ = unsafe { CStr::from_ptr(p) }.to_bytes().len();
                            }
                        }
                        s
                    }
                    (_, true) => {
                        let values: Vec<i32> = (0..n).map(|_| b.u32() as i32 % 8).collect();
                        if base == BaseType::Integer {
                            // SAFETY: `vrs` and `values` hold `n` elements.
                            unsafe { (self.api.set_integer)(c, vrs.as_ptr(), n, values.as_ptr()) }.expect_known()
                        } else {
                            // SAFETY: `vrs` and `values` hold `n` elements.
                            unsafe { (self.api.set_boolean)(c, vrs.as_ptr(), n, values.as_ptr()) }.expect_known()
                        }
                    }
                    (_, false) => {
                        let mut values = vec![0; n];
                        if base == BaseType::Integer {
                            // SAFETY: `vrs` and `values` hold `n` elements; the FMU writes only `values`.
                            unsafe { (self.api.get_integer)(c, vrs.as_ptr(), n, values.as_mut_ptr()) }.expect_known()
                        } else {
                            // SAFETY: `vrs` and `values` hold `n` elements; the FMU writes only `values`.
                            unsafe { (self.api.get_boolean)(c, vrs.as_ptr(), n, values.as_mut_ptr()) }.expect_known()
                        }
                    }
                };
                (format!("{} {base:?} {vrs:?}", if set { "set" } else { "get" }), s)
            }
            21 => {
                let on = b.u8().is_multiple_of(2);
                let n = usize::from(b.u8() % 4);
                let names: Vec<&str> = (0..n)
                    .map(|_| {
                        let k = usize::from(b.u8()) % (LOG_CATEGORIES.len() + 1);
                        LOG_CATEGORIES.get(k).map_or("noSuchCategory", |c| c.0)
                    })
                    .collect();
                let s = self.session_mut().set_debug_logging(on, &names).expect_known();
                if s == Fmi2Status::Ok && (names.is_empty() || names.contains(&"logStatusError")) {
                    self.errors_reported = on;
                }
                (format!("fmi2SetDebugLogging({on}, {names:?})"), s)
            }
            22 => {
                let c = self.session_mut().component();
                let kind = Fmi2StatusKind::from(b.u8() % 5);
                let (mut r, mut i, mut bo, mut st, mut s0) = (0.0, 0, 0, std::ptr::null(), fmi2_import::Status(0));
                let s = match b.u8() % 6 {
                    // SAFETY: a valid out-pointer; any status kind is passed, which the FMU must check.
                    0 => unsafe { (self.api.get_real_status)(c, kind, &mut r) }.expect_known(),
                    // SAFETY: a valid out-pointer; any status kind is passed, which the FMU must check.
                    1 => unsafe { (self.api.get_boolean_status)(c, kind, &mut bo) }.expect_known(),
                    // SAFETY: a valid out-pointer; any status kind is passed, which the FMU must check.
                    2 => unsafe { (self.api.get_integer_status)(c, kind, &mut i) }.expect_known(),
                    // SAFETY: a valid out-pointer; any status kind is passed, which the FMU must check.
                    3 => unsafe { (self.api.get_string_status)(c, kind, &mut st) }.expect_known(),
                    // SAFETY: a valid out-pointer (read as a C int); any status kind is passed, which the FMU must check.
                    4 => unsafe { (self.api.get_status)(c, kind, &mut s0) }.expect_known(),
                    // SAFETY: the component is live.
                    _ => unsafe { (self.api.cancel_step)(c) }.expect_known(),
                };
                (format!("status query kind {kind}"), s)
            }
            _ => {
                self.start(b);
                return;
            }
        };
        self.stats.calls += 1;
        if status == Fmi2Status::Error {
            self.stats.errors += 1;
        }
        self.trace.push(format!("{name} -> {status:?}"));
        if self.trace.len() > 60 {
            self.trace.remove(0);
        }
        if status == Fmi2Status::Fatal {
            self.fail(&format!("{name} returned fmi2Fatal (a panic inside the FMU)"));
        }
        if matches!(status, Fmi2Status::Error | Fmi2Status::Discard)
            && self.logger == LoggerKind::Recording
            && self.errors_reported
        {
            let s = self.session.as_ref().expect("a live session");
            let records = s.log();
            let said = records[log_before.min(records.len())..]
                .iter()
                .any(|r| r.status == status as i32 && r.category == "logStatusError");
            if !said {
                self.fail(&format!("{name} returned {status:?} without logging why"));
            }
        }
        if let Some(s) = &self.session
            && s.callbacks().len() > 256
        {
            s.callbacks().clear();
        }
    }

    fn session_mut(&mut self) -> &mut Session<'a> {
        self.session.as_mut().expect("the runner always holds an instance")
    }
}

/// One program against one FMU.
pub fn run_program(api: &Api, spec: &Spec, data: &[u8]) -> Stats {
    Runner::new(api, spec).run(data)
}

/// `n` pseudo-random programs from a fixed seed (xorshift), for a deterministic check
/// that also reports what the programs reached.
pub fn run_seeded(api: &Api, spec: &Spec, seed: u64, n: usize, len: usize) -> Stats {
    let mut x = seed | 1;
    let mut total = Stats::default();
    for _ in 0..n {
        let data: Vec<u8> = (0..len)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 24) as u8
            })
            .collect();
        total += run_program(api, spec, &data);
    }
    total
}
