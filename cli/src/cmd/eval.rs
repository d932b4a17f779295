//! `anfis eval`.

use std::io::Write;

use crate::args::EvalArgs;

pub fn run(a: EvalArgs) -> anyhow::Result<()> {
    let model = super::read_model(&a.model)?;
    let fis = anfis_firmware::axis_model(&model, &a.model, a.axis)?;
    let out = anfis::job::eval_csv(&fis, &a.input)?;
    match &a.out {
        Some(p) => anfis::io::write_atomic_with(p, |w| out.write(w))?,
        None => {
            let mut lock = std::io::BufWriter::new(std::io::stdout().lock());
            out.write(&mut lock)?;
            lock.flush()?;
        }
    }
    Ok(())
}
