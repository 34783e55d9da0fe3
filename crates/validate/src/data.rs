//! The data files of the cases: CSV with `#` comment lines and a header line, read by column
//! name; every cell of a read column must be a finite number (or, for text columns, anything).

use crate::error::ValidateError;
use std::path::{Path, PathBuf};

/// A CSV table: its header and rows of cells.
#[derive(Debug, Clone)]
pub struct Table {
    pub path: PathBuf,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Read `path` (comments `#`, blank lines skipped, cells trimmed).
    pub fn read(path: &Path) -> Result<Table, ValidateError> {
        let bad = |reason: String| ValidateError::Data {
            path: path.to_path_buf(),
            reason,
        };
        let text =
            std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
        let mut lines = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'));
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| bad("no header line (the first line that is not a # comment)".into()))?
            .split(',')
            .map(|c| c.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (k, l) in lines.enumerate() {
            let cells: Vec<String> = l.split(',').map(|c| c.trim().to_string()).collect();
            if cells.len() != header.len() {
                return Err(bad(format!(
                    "data row {}: {} cells, the header has {}",
                    k + 1,
                    cells.len(),
                    header.len()
                )));
            }
            rows.push(cells);
        }
        Ok(Table {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    fn index(&self, name: &str) -> Result<usize, ValidateError> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| ValidateError::Data {
                path: self.path.clone(),
                reason: format!("no column {name:?} (columns: {})", self.header.join(", ")),
            })
    }

    /// The column `name` as text.
    pub fn text(&self, name: &str) -> Result<Vec<String>, ValidateError> {
        let i = self.index(name)?;
        Ok(self.rows.iter().map(|r| r[i].clone()).collect())
    }

    /// The column `name` as finite numbers.
    pub fn numbers(&self, name: &str) -> Result<Vec<f64>, ValidateError> {
        let i = self.index(name)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(k, r)| {
                r[i].parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| ValidateError::Data {
                        path: self.path.clone(),
                        reason: format!(
                            "data row {}, column {name:?}: {:?} is not a finite number",
                            k + 1,
                            r[i]
                        ),
                    })
            })
            .collect()
    }

    /// `(x, y)` points of two numeric columns, on the rows whose `filter` column equals
    /// `value` (every row when `filter` is `None`).
    pub fn points(
        &self,
        x: &str,
        y: &str,
        filter: Option<(&str, &str)>,
    ) -> Result<Vec<[f64; 2]>, ValidateError> {
        let xs = self.numbers(x)?;
        let ys = self.numbers(y)?;
        let keep: Vec<bool> = match filter {
            Some((c, v)) => self.text(c)?.iter().map(|t| t == v).collect(),
            None => vec![true; xs.len()],
        };
        Ok(xs
            .iter()
            .zip(&ys)
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|((a, b), _)| [*a, *b])
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_columns_and_names_bad_cells() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("d.csv");
        std::fs::write(&p, "# c\nseries,t,v\na,0,1\nb,1,2\na,2,x\n").unwrap();
        let t = Table::read(&p).unwrap();
        assert_eq!(t.numbers("t").unwrap(), vec![0.0, 1.0, 2.0]);
        let e = t.numbers("v").unwrap_err().to_string();
        assert!(e.contains("data row 3") && e.contains("\"v\""), "{e}");
        let e = t.numbers("w").unwrap_err().to_string();
        assert!(e.contains("no column \"w\""), "{e}");
        let p2 = dir.path().join("e.csv");
        std::fs::write(&p2, "series,t,v\na,0,1\nb,1,2\n").unwrap();
        let t2 = Table::read(&p2).unwrap();
        assert_eq!(
            t2.points("t", "v", Some(("series", "b"))).unwrap(),
            vec![[1.0, 2.0]]
        );
    }
}
