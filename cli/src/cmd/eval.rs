//! `anfis eval`.

use std::io::Write;

use anfis::fis::Evaluator;
use anfis::io::csvfmt::read_table;
use anfis::Error;

use crate::args::EvalArgs;

pub fn run(a: EvalArgs) -> anyhow::Result<()> {
    let model = super::read_model(&a.model)?;
    let fis = anfis_study::firmware::axis_model(&model, &a.model, a.axis.map(|x| x as usize))?;
    let table = read_table(&a.input)?;
    // Columns are matched to inputs by name, never by position: a CSV whose columns are
    // `de,e` must not be read as (e, de).
    let names: Vec<&str> = fis.inputs.iter().map(|i| i.name.as_str()).collect();
    let picks: Option<Vec<usize>> = names
        .iter()
        .map(|n| table.header.iter().position(|h| h == n))
        .collect();
    let Some(picks) = picks else {
        let missing: Vec<&str> = names
            .iter()
            .filter(|n| !table.header.iter().any(|h| h == *n))
            .copied()
            .collect();
        return Err(Error::file(
            &a.input,
            Some(1),
            format!(
                "has no column named {} — the model `{}` reads its inputs by name ({}); the header has {}",
                missing.iter().map(|m| format!("`{m}`")).collect::<Vec<_>>().join(", "),
                fis.name,
                names.join(", "),
                table.header.join(", ")
            ),
        )
        .into());
    };
    let cols = table.cols();
    let values: Vec<f64> = (0..table.rows())
        .flat_map(|r| picks.iter().map(move |&c| (r, c)))
        .map(|(r, c)| table.values[r * cols + c])
        .collect();
    let m = fis.n_outputs();
    let mut out = vec![0.0; table.rows() * m];
    Evaluator::new(&fis).eval_batch_all(&values, &mut out);
    if let Some(r) = out.iter().position(|v| !v.is_finite()).map(|k| k / m) {
        return Err(Error::file(
            &a.input,
            None,
            format!(
                "data row {}: the model's output is not a finite number (its consequents overflow double precision there); nothing was written",
                r + 1
            ),
        )
        .into());
    }
    // One column per output, named after it, in the system's order.
    let names: Vec<&str> = fis.outputs.iter().map(|o| o.name.as_str()).collect();
    let write = |w: &mut dyn Write| -> std::io::Result<()> {
        writeln!(w, "{}", anfis::io::csvfmt::header_line(&names))?;
        for row in out.chunks_exact(m) {
            let line = row
                .iter()
                .map(|v| format!("{v:?}"))
                .collect::<Vec<_>>()
                .join(",");
            writeln!(w, "{line}")?;
        }
        Ok(())
    };
    match &a.out {
        Some(p) => anfis::io::write_atomic_with(p, write)?,
        None => {
            let stdout = std::io::stdout();
            let mut lock = std::io::BufWriter::new(stdout.lock());
            write(&mut lock)?;
            lock.flush()?;
        }
    }
    Ok(())
}
