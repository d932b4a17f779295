//! The pipeline report: `OUT/report.md` (tables, the thesis's figures beside ours, what
//! differs and why), `OUT/report.json` (every figure), `OUT/report.html` and the plots
//! (SVG or PNG) in `OUT/plots`. Rendering is pure: an [`Outcome`] in, the files' contents
//! out.

pub mod browser;
pub mod compared;
mod fmt;
pub mod html;
pub mod markdown;
pub mod model;
pub mod plots;
pub mod text;

use std::path::{Path, PathBuf};

use anfis::train::EpochRecord;
use anfis_flight::design::{DesignReport, ThesisStep, THESIS_STEP};
use anfis_flight::sweep::run::Summary;
use serde::Serialize;

use crate::cases::{ThesisCase1, THESIS_CASE1};
use crate::pipeline::Outcome;
use crate::surface::{monotonicity, Monotonicity};
use crate::verify::VerifyReport;
use anfis_plot::{Figure, ImageFormat};

/// The report's files.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// `report.md`.
    pub markdown: String,
    /// `report.json`.
    pub json: String,
    /// `plots/<name>.svg` or `.png`: file name and contents.
    pub plots: Vec<(String, Vec<u8>)>,
    /// `report.html`: the Markdown as one self-contained page, plots inline.
    pub html: String,
}

#[derive(Serialize)]
struct StageJson<'a> {
    name: &'a str,
    seconds: f64,
}

/// `models[]`: a trained model's run and the monotonicity of the model that ships in its
/// place (the tuned one, when the pipeline tunes).
#[derive(Serialize)]
struct ModelJson<'a> {
    name: &'a str,
    epochs: &'a [EpochRecord],
    best_epoch: usize,
    best_train_rmse: f64,
    /// The shipped model's share of the grid where ∂U/∂e ≥ 0 and ∂U/∂ė ≥ 0.
    monotone_share: f64,
    /// The shipped model's shares, per derivative.
    monotone: Monotonicity,
    /// The trained model's.
    trained_monotone: Monotonicity,
}

#[derive(Serialize)]
struct GeneratedJson<'a> {
    name: &'a str,
    lang: &'a str,
    table_size: &'a Option<Vec<usize>>,
    max_abs_error: f64,
}

#[derive(Serialize)]
struct ThesisJson {
    step_response: ThesisStep,
    case1: ThesisCase1,
}

#[derive(Serialize)]
struct ReportJson<'a> {
    stages: Vec<StageJson<'a>>,
    datasets: &'a Summary,
    models: Vec<ModelJson<'a>>,
    generated: Vec<GeneratedJson<'a>>,
    verify: &'a VerifyReport,
    verdict: crate::verdict::Verdict,
    design: &'a DesignReport,
    thesis: ThesisJson,
}

/// Renders the report of `o`, its plots in `format`.
pub fn render(o: &Outcome, format: ImageFormat) -> crate::Result<Report> {
    let json = ReportJson {
        stages: o
            .stages
            .iter()
            .map(|s| StageJson {
                name: s.name,
                seconds: s.seconds,
            })
            .collect(),
        datasets: &o.collected,
        models: o
            .trained
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let trained = &t.trained.result.fis;
                let shipped = o.tuning.as_ref().map_or(trained, |u| match k {
                    0 => &u.anfis.altitude,
                    _ => &u.anfis.attitude,
                });
                let monotone = monotonicity(shipped);
                ModelJson {
                    name: t.name,
                    epochs: &t.trained.result.epochs,
                    best_epoch: t.trained.result.best_epoch,
                    best_train_rmse: t.trained.result.best_train_rmse,
                    monotone_share: monotone.share,
                    monotone,
                    trained_monotone: monotonicity(trained),
                }
            })
            .collect(),
        generated: o
            .generated
            .iter()
            .map(|g| GeneratedJson {
                name: &g.name,
                lang: g.lang.name(),
                table_size: &g.table_size,
                max_abs_error: g.max_abs_error,
            })
            .collect(),
        verify: &o.verification,
        verdict: crate::verdict::Verdict::of(&o.verification),
        design: &o.design,
        thesis: ThesisJson {
            step_response: THESIS_STEP,
            case1: THESIS_CASE1,
        },
    };
    let mut json = serde_json::to_string_pretty(&json).expect("the report serializes");
    json.push('\n');
    let markdown = with_format(&markdown::render(o, true), format);
    let plots = render_all(plots::all(o), format)?;
    Ok(Report {
        html: html::page("anfis pipeline report", &markdown, &plots),
        markdown,
        json,
        plots,
    })
}

