//! `anfis collect`.

use anfis::sweep::{collect, write_outputs, SweepConfig};

use crate::args::CollectArgs;
use crate::progress;

pub fn run(a: CollectArgs) -> anyhow::Result<()> {
    let sweep = SweepConfig::load(&a.config)?;
    anfis::io::check_output_dir(&a.out_dir)?;
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pb = progress::bar(sweep.flights as u64, a.quiet, "collect");
    let result = collect(&sweep, threads, &|| pb.inc(1))?;
    pb.finish_and_clear();
    write_outputs(&a.out_dir, &sweep, &result)?;
    let s = &result.summary;
    if a.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(s)?);
    } else if !a.quiet {
        crate::out::noteln!(
            "collect: {} flights simulated, {} kept, {} rejected; altitude.csv {} rows, attitude.csv {} rows in {}",
            s.simulated,
            s.kept,
            s.rejected,
            s.altitude_rows,
            s.attitude_rows,
            a.out_dir.display()
        );
    }
    Ok(())
}
