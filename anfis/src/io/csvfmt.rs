//! Numeric CSV with a header row: reading with line-numbered errors, and writing floats
//! in Rust's shortest round-trip form.

use std::path::Path;

use crate::error::clip;
use crate::error::{Error, Result};

/// A numeric table read from CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names from the header.
    pub header: Vec<String>,
    /// Row-major values, `rows × header.len()`.
    pub values: Vec<f64>,
}

impl Table {
    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.values.len() / self.header.len().max(1)
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.header.len()
    }

    /// One row.
    pub fn row(&self, i: usize) -> &[f64] {
        let c = self.cols();
        &self.values[i * c..(i + 1) * c]
    }

    /// One column, copied.
    pub fn column(&self, j: usize) -> Vec<f64> {
        (0..self.rows())
            .map(|i| self.values[i * self.cols() + j])
            .collect()
    }
}

/// Reads a CSV file whose first row is a header and every other row holds finite numbers.
/// Errors name the file and the 1-based line.
pub fn read_table(path: &Path) -> Result<Table> {
    let text = crate::io::read_text(path)?;
    parse_table(path, &text)
}

/// The column of each of `names` in `header`, bound by name — never by position — with
/// names trimmed as headers are read (an input named ` a` finds the column `a`), in
/// time linear in the header; `Err` holds the names no column has.
pub fn columns_named<'a>(
    header: &[String],
    names: &[&'a str],
) -> std::result::Result<Vec<usize>, Vec<&'a str>> {
    let index: std::collections::HashMap<&str, usize> = header
        .iter()
        .enumerate()
        .map(|(k, h)| (h.as_str(), k))
        .collect();
    let missing: Vec<&str> = names
        .iter()
        .map(|n| n.trim())
        .filter(|n| !index.contains_key(n))
        .collect();
    if !missing.is_empty() {
        return Err(missing);
    }
    Ok(names.iter().map(|n| index[n.trim()]).collect())
}

/// Reads only the header row of a CSV file (the column names).
pub fn read_header(path: &Path) -> Result<Vec<String>> {
    let file = crate::io::open_input(path)?;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(file);
    let h = rdr
        .headers()
        .map_err(|e| Error::file(path, Some(1), format!("unreadable header: {e}")))?;
    Ok(h.iter().map(str::to_string).collect())
}

/// Parses CSV text (see [`read_table`]); `path` is only used in messages.
pub fn parse_table(path: &Path, text: &str) -> Result<Table> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::Headers)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::file(path, Some(1), format!("unreadable header: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    if header.is_empty() || header.iter().all(|h| h.is_empty()) {
        return Err(Error::file(path, Some(1), "empty header row"));
    }
    check_header(path, &header)?;
    // One reused byte record (no allocation per row); fields are trimmed here, as
    // `str::trim` (what the header's trim does), not by the reader.
    let mut values = Vec::new();
    let mut rec = csv::ByteRecord::new();
    loop {
        let more = rdr.read_byte_record(&mut rec).map_err(|e| {
            let line = e.position().map(|p| p.line() as usize);
            Error::file(path, line, format!("unreadable row: {e}"))
        })?;
        if !more {
            break;
        }
        let line = rec.position().map(|p| p.line() as usize);
        // The text is UTF-8 and fields split at ASCII bytes, so every field is UTF-8.
        let field = |j: usize| std::str::from_utf8(&rec[j]).unwrap_or("").trim();
        if rec.len() == 1 && field(0).is_empty() {
            continue; // blank line
        }
        if rec.len() != header.len() {
            return Err(Error::file(
                path,
                line,
                format!(
                    "expected {} fields as in the header, found {}",
                    header.len(),
                    rec.len()
                ),
            ));
        }
        for j in 0..rec.len() {
            let field = field(j);
            let v: f64 = field.parse().map_err(|_| {
                Error::file(
                    path,
                    line,
                    format!(
                        "column `{}`: `{}` is not a number",
                        clip(&header[j]),
                        clip(field)
                    ),
                )
            })?;
            if !v.is_finite() {
                return Err(Error::file(
                    path,
                    line,
                    format!(
                        "column `{}`: value {} is not finite",
                        clip(&header[j]),
                        clip(field)
                    ),
                ));
            }
            values.push(v);
        }
    }
    Ok(Table { header, values })
}

/// The header's names become input names: each must be a name (one line of printable
/// text), given once; a header of numbers is a data row, not a header.
fn check_header(path: &Path, header: &[String]) -> Result<()> {
    if header.iter().all(|h| h.parse::<f64>().is_ok()) {
        return Err(Error::file(
            path,
            Some(1),
            "the first row holds only numbers: the file needs a header row naming its columns (e.g. `e,de,u`)",
        ));
    }
    let mut seen = std::collections::HashMap::with_capacity(header.len());
    for (j, h) in header.iter().enumerate() {
        if h.is_empty() {
            return Err(Error::file(
                path,
                Some(1),
                format!("column {} has no name", j + 1),
            ));
        }
        crate::label::check_label(&format!("column {}", j + 1), h).map_err(|e| e.in_file(path))?;
        // A set, not a scan of the columns before: a header of 10⁵ columns is read in
        // linear time.
        if let Some(k) = seen.insert(h.as_str(), j) {
            return Err(Error::file(
                path,
                Some(1),
                format!(
                    "column `{}` appears twice (columns {} and {})",
                    clip(h),
                    k + 1,
                    j + 1
                ),
            ));
        }
    }
    Ok(())
}

/// A header row (no line end) with each name quoted where CSV needs it (a comma, a quote
/// or leading/trailing space in a name).
pub fn header_line(names: &[&str]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing to memory cannot fail.
    let _ = w.write_record(names);
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8_lossy(&bytes)
        .trim_end_matches('\n')
        .to_string()
}

/// Writes one data row: `values` comma-separated, each in shortest round-trip form (what
/// every CSV this tool writes holds).
pub fn write_row(
    w: &mut dyn std::io::Write,
    values: impl IntoIterator<Item = f64>,
) -> std::io::Result<()> {
    for (k, v) in values.into_iter().enumerate() {
        if k > 0 {
            w.write_all(b",")?;
        }
        write!(w, "{}", super::float_text(v))?;
    }
    writeln!(w)
}
