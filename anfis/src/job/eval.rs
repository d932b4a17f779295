//! A system evaluated on the rows of a CSV file (MATLAB `evalfis` semantics): the input
//! columns matched to the system's inputs by name, never by position — a CSV whose
//! columns are `de,e` is not read as (e, de) — and one output column per output, named
//! after it.

use std::io::Write;
use std::path::Path;

use crate::error::{clip, Error, Result};
use crate::fis::{Evaluator, Fis};
use crate::io::csvfmt::{columns_named, header_line, read_table, write_row};

/// The outputs of a system on a table's rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// The output names, in the system's order.
    pub names: Vec<String>,
    /// Row-major, one column per output.
    pub values: Vec<f64>,
}

/// `fis` on every row of the CSV `input`; an error names a missing column, or the first
/// row whose output is not a finite number (the consequents overflow there).
pub fn eval_csv(fis: &Fis, input: &Path) -> Result<Evaluated> {
    let table = read_table(input)?;
    let names: Vec<&str> = fis.inputs.iter().map(|i| i.name.trim()).collect();
    let picks = columns_named(&table.header, &names).map_err(|missing| {
        Error::file(
            input,
            Some(1),
            format!(
                "has no column named {} — the model `{}` reads its inputs by name ({}); the header has {}",
                clip(&missing.iter().map(|m| format!("`{m}`")).collect::<Vec<_>>().join(", ")),
                clip(&fis.name),
                clip(&names.join(", ")),
                clip(&table.header.join(", "))
            ),
        )
    })?;
    let cols = table.cols();
    let x: Vec<f64> = (0..table.rows())
        .flat_map(|r| picks.iter().map(move |&c| r * cols + c))
        .map(|k| table.values[k])
        .collect();
    let m = fis.n_outputs();
    let mut values = vec![0.0; table.rows() * m];
    Evaluator::new(fis).eval_batch_all(&x, &mut values);
    if let Some(r) = values.iter().position(|v| !v.is_finite()).map(|k| k / m) {
        return Err(Error::file(
            input,
            None,
            format!(
                "data row {}: the model's output is not a finite number (its consequents overflow double precision there); nothing was written",
                r + 1
            ),
        ));
    }
    Ok(Evaluated {
        names: fis.outputs.iter().map(|o| o.name.clone()).collect(),
        values,
    })
}

impl Evaluated {
    /// Writes the outputs as CSV: a header of the output names, one row per input row,
    /// values in shortest round-trip form.
    pub fn write(&self, w: &mut dyn Write) -> std::io::Result<()> {
        let names: Vec<&str> = self.names.iter().map(String::as_str).collect();
        writeln!(w, "{}", header_line(&names))?;
        for row in self.values.chunks_exact(self.names.len().max(1)) {
            write_row(w, row.iter().copied())?;
        }
        Ok(())
    }
}
