//! `anfis eval`.

use std::io::Write;

use anfis::fis::Evaluator;
use anfis::io::csvfmt::read_table;
use anfis::Error;

use crate::args::EvalArgs;

pub fn run(a: EvalArgs) -> anyhow::Result<()> {
    let model = anfis::io::read_model(&a.model)?;
    let fis = anfis_study::firmware::axis_model(&model, &a.model, a.axis.map(|x| x as usize))?;
    let table = read_table(&a.input)?;
    if table.cols() != fis.n_inputs() {
        return Err(Error::file(
            &a.input,
            Some(1),
            format!(
                "has {} columns; the model `{}` has {} inputs ({})",
                table.cols(),
                fis.name,
                fis.n_inputs(),
                fis.inputs
                    .iter()
                    .map(|i| i.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
        .into());
    }
    let mut out = vec![0.0; table.rows()];
    Evaluator::new(&fis).eval_batch(&table.values, &mut out);
    let write = |w: &mut dyn Write| -> std::io::Result<()> {
        writeln!(w, "{}", fis.output.name)?;
        for v in &out {
            writeln!(w, "{v:?}")?;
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