/// Each (stem, figure) rendered: (file name with the format's extension, contents). A
/// stem that is not a plain file name (a separator, a leading dot) is refused: figures are
/// written into one directory and nowhere else.
pub fn render_all(
    figures: Vec<(String, Figure)>,
    format: ImageFormat,
) -> crate::Result<Vec<(String, Vec<u8>)>> {
    figures
        .into_iter()
        .map(|(stem, f)| {
            if file_stem(&stem) != stem {
                return Err(anfis_plot::PlotError {
                    figure: stem,
                    why: "not a plain file name".into(),
                }
                .into());
            }
            Ok((format!("{stem}.{}", format.ext()), f.render(format)?))
        })
        .collect()
}

/// `name` as a file stem: ASCII letters, digits, `_`, `-` and `.` kept, anything else
/// (path separators among them) `_`, no leading dot; `figure` if nothing is left.
pub fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '_' | '-' | '.' => c,
            _ => '_',
        })
        .collect();
    let s = s.trim_start_matches('.');
    if s.is_empty() {
        "figure".into()
    } else {
        s.to_string()
    }
}

/// Writes `figures` into `dir` as `format` files, all replaced together; their paths.
pub fn write_figures(
    dir: &Path,
    figures: Vec<(String, Figure)>,
    format: ImageFormat,
) -> crate::Result<Vec<PathBuf>> {
    let files = render_all(figures, format)?;
    anfis::io::output_dir(dir)?;
    let set = in_dir(dir, &files);
    anfis::io::atomic::write_set(&set)?;
    Ok(set.into_iter().map(|(p, _)| p).collect())
}

/// Rendered files (name, bytes) as paths in `dir`, for one atomic write set.
fn in_dir<'a>(dir: &Path, files: &'a [(String, Vec<u8>)]) -> Vec<(PathBuf, &'a [u8])> {
    files
        .iter()
        .map(|(name, bytes)| (dir.join(name), &bytes[..]))
        .collect()
}

/// The Markdown's plot links (written `](plots/NAME.svg)`) pointed at `format`'s files.
pub fn with_format(markdown: &str, format: ImageFormat) -> String {
    if format == ImageFormat::Svg {
        return markdown.to_string();
    }
    let mut out = String::with_capacity(markdown.len());
    let mut rest = markdown;
    while let Some(k) = rest.find("](plots/") {
        let (head, tail) = rest.split_at(k);
        out.push_str(head);
        let end = tail.find(')').map_or(tail.len(), |e| e + 1);
        let link = &tail[..end];
        match link.strip_suffix(".svg)") {
            Some(stem) => {
                out.push_str(stem);
                out.push('.');
                out.push_str(format.ext());
                out.push(')');
            }
            None => out.push_str(link),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Writes the report into `out_dir` (`report.md`, `report.html`, `report.json`,
/// `plots/`), all files replaced together: the pipeline's and the log pipeline's.
pub fn write(out_dir: &Path, r: &Report) -> anfis::Result<()> {
    let plots = out_dir.join("plots");
    anfis::io::output_dir(&plots)?;
    let mut set = in_dir(&plots, &r.plots);
    set.push((out_dir.join("report.md"), r.markdown.as_bytes()));
    set.push((out_dir.join("report.html"), r.html.as_bytes()));
    set.push((out_dir.join("report.json"), r.json.as_bytes()));
    anfis::io::atomic::write_set(&set)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_files_stay_in_their_directory() {
        assert_eq!(file_stem("altitude-surface3d"), "altitude-surface3d");
        assert_eq!(file_stem("../../etc/x"), "_.._etc_x");
        assert_eq!(file_stem("..."), "figure");
        assert_eq!(file_stem("a b\\c"), "a_b_c");
        let fig = || Figure::Panels {
            title: "t".into(),
            panels: Vec::new(),
            cols: 1,
        };
        assert!(render_all(vec![("../x".into(), fig())], ImageFormat::Svg).is_err());
        assert!(render_all(vec![(".hidden".into(), fig())], ImageFormat::Svg).is_err());
        let ok = render_all(vec![("x-1".into(), fig())], ImageFormat::Svg).unwrap();
        assert_eq!(ok[0].0, "x-1.svg");
    }

    #[test]
    fn plot_links_follow_the_format() {
        let md = "a.svg) ![x](plots/a.svg)\n![y](plots/b.svg) [z](plots/c.txt) ![w](plots/d.svg";
        assert_eq!(with_format(md, ImageFormat::Svg), md);
        assert_eq!(
            with_format(md, ImageFormat::Png),
            "a.svg) ![x](plots/a.png)\n![y](plots/b.png) [z](plots/c.txt) ![w](plots/d.svg"
        );
    }
}
