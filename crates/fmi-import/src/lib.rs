//! What the importers of FMI 2.0 and FMI 3.0 share, whatever the standard: a `.fmu`
//! unpacked into a private directory with the standard its description declares
//! ([`archive`]), and the log that records what an FMU says through its logger callback
//! ([`log`]), and a failed call as a master reports it ([`CallError`]). The C APIs and their safe instances are `fmi2-import` and `fmi3-import`.

pub mod archive;
pub mod call;
pub mod log;

pub use archive::{Opened, Standard, Unpacked, platform_binary};
pub use call::CallError;
pub use log::{Log, Record};
