//! One fuzz target per reader of user files, each given about 45 s of one core in CI. Each asserts the reader's contract on every
//! mutated input: a refusal names the file and stays short; an acceptance is a value the
//! rest of the toolchain can use without surprise (it round-trips, its numbers are finite).

use std::path::{Path, PathBuf};

use anfis::format::{fis_text, model};
use anfis::io::csvfmt;

use super::{check_refusal, check_short, iterations, run};
use crate::support::{root, tmpdir};

/// Text of `input`, or the reader's refusal of the bytes through a file when they are not
/// UTF-8 (every reader goes through `anfis::io::read_text`).
fn utf8_or_refused(
    dir: &Path,
    name: &str,
    input: &[u8],
    read: impl Fn(&Path) -> Result<(), String>,
) -> Result<Option<String>, String> {
    match std::str::from_utf8(input) {
        Ok(t) => Ok(Some(t.to_string())),
        Err(_) => {
            let p = dir.join(name);
            std::fs::write(&p, input).unwrap();
            read(&p)?;
            Ok(None)
        }
    }
}

/// `.fis` text: refusals name the file; what parses is written back by `to_text` and
/// parses to the same system, and survives the model JSON too.
#[test]
fn fuzz_fis_reader() {
    let dir = tmpdir("fuzz-fis");
    let path = dir.join("m.fis");
    run("fis", 0xF15, iterations(1_300_000), false, |input| {
        let read = |p: &Path| match fis_text::read(p) {
            Ok(_) => Err("non-UTF-8 file accepted".to_string()),
            Err(e) => check_refusal(p, &e.to_string()),
        };
        let Some(text) = utf8_or_refused(&dir, "m.fis", input, read)? else {
            return Ok(());
        };
        match fis_text::parse_with_warnings(&path, &text) {
            Err(e) => check_refusal(&path, &e.to_string()),
            Ok((fis, _warnings)) => {
                let back = fis_text::to_text(&fis)
                    .map_err(|e| format!("accepted but cannot be written: {e}"))?;
                let again = fis_text::parse(&path, &back)
                    .map_err(|e| format!("written .fis does not read back: {e}\n{back}"))?;
                if again != fis {
                    return Err(format!("round trip changed the system:\n{back}"));
                }
                let json = model::to_json(&fis, None);
                let m = model::parse(Path::new("m.json"), &json).map_err(|e| {
                    format!("model JSON of an accepted .fis does not read back: {e}")
                })?;
                if m.fis != fis {
                    return Err("model JSON round trip changed the system".into());
                }
                Ok(())
            }
        }
    });
}

/// A reader of a text format: the system and its warnings.
type TextParser = fn(&Path, &str) -> anfis::Result<(anfis::fis::Fis, Vec<String>)>;

/// FLL and FCL text: refusals name the file; what parses is a system FLL writes back to
/// the same system (FCL through FLL, as anfis writes no FCL).
fn fuzz_text_format(target: &'static str, seed: u64, parse: TextParser) {
    let dir = tmpdir(&format!("fuzz-{target}"));
    let path = dir.join(format!("m.{target}"));
    run(target, seed, iterations(300_000), false, |input| {
        let read = |p: &Path| match anfis::format::read_model(p) {
            Ok(_) => Err("non-UTF-8 file accepted".to_string()),
            Err(e) => check_refusal(p, &e.to_string()),
        };
        let Some(text) = utf8_or_refused(&dir, &format!("m.{target}"), input, read)? else {
            return Ok(());
        };
        match parse(&path, &text) {
            Err(e) => check_refusal(&path, &e.to_string()),
            Ok((fis, _)) => {
                // A name FLL cannot hold is refused on export, naming it; anything else
                // must read back unchanged.
                let Ok(back) = anfis::format::fll::to_text(&fis) else {
                    return Ok(());
                };
                let (again, _) = anfis::format::fll::parse(Path::new("m.fll"), &back)
                    .map_err(|e| format!("written FLL does not read back: {e}\n{back}"))?;
                if again != fis {
                    return Err(format!("FLL round trip changed the system:\n{back}"));
                }
                Ok(())
            }
        }
    });
}

#[test]
fn fuzz_fll_reader() {
    fuzz_text_format("fll", 0xF11, anfis::format::fll::parse);
}

#[test]
fn fuzz_fcl_reader() {
    fuzz_text_format("fcl", 0xFC1, anfis::format::fcl::parse);
}

/// Model JSON: refusals name the file; an accepted model writes back to the same model.
#[test]
fn fuzz_model_json() {
    let dir = tmpdir("fuzz-model");
    let path = dir.join("m.json");
    run("model", 0x30DE1, iterations(240_000), true, |input| {
        let read = |p: &Path| match model::read(p) {
            Ok(_) => Err("non-UTF-8 file accepted".to_string()),
            Err(e) => check_refusal(p, &e.to_string()),
        };
        let Some(text) = utf8_or_refused(&dir, "m.json", input, read)? else {
            return Ok(());
        };
        match model::parse(&path, &text) {
            Err(e) => check_refusal(&path, &e.to_string()),
            Ok(m) => {
                let json = model::to_json(&m.fis, m.provenance.as_ref());
                let again = model::parse(&path, &json)
                    .map_err(|e| format!("written model does not read back: {e}"))?;
                if again.fis != m.fis || again.provenance != m.provenance {
                    return Err("model round trip changed the model".into());
                }
                // A name the .fis format cannot hold is refused by the writer, not mangled.
                if let Ok(t) = fis_text::to_text(&m.fis) {
                    let f = fis_text::parse(Path::new("m.fis"), &t)
                        .map_err(|e| format!(".fis export does not read back: {e}"))?;
                    if f != m.fis {
                        return Err(".fis export changed the system".into());
                    }
                }
                Ok(())
            }
        }
    });
}

