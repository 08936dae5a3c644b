//! The outcome of a call, as both standards define it: fmi2Status and fmi3Status give
//! these five the same codes, 0 to 4 (FMI 2.0's asynchronous fmi2Pending is never used).

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The C enum's value, the same in fmi2Status and fmi3Status.
    pub fn code(self) -> i32 {
        self as i32
    }
}
