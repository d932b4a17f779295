//! Figures as data, drawn with [plotters]: panels of lines, heat maps with contours and a
//! colour bar, and `gensurf`-like 3-D surfaces, each rendered to SVG (for Markdown and
//! HTML) or PNG.
//!
//! Why plotters: a maintained plotting crate with SVG and bitmap backends behind one
//! drawing API, so one function draws both formats. Text is laid out and (for PNG)
//! rasterised with DejaVu Sans embedded in the binary (the `dejavu` crate), never a
//! system font: the same figure gives the same bytes on any machine, which the golden
//! files hold. A figure is a pure function of its data; nothing here knows the pipeline.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod axes;
mod lines;
mod map;
mod surface;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The palette of line colours (matplotlib's tab10 order).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x17, 0xbe, 0xcf),
];

/// The one font family every figure uses (registered from the embedded DejaVu Sans).
const FONT: &str = "sans-serif";

/// An image format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImageFormat {
    /// Scalable, inlined into report.html.
    #[default]
    Svg,
    /// A bitmap, for viewers without SVG.
    Png,
}

impl ImageFormat {
    /// The formats and their names (the file extensions), as `--plots-format` takes them.
    pub const ALL: [(ImageFormat, &'static str); 2] =
        [(ImageFormat::Svg, "svg"), (ImageFormat::Png, "png")];

    /// The format named `name`.
    pub fn parse(name: &str) -> Option<ImageFormat> {
        ImageFormat::ALL
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(f, _)| *f)
    }

    /// The file extension (and name).
    pub fn ext(self) -> &'static str {
        ImageFormat::ALL
            .iter()
            .find(|(f, _)| *f == self)
            .map_or("svg", |(_, n)| n)
    }
}

/// One line.
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed.
    pub dashed: bool,
    /// Palette index (default: the series' position).
    pub color: Option<usize>,
    /// Listed in the legend.
    pub legend: bool,
    /// Drawn as dots at the points instead of a line.
    pub markers: bool,
}

impl Series {
    /// A solid, legend-listed series in the next palette colour.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            dashed: false,
            color: None,
            legend: true,
            markers: false,
        }
    }
}

/// One panel of lines.
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// x axis label, with its unit.
    pub x_label: String,
    /// y axis label, with its unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// A log y axis where the values are positive and span more than a decade (a cost
    /// curve); a linear one otherwise.
    pub log_y: bool,
    /// A fixed y range instead of the data's (membership: [0, 1]).
    pub y_range: Option<(f64, f64)>,
    /// Text written at data points (an MF's name at its peak, as `plotmf` does).
    pub notes: Vec<(f64, f64, String)>,
}

impl Panel {
    /// A linear panel over the data's range, without notes.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            log_y: false,
            y_range: None,
            notes: Vec::new(),
        }
    }
}

/// A function of two inputs sampled on a grid, with the cells to mark.
pub struct Grid {
    /// The x input's name and unit.
    pub x_label: String,
    /// The y input's name and unit.
    pub y_label: String,
    /// The value's name and unit (the colour bar's label).
    pub z_label: String,
    /// Grid positions along x (increasing).
    pub xs: Vec<f64>,
    /// Grid positions along y (increasing).
    pub ys: Vec<f64>,
    /// z at (xs[i], ys[j]) at index j·nx + i.
    pub z: Vec<f64>,
    /// Cells to hatch (heat map) or outline (3-D), and the legend saying what they are.
    pub mask: Option<(Vec<bool>, String)>,
}

impl Grid {
    /// Whether the grid can be drawn: at least 2 × 2 points, a value for each.
    fn drawable(&self) -> bool {
        self.xs.len() >= 2 && self.ys.len() >= 2 && self.z.len() == self.xs.len() * self.ys.len()
    }

    /// The share of masked grid points, in percent.
    fn masked_percent(&self) -> f64 {
        self.mask.as_ref().map_or(0.0, |(m, _)| {
            100.0 * m.iter().filter(|b| **b).count() as f64 / m.len().max(1) as f64
        })
    }
}

