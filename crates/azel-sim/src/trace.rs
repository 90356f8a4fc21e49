//! The recorded time series of a run: preallocated before the loop, one row per
//! recorded sample, columns named with their SI units (`t_s`, `az_rad`, ...).

use std::io::{self, Write};

/// A table of samples: `columns` names and row-major `data`.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    columns: Vec<&'static str>,
    data: Vec<f64>,
}

impl Trace {
    /// An empty trace with the given columns and room for `rows` rows (the only
    /// allocation; pushing within capacity allocates nothing).
    pub fn with_capacity(columns: Vec<&'static str>, rows: usize) -> Self {
        let n = columns.len();
        Trace {
            columns,
            data: Vec::with_capacity(rows * n),
        }
    }

    /// Column names.
    pub fn columns(&self) -> &[&'static str] {
        &self.columns
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / self.columns.len().max(1)
    }

    /// Whether no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Appends one row (must have one value per column).
    #[inline]
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.data.extend_from_slice(row);
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[i * n..(i + 1) * n]
    }

    /// The index of a column by name.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| *c == name)
    }

    /// All values of one column (copied out).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some((0..self.len()).map(|i| self.row(i)[j]).collect())
    }

    /// Writes the trace as CSV with a header row.
    pub fn write_csv(&self, mut w: impl Write) -> io::Result<()> {
        writeln!(w, "{}", self.columns.join(","))?;
        let mut line = String::new();
        for i in 0..self.len() {
            line.clear();
            for (j, v) in self.row(i).iter().enumerate() {
                if j > 0 {
                    line.push(',');
                }
                // Shortest representation that round-trips.
                line.push_str(&format!("{v:e}"));
            }
            writeln!(w, "{line}")?;
        }
        Ok(())
    }
}
