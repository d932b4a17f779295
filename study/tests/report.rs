//! The report renderer on a fixed outcome: a small pipeline run (tests/data/
//! pipeline_small.json) whose generated code is stood in for by the core models in single
//! precision, rendered to markdown without stage timings and compared with
//! tests/golden/report_small.md.

use std::path::Path;

use anfis::fis::Fis;
use anfis_firmware::{AxisSteps, FirmwareError, FirmwareLoader, FirmwareRun, Kind};
use anfis_flight::control::ErrorSignals;
use anfis_plot::ImageFormat;
use anfis_study::pipeline::{run, PipelineConfig};
use anfis_study::report::{markdown, render};

use crate::{golden, root, tmpdir};

/// The models of `generated/../models`, evaluated from f32 inputs: what generated eval
/// code computes, up to its single-precision arithmetic. The lut runs are refused, to
/// show how the report lists runs that could not be done.
struct CoreFirmware;

struct CoreSteps {
    fis: [Fis; 2],
    signals: ErrorSignals,
    primed: bool,
}

impl AxisSteps for CoreSteps {
    fn reset(&mut self) -> Result<(), FirmwareError> {
        self.primed = false;
        Ok(())
    }

    fn step(&mut self, sp: [f32; 4], y: [f32; 4]) -> Result<[f32; 4], FirmwareError> {
        let y64 = y.map(|v| v as f64);
        self.signals.setpoint = sp.map(|v| v as f64);
        // The filter primes on the first step, like the generated controller.
        if !self.primed {
            self.signals.reset(y64);
            self.primed = true;
        }
        let (e, de) = self.signals.step(y64);
        Ok(std::array::from_fn(|k| {
            let fis = &self.fis[(k > 0) as usize];
            let mut x = [e[k] as f32 as f64, de[k] as f32 as f64];
            fis.firmware_inputs(&mut x);
            let [lo, hi] = fis.output().range;
            fis.eval(&x).clamp(lo, hi) as f32
        }))
    }
}

impl FirmwareLoader for CoreFirmware {
    fn load(
        &mut self,
        generated: &Path,
        run: FirmwareRun,
    ) -> Result<Box<dyn AxisSteps>, FirmwareError> {
        if run.kind == Kind::Lut {
            return Err(FirmwareError::Load("refused by the test loader".into()));
        }
        let models = generated.join("../models");
        let read = |n: &str| anfis::format::read_model(&models.join(format!("{n}.json"))).unwrap();
        let (alt, att) = (read("altitude"), read("attitude"));
        let f = alt.filter_settings(Path::new("altitude.json")).unwrap();
        Ok(Box::new(CoreSteps {
            fis: [alt.fis, att.fis],
            signals: ErrorSignals::of(&f, [0.0; 4]),
            primed: false,
        }))
    }
}

#[test]
fn report_of_a_small_pipeline_matches_its_golden() {
    let out = tmpdir("report");
    let cfg = PipelineConfig::load(&root().join("tests/data/pipeline_small.json")).unwrap();
    let mut stages = Vec::new();
    let outcome = run(&cfg, &out, &mut CoreFirmware, &mut |s, _| {
        stages.push(s.name)
    })
    .unwrap();
    assert_eq!(
        stages,
        ["collect", "train-z", "train-att", "codegen", "verify"]
    );
    let body = markdown::render(&outcome, false);
    golden("report_small.md", &body);
    // The full report adds only the stage timings, and lists what could not be run.
    let full = render(&outcome, ImageFormat::Svg).unwrap();
    assert!(full.markdown.contains("| stage | seconds |"));
    assert!(!body.contains("| stage | seconds |"));
    assert_eq!(
        outcome.verification.failures.len(),
        2,
        "{:?}",
        outcome.verification.failures
    );
    assert!(body.contains("c-lut: does not load: refused by the test loader"));
    assert!(body.contains("Exit code 2: a run could not be done"));
    assert!(full.json.contains("\"verdict\""));
    assert!(full.json.contains("\"fidelity\""));
    assert!(full.plots.iter().any(|(n, _)| n == "case-1-states.svg"));
    // The plots are a pure function of the report data: two of them, byte for byte.
    for name in ["altitude-surface.svg", "case-1-states.svg"] {
        let (_, svg) = full.plots.iter().find(|(n, _)| n == name).unwrap();
        golden(
            &format!("report_small_{name}"),
            std::str::from_utf8(svg).unwrap(),
        );
    }
    html_page(&out, &full);
    png_report(&outcome, &full);
}