/// A figure: what to draw, without how.
pub enum Figure {
    /// Panels of lines in a grid of `cols` columns under one title.
    Panels {
        /// The shared title.
        title: String,
        /// The panels, row by row.
        panels: Vec<Panel>,
        /// Panels per row.
        cols: usize,
    },
    /// A heat map (viridis) with contour lines at the colour bar's ticks.
    Map {
        /// The title.
        title: String,
        /// The data.
        grid: Grid,
    },
    /// A shaded 3-D surface as MATLAB's `gensurf` shows it.
    Surface {
        /// The title.
        title: String,
        /// The data.
        grid: Grid,
    },
}

/// A figure plotters could not draw.
#[derive(Debug, thiserror::Error)]
#[error("plot `{figure}`: {why}")]
pub struct PlotError {
    /// The figure's title.
    pub figure: String,
    /// What plotters reported.
    pub why: String,
}

/// The drawing result inside this module: plotters' error as text.
type Drawn = Result<(), String>;

/// A 2-D chart whose axes carry the ticks we chose.
type Chart2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<Ticked, Ticked>>;

/// An f64 axis whose ticks are ours (round 1-2-5 steps, [`axes`]) rather than plotters'
/// own, with no minor grid lines. (plotters' `WithKeyPoints` does the same but drops the
/// axis' label formatting, which the charts set per axis.)
#[derive(Clone)]
struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

/// The axis over `range` with `ticks`.
fn ticked(range: std::ops::Range<f64>, ticks: Vec<f64>) -> Ticked {
    Ticked {
        inner: range.into(),
        ticks,
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        // Bold points are the ticks; light (minor) points are none.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

impl Figure {
    /// The figure's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        match self {
            Figure::Panels { panels, cols, .. } => {
                let cols = (*cols).clamp(1, panels.len().max(1));
                let rows = panels.len().div_ceil(cols).max(1);
                (
                    cols as u32 * lines::PANEL.0,
                    rows as u32 * lines::PANEL.1 + 40,
                )
            }
            Figure::Map { .. } => map::SIZE,
            Figure::Surface { .. } => surface::SIZE,
        }
    }

    fn title(&self) -> &str {
        match self {
            Figure::Panels { title, .. }
            | Figure::Map { title, .. }
            | Figure::Surface { title, .. } => title,
        }
    }

    /// The figure as an SVG document or a PNG file.
    pub fn render(&self, format: ImageFormat) -> Result<Vec<u8>, PlotError> {
        register_font();
        let (w, h) = self.size();
        let err = |why: String| PlotError {
            figure: self.title().to_string(),
            why,
        };
        match format {
            ImageFormat::Svg => {
                let mut s = String::new();
                self.draw(
                    SVGBackend::with_string(&mut s, (w, h)).into_drawing_area(),
                    false,
                )
                .map_err(err)?;
                s.push('\n');
                Ok(s.into_bytes())
            }
            ImageFormat::Png => {
                let mut rgb = vec![255u8; w as usize * h as usize * 3];
                self.draw(
                    BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(),
                    true,
                )
                .map_err(err)?;
                encode_png(&rgb, w, h).map_err(err)
            }
        }
    }

    /// Draws the figure; `raster` for the bitmap backend (see [`lines`] on thick lines).
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>, raster: bool) -> Drawn {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        match self {
            Figure::Panels {
                title,
                panels,
                cols,
            } => lines::draw(&root, title, panels, *cols, raster)?,
            Figure::Map { title, grid } => map::draw(&root, title, grid)?,
            Figure::Surface { title, grid } => surface::draw(&root, title, grid)?,
        }
        root.present().map_err(|e| e.to_string())
    }
}

/// `rgb` (w × h, 8-bit RGB rows) as a PNG file.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Registers the embedded DejaVu Sans as [`FONT`], once per process.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType file shipped by the crate; a failure would leave
        // text unmeasured, which every render then reports as an error.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// The palette colour of series `k`.
