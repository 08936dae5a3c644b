//! The signals of one run, column by column, and their CSV form.

use std::io::Write;
use std::path::Path;

#[derive(Clone, Debug, Default)]
pub struct Recording {
    pub time: Vec<f64>,
    pub names: Vec<String>,
    /// columns[i] holds the samples of names[i], one per entry of `time`.
    pub columns: Vec<Vec<f64>>,
}

impl Recording {
    pub fn new(names: Vec<String>) -> Recording {
        let columns = vec![Vec::new(); names.len()];
        Recording {
            time: Vec::new(),
            names,
            columns,
        }
    }

    pub fn push(&mut self, t: f64, row: &[f64]) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.time.push(t);
        for (column, &value) in self.columns.iter_mut().zip(row) {
            column.push(value);
        }
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// The column `name`, or an error that lists what the recording has.
    pub fn require(&self, name: &str) -> Result<&[f64], String> {
        self.column(name).ok_or_else(|| {
            format!(
                "the run recorded no signal \"{name}\" (it has: {})",
                self.names.join(", ")
            )
        })
    }

    /// CSV with a header row. Values use Rust's shortest round-trip formatting, so reading
    /// the file back gives the recorded f64 bit for bit.
    pub fn write_csv(&self, path: &Path) -> Result<(), String> {
        let file = std::fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let mut out = std::io::BufWriter::new(file);
        let io = |e: std::io::Error| format!("{}: {e}", path.display());
        write!(out, "time").map_err(io)?;
        for name in &self.names {
            write!(out, ",{name}").map_err(io)?;
        }
        writeln!(out).map_err(io)?;
        for (k, t) in self.time.iter().enumerate() {
            write!(out, "{t}").map_err(io)?;
            for column in &self.columns {
                write!(out, ",{}", column[k]).map_err(io)?;
            }
            writeln!(out).map_err(io)?;
        }
        out.flush().map_err(io)
    }
}