/// `--plots-format png`: the same figures as PNG files of the SVGs' size, the same bytes
/// on a second render, linked from the Markdown and embedded in the page as data.
fn png_report(outcome: &anfis_study::pipeline::Outcome, svg: &anfis_study::report::Report) {
    let png = render(outcome, ImageFormat::Png).unwrap();
    assert_eq!(png.plots.len(), svg.plots.len());
    assert_eq!(
        png,
        render(outcome, ImageFormat::Png).unwrap(),
        "PNG output is deterministic"
    );
    for ((pn, pb), (sn, sb)) in png.plots.iter().zip(&svg.plots) {
        assert_eq!(pn.strip_suffix(".png"), sn.strip_suffix(".svg"));
        let info = png::Decoder::new(std::io::Cursor::new(&pb[..]))
            .read_info()
            .unwrap()
            .info()
            .clone();
        let svg = std::str::from_utf8(sb).unwrap();
        let size = format!("width=\"{}\" height=\"{}\"", info.width, info.height);
        assert!(svg.starts_with(&format!("<svg {size}")), "{pn}: {size}");
    }
    // Every pixel row is drawn: not a blank image, and text is rasterised (dark pixels).
    let (_, surface) = png
        .plots
        .iter()
        .find(|(n, _)| n == "altitude-surface.png")
        .unwrap();
    let mut reader = png::Decoder::new(std::io::Cursor::new(&surface[..]))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buf).unwrap();
    let dark = buf.chunks(3).filter(|p| p.iter().all(|c| *c < 60)).count();
    let white = buf
        .chunks(3)
        .filter(|p| p.iter().all(|c| *c == 255))
        .count();
    assert!(
        dark > 500 && white > buf.len() / 3 / 10,
        "dark {dark}, white {white}"
    );
    let images = png.markdown.matches("](plots/").count();
    assert_eq!(images, png.markdown.matches(".png)").count());
    assert_eq!(png.markdown.matches(".svg)").count(), 0);
    assert_eq!(
        png.html.matches("<img alt=\"").count(),
        images,
        "every plot embedded"
    );
    assert_eq!(
        png.html.matches("src=\"data:image/png;base64,").count(),
        images
    );
    assert!(!png.html.contains("http") && !png.html.contains("<script"));
}

/// `report.html` is the Markdown as one page: every plot inline, no script, no network;
/// in a real browser it loads without console errors and every plot has a box.
fn html_page(out: &Path, full: &anfis_study::report::Report) {
    let images = full.markdown.matches("](plots/").count();
    assert_eq!(
        full.html.matches("<figure class=\"plot\"><svg").count(),
        images
    );
    // No script, and nothing fetched: the only URL is the SVG namespace.
    assert!(!full.html.contains("<script"));
    assert_eq!(
        full.html.matches("http").count(),
        full.html.matches("http://www.w3.org/2000/svg").count()
    );
    assert!(!full.html.contains("<img") && !full.html.contains("src=\""));
    // plotters writes no ids: several inline SVGs cannot clash in one page.
    assert!(!full.html.contains(" id=\""));
    anfis_study::report::write(out, full).unwrap();
    let page = out.join("report.html");
    let Some(browser) = anfis_study::report::browser::chromium() else {
        assert!(
            std::env::var("CI").is_err(),
            "Chromium is missing; .ci/run installs it"
        );
        eprintln!("skipped: no Chromium to render report.html");
        return;
    };
    let (_, log) = anfis_study::report::browser::headless(
        &browser,
        &page,
        &["--enable-logging=stderr", "--v=0", "--dump-dom"],
    )
    .unwrap();
    let console: Vec<&str> = log.lines().filter(|l| l.contains("CONSOLE")).collect();
    assert!(console.is_empty(), "console messages: {console:?}");
    // A copy that measures every plot once loaded and puts the counts in its title.
    let probe = out.join("probe.html");
    let script = "<script>addEventListener('load',()=>{const s=[...document.querySelectorAll('figure.plot svg')];const empty=s.filter(v=>{const r=v.getBoundingClientRect(),b=v.getBBox();return !(r.width>0&&r.height>0&&b.width>0&&b.height>0)}).length;document.title='PLOTS '+s.length+' EMPTY '+empty;});</script>";
    std::fs::write(
        &probe,
        full.html.replace("</body>", &format!("{script}</body>")),
    )
    .unwrap();
    let (dom, _) = anfis_study::report::browser::headless(
        &browser,
        &probe,
        &["--dump-dom", "--virtual-time-budget=5000"],
    )
    .unwrap();
    assert!(
        dom.contains(&format!("<title>PLOTS {images} EMPTY 0</title>")),
        "{}",
        dom.lines()
            .find(|l| l.contains("<title>"))
            .unwrap_or("no title")
    );
    let png = out.join("report.png");
    assert!(anfis_study::report::browser::screenshot(&page, &png).unwrap());
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000,
        "{} bytes",
        bytes.len()
    );
}