/// CSV: refusals name the file (and line); an accepted table is rectangular and finite.
#[test]
fn fuzz_csv_reader() {
    let dir = tmpdir("fuzz-csv");
    let path = dir.join("d.csv");
    run("csv", 0xC5F, iterations(1_200_000), false, |input| {
        let read = |p: &Path| match csvfmt::read_table(p) {
            Ok(_) => Err("non-UTF-8 file accepted".to_string()),
            Err(e) => check_refusal(p, &e.to_string()),
        };
        let Some(text) = utf8_or_refused(&dir, "d.csv", input, read)? else {
            return Ok(());
        };
        match csvfmt::parse_table(&path, &text) {
            Err(e) => check_refusal(&path, &e.to_string()),
            Ok(t) => {
                if t.cols() == 0 || t.values.len() != t.rows() * t.cols() {
                    return Err(format!(
                        "ragged table: {} values, {} columns",
                        t.values.len(),
                        t.cols()
                    ));
                }
                if let Some(v) = t.values.iter().find(|v| !v.is_finite()) {
                    return Err(format!("accepted a non-finite value {v}"));
                }
                if t.header
                    .iter()
                    .any(|h| h.is_empty() || h.chars().any(char::is_control))
                {
                    return Err(format!(
                        "accepted a header name that is not a name: {:?}",
                        t.header
                    ));
                }
                Ok(())
            }
        }
    });
}

/// A scratch directory holding the committed configs, so that the files a config names
/// (sweep, tune, plant) resolve; the fuzzed file replaces one of them.
fn config_dir(tag: &str) -> PathBuf {
    let dir = tmpdir(tag);
    for f in ["sweep.json", "tune.json", "pipeline.json"] {
        std::fs::copy(root().join("datasets").join(f), dir.join(f)).unwrap();
    }
    std::fs::copy(
        root().join("tests/fuzz/corpus/plant/thesis.json"),
        dir.join("plant.json"),
    )
    .unwrap();
    dir
}

/// Writes `input` as `name` in `dir` and applies the loader; a refusal must name a file.
fn config_target(
    target: &str,
    seed: u64,
    iters: usize,
    name: &str,
    load: impl Fn(&Path) -> Result<(), String>,
) {
    let dir = config_dir(&format!("fuzz-{target}"));
    let path = dir.join(format!("fuzzed-{name}"));
    run(target, seed, iterations(iters), true, |input| {
        std::fs::write(&path, input).unwrap();
        load(&path)
    });
}

/// The refusal of a config may name the file it loads or a file it names (the sweep of a
/// pipeline, the plant of a sweep): any of the scratch directory's files.
fn check_config_refusal(path: &Path, msg: &str) -> Result<(), String> {
    let dir = path.parent().unwrap();
    let names_one = std::fs::read_dir(dir)
        .unwrap()
        .any(|e| msg.contains(&*e.unwrap().file_name().to_string_lossy()));
    if !names_one {
        return Err(format!("refusal names no file: {msg}"));
    }
    check_short(msg)
}

#[test]
fn fuzz_plant_file() {
    config_target("plant", 0x91A, 600_000, "plant.json", |p| {
        match anfis_flight::quad::PlantParams::from_file(p) {
            Ok(_) => Ok(()),
            Err(e) => check_refusal(p, &e.to_string()),
        }
    });
}

#[test]
fn fuzz_sweep_config() {
    config_target("sweep", 0x5EE9, 480_000, "sweep.json", |p| {
        match anfis_flight::sweep::SweepConfig::load(p) {
            Ok(s) => {
                if s.flights == 0 {
                    return Err("accepted a sweep of no flights".into());
                }
                Ok(())
            }
            Err(e) => check_config_refusal(p, &e.to_string()),
        }
    });
}

#[test]
fn fuzz_pipeline_config() {
    config_target("pipeline", 0x919E, 550_000, "pipeline.json", |p| {
        match anfis_study::pipeline::PipelineConfig::load(p) {
            Ok(_) => Ok(()),
            Err(e) => check_config_refusal(p, &e.to_string()),
        }
    });
}

#[test]
fn fuzz_tune_config() {
    let plant = anfis_flight::quad::Plant::default();
    config_target(
        "tune",
        0x7E,
        450_000,
        "tune.json",
        |p| match anfis_study::tune::TuneConfig::load(p, &plant) {
            Ok(t) => {
                if t.set.is_empty() {
                    return Err("accepted a tuning set of no flights".into());
                }
                Ok(())
            }
            Err(e) => check_config_refusal(p, &e.to_string()),
        },
    );
}