fn colour(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// A plotters error as text.
fn text<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(xs: Vec<f64>, ys: Vec<f64>, z: Vec<f64>, mask: Vec<bool>) -> Grid {
        Grid {
            x_label: "e".into(),
            y_label: "de".into(),
            z_label: "u".into(),
            xs,
            ys,
            z,
            mask: Some((mask, "marked".into())),
        }
    }

    /// Degenerate data draws (or draws nothing) in both formats: no panic, no error.
    #[test]
    fn degenerate_figures_render() {
        let nan = f64::NAN;
        let panel = |series: Vec<Series>, log_y: bool| {
            let mut p = Panel::new("p", "x", "y", series);
            p.log_y = log_y;
            p.notes = vec![(nan, 1.0, "n".into()), (0.0, 1.0, "m".into())];
            p
        };
        let figures = vec![
            Figure::Panels {
                title: "none".into(),
                panels: Vec::new(),
                cols: 0,
            },
            Figure::Panels {
                title: "odd".into(),
                panels: vec![
                    panel(Vec::new(), false),
                    panel(
                        vec![Series::line("nan", vec![(nan, nan), (1.0, nan)])],
                        true,
                    ),
                    panel(vec![Series::line("one", vec![(1.0, 2.0)])], false),
                    panel(
                        vec![Series::line("neg", vec![(0.0, -1.0), (1.0, 1e300)])],
                        true,
                    ),
                    panel(vec![Series::line("inf", vec![(0.0, f64::INFINITY)])], false),
                ],
                cols: 7,
            },
            Figure::Map {
                title: "tiny".into(),
                grid: grid(vec![0.0], vec![0.0], vec![1.0], vec![true]),
            },
            Figure::Map {
                title: "flat, NaN, short mask".into(),
                grid: grid(
                    vec![0.0, 1.0],
                    vec![0.0, 1.0],
                    vec![1.0, 1.0, nan, 1.0],
                    vec![true],
                ),
            },
            Figure::Surface {
                title: "missing values".into(),
                grid: grid(vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0], Vec::new()),
            },
            Figure::Surface {
                title: "NaN".into(),
                grid: grid(vec![0.0, 1.0], vec![0.0, 1.0], vec![nan; 4], vec![true; 4]),
            },
        ];
        for f in &figures {
            let svg = f.render(ImageFormat::Svg).unwrap();
            assert!(svg.starts_with(b"<svg"), "{}", f.title());
            let png = f.render(ImageFormat::Png).unwrap();
            assert!(png.starts_with(b"\x89PNG"), "{}", f.title());
        }
    }

    /// Text from user files reaches the SVG as character data, escaped.
    #[test]
    fn text_is_escaped_and_output_repeatable() {
        let f = Figure::Panels {
            title: "a <b> & \"c\"".into(),
            panels: vec![Panel::new(
                "</text><script>",
                "x",
                "y",
                vec![Series::line("<&>", vec![(0.0, 0.0), (1.0, 1.0)])],
            )],
            cols: 1,
        };
        let svg = String::from_utf8(f.render(ImageFormat::Svg).unwrap()).unwrap();
        assert!(!svg.contains("<script") && !svg.contains("<b>"), "{svg}");
        assert!(svg.contains("a &lt;b&gt; &amp;") && svg.contains("&lt;&amp;&gt;"));
        assert_eq!(f.render(ImageFormat::Svg).unwrap(), svg.into_bytes());
        assert_eq!(
            f.render(ImageFormat::Png).unwrap(),
            f.render(ImageFormat::Png).unwrap()
        );
    }

    /// A sharply turning signal drawn on a bitmap stays inside its chart (plotters'
    /// thick polylines spike out at sharp joins; see `lines::series`).
    #[test]
    fn a_zigzag_stays_inside_its_chart_on_a_bitmap() {
        let zigzag = (0..600)
            .map(|k| (k as f64, if k % 2 == 0 { -1.0 } else { 1.0 }))
            .collect();
        let mut series = Series::line("z", zigzag);
        series.legend = false;
        let f = Figure::Panels {
            title: String::new(),
            panels: vec![Panel::new("", "t", "u", vec![series])],
            cols: 1,
        };
        let png = f.render(ImageFormat::Png).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&png[..]))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        let (w, _) = f.size();
        let blue = |p: &[u8]| p[2] > 150 && p[0] < 100;
        // The axis ends are rounded past ±1 (to ±1.5 here): the top 40 rows, above the
        // chart's ceiling, hold no line.
        let spiked = buf
            .chunks(3)
            .enumerate()
            .filter(|(k, p)| k / w as usize <= 40 && blue(p))
            .count();
        assert_eq!(spiked, 0);
        let drawn = buf.chunks(3).filter(|p| blue(p)).count();
        assert!(drawn > 10_000, "{drawn}");
    }

    #[test]
    fn formats_by_name() {
        for (f, name) in ImageFormat::ALL {
            assert_eq!(ImageFormat::parse(name), Some(f));
            assert_eq!(f.ext(), name);
        }
        assert_eq!(ImageFormat::parse("gif"), None);
    }
}
