//! A failed call as a master reports it: which function, the status it returned (each
//! standard's own status type), and what the FMU logged last.

/// `S` is the importer's status type, whose Debug form is the standard's name for it.
#[derive(Debug)]
pub struct CallError<S> {
    pub function: &'static str,
    pub status: S,
    pub log: Vec<String>,
}

impl<S: std::fmt::Debug> std::fmt::Display for CallError<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} returned {:?}", self.function, self.status)?;
        if let Some(last) = self.log.last() {
            write!(f, ": {last}")?;
        }
        Ok(())
    }
}

impl<S: std::fmt::Debug> std::error::Error for CallError<S> {}
