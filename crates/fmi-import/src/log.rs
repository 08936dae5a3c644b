//! The messages an FMU logged, in the order it logged them. Each importer's callback (FMI
//! 2.0's variadic logger through a C shim, FMI 3.0's logMessage) pushes into one of these;
//! a master or a test reads them back, e.g. to say why a call failed.

use std::sync::Mutex;

/// One logger call: status (the C int the FMU passed), category, message.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub status: i32,
    pub category: String,
    pub message: String,
}

/// Behind a mutex: an FMU may log from any thread that calls it.
#[derive(Debug)]
pub struct Log(Mutex<Vec<Record>>);

impl Default for Log {
    fn default() -> Self {
        Log(Mutex::new(Vec::with_capacity(64)))
    }
}

impl Log {
    pub fn push(&self, record: Record) {
        if let Ok(mut log) = self.0.lock() {
            log.push(record);
        }
    }

    pub fn records(&self) -> Vec<Record> {
        self.0.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// The last `n` messages, oldest first.
    pub fn last_messages(&self, n: usize) -> Vec<String> {
        self.0
            .lock()
            .map(|l| l.iter().rev().take(n).rev().map(|r| r.message.clone()).collect())
            .unwrap_or_default()
    }

    pub fn len(&self) -> usize {
        self.0.lock().map(|l| l.len()).unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn clear(&self) {
        if let Ok(mut l) = self.0.lock() {
            l.clear();
        }
    }
}
