//! fmi2CallbackFunctions whose logger records every message, through a C shim
//! (`logger.c`): the FMI 2.0 logger is a C variadic function, which stable Rust cannot
//! define.

use fmi_import::Log;
pub use fmi_import::Record;
use fmi2_sys::*;
use std::ffi::{CStr, c_char, c_int, c_void};

#[repr(C)]
struct LogEnv {
    sink: Option<extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>,
    user: *mut c_void,
}

unsafe extern "C" {
    fn fmi2_import_logger(
        env: Fmi2ComponentEnvironment,
        instance: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        format: Fmi2String,
        ...
    );
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

extern "C" fn sink(user: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    // SAFETY: `user` is the log of a live Callbacks box; the strings are NUL-terminated.
    let log = unsafe { &*(user as *const Log) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.push(Record {
        status,
        category: text(category),
        message: text(message),
    });
}

/// Which logger the callbacks struct carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoggerKind {
    /// The C shim that records every message.
    Recording,
    /// `logger = NULL` inside an otherwise valid callbacks struct (an importer quirk).
    Null,
}

/// The callbacks struct and the log behind it, boxed so that the addresses the FMU keeps
/// stay valid for the instance's lifetime. Memory callbacks are the C library's
/// calloc/free, as the standard requires them non-NULL.
pub struct Callbacks {
    pub functions: Fmi2CallbackFunctions,
    env: LogEnv,
    log: Log,
}

// SAFETY: the raw pointers point into the box itself; the log is behind a mutex.
unsafe impl Send for Callbacks {}

impl Callbacks {
    pub fn new(kind: LoggerKind) -> Box<Callbacks> {
        let mut cb = Box::new(Callbacks {
            functions: Fmi2CallbackFunctions {
                logger: None,
                allocate_memory: Some(calloc),
                free_memory: Some(free),
                step_finished: None,
                component_environment: std::ptr::null_mut(),
            },
            env: LogEnv {
                sink: Some(sink),
                user: std::ptr::null_mut(),
            },
            log: Log::default(),
        });
        cb.env.user = (&cb.log as *const Log).cast_mut().cast();
        cb.functions.component_environment = (&cb.env as *const LogEnv).cast_mut().cast();
        if kind == LoggerKind::Recording {
            cb.functions.logger = Some(fmi2_import_logger);
        }
        cb
    }

    /// What the FMU logged.
    pub fn log(&self) -> &Log {
        &self.log
    }

    pub fn records(&self) -> Vec<Record> {
        self.log.records()
    }

    /// The last `n` messages, oldest first.
    pub fn last_messages(&self, n: usize) -> Vec<String> {
        self.log.last_messages(n)
    }

    pub fn len(&self) -> usize {
        self.log.len()
    }

    pub fn is_empty(&self) -> bool {
        self.log.is_empty()
    }

    pub fn clear(&self) {
        self.log.clear()
    }
}
