//! Panels of lines: round 1-2-5 ticks with labels to the step's decimals, axis names with
//! units, a legend for every labelled series, a log y axis for costs spanning decades.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{axis, finite_range, log_axis, step_for, tick};
use super::{colour, text, ticked, Chart2d, Drawn, Panel, Series, FONT};

/// One panel's size in pixels.
pub(super) const PANEL: (u32, u32) = (540, 320);

/// Points drawn per series at most: a flight of 10⁴ rows is thinned evenly.
const MAX_POINTS: usize = 600;

/// `panels` in a grid of `cols` columns under `title`.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
    cols: usize,
    raster: bool,
) -> Drawn {
    let body = root.titled(title, (FONT, 20)).map_err(text)?;
    let cols = cols.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(cols).max(1);
    for (p, area) in panels.iter().zip(body.split_evenly((rows, cols))) {
        panel(&area, p, raster)?;
    }
    Ok(())
}

/// An axis as drawn: its ends, its ticks and the step their labels are written to.
struct Axis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    step: f64,
    log: bool,
}

impl Axis {
    /// The x axis spans the data exactly (time runs edge to edge), with the round ticks
    /// inside it.
    fn x(range: Option<(f64, f64)>) -> Axis {
        match range {
            Some((lo, hi)) if hi - lo > 1e-12 => {
                let step = step_for(hi - lo, 5.0);
                let first = (lo / step).ceil() * step;
                let count = ((hi - first) / step + 1e-9).floor().max(0.0) as usize;
                let ticks = (0..=count.min(50))
                    .map(|k| first + k as f64 * step)
                    .collect();
                Axis {
                    lo,
                    hi,
                    ticks,
                    step,
                    log: false,
                }
            }
            r => Axis::rounded(r, false),
        }
    }

    /// The y axis: a fixed range, a log axis, or the data widened to round ends.
    fn y(p: &Panel, range: Option<(f64, f64)>) -> Axis {
        if let Some((lo, hi)) = p.y_range {
            let (_, _, ticks, step) = axis(lo, hi);
            let ticks = ticks
                .into_iter()
                .filter(|t| *t >= lo - 1e-12 && *t <= hi + 1e-12);
            return Axis {
                lo,
                hi,
                ticks: ticks.collect(),
                step,
                log: false,
            };
        }
        let log = p.log_y && range.is_some_and(|(lo, hi)| lo > 0.0 && hi / lo > 10.0);
        Axis::rounded(range, log)
    }

    fn rounded(range: Option<(f64, f64)>, log: bool) -> Axis {
        let (lo, hi) = range.unwrap_or((f64::NAN, f64::NAN));
        let (lo, hi, ticks, step) = if log { log_axis(lo, hi) } else { axis(lo, hi) };
        Axis {
            lo,
            hi,
            ticks,
            step,
            log,
        }
    }

    /// A value in the chart's (possibly log) coordinate.
    fn to_chart(&self, v: f64) -> f64 {
        let v = v.clamp(self.lo, self.hi);
        if self.log {
            v.log10()
        } else {
            v
        }
    }

    /// A tick label for a chart coordinate.
    fn label(&self, c: f64) -> String {
        if self.log {
            let v = 10f64.powf(c);
            tick(v, v)
        } else {
            tick(c, self.step)
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.to_chart(self.lo)..self.to_chart(self.hi)
    }

    fn keys(&self) -> Vec<f64> {
        self.ticks.iter().map(|t| self.to_chart(*t)).collect()
    }
}

fn panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel, raster: bool) -> Drawn {
    let finite = || {
        p.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let xa = Axis::x(finite_range(finite().map(|q| q.0)));
    let ya = Axis::y(p, finite_range(finite().map(|q| q.1)));
    let y_label = format!("{}{}", p.y_label, if ya.log { " (log)" } else { "" });
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 16))
        .margin(8)
        .margin_right(18)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(ticked(xa.range(), xa.keys()), ticked(ya.range(), ya.keys()))
        .map_err(text)?;
    let (xl, yl) = (|c: &f64| xa.label(*c), |c: &f64| ya.label(*c));
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&y_label)
        .x_label_formatter(&xl)
        .y_label_formatter(&yl)
        .bold_line_style(RGBColor(0xe8, 0xe8, 0xe8))
        .axis_style(RGBColor(0x88, 0x88, 0x88))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(text)?;
    let mut labelled = false;
    for (j, s) in p.series.iter().enumerate() {
        let step = (s.points.len() / MAX_POINTS).max(1);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .step_by(if s.markers { 1 } else { step })
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| (xa.to_chart(x), ya.to_chart(y)))
            .collect();
        labelled |= series(&mut chart, s, colour(s.color.unwrap_or(j)), pts, raster)?;
    }
    chart
        .draw_series(
            p.notes
                .iter()
                .filter(|n| n.0.is_finite() && n.1.is_finite())
                .map(|(x, y, t)| {
                    // Centred over its point, but kept inside the chart near an end (an
                    // MF peaking at the range's edge would cover the axis' labels).
                    let f = (x - xa.lo) / (xa.hi - xa.lo);
                    let h = if f < 0.1 {
                        HPos::Left
                    } else if f > 0.9 {
                        HPos::Right
                    } else {
                        HPos::Center
                    };
                    let at = (xa.to_chart(*x), ya.to_chart(*y));
                    Text::new(
                        t.clone(),
                        at,
                        TextStyle::from((FONT, 13)).pos(Pos::new(h, VPos::Bottom)),
                    )
                }),
        )
        .map_err(text)?;
    if labelled {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(0xbb, 0xbb, 0xbb))
            .label_font((FONT, 13))
            .draw()
            .map_err(text)?;
    }
    Ok(())
}

/// Draws one series; whether it went into the legend. On a bitmap, a line is drawn as
/// separate segments: plotters' bitmap backend joins a thick polyline with unbounded
/// miters, which spike far out of the chart where a noisy signal turns sharply (a
/// flight log's controller output); single segments have no joins. Dashes stay one
/// pixel wide there for the same reason.
fn series<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    s: &Series,
    c: RGBColor,
    pts: Vec<(f64, f64)>,
    raster: bool,
) -> Result<bool, String> {
    let style = c.stroke_width(if s.markers { 1 } else { 2 });
    let dash = c.stroke_width(if raster { 1 } else { 2 });
    let anno = if s.markers {
        chart
            .draw_series(pts.into_iter().map(|q| Circle::new(q, 3, c.filled())))
            .map_err(text)?
    } else if s.dashed {
        chart
            .draw_series(DashedLineSeries::new(pts, 6, 4, dash))
            .map_err(text)?
    } else if raster {
        let segments = pts.windows(2).map(|w| PathElement::new(w.to_vec(), style));
        chart.draw_series(segments).map_err(text)?
    } else {
        chart
            .draw_series(LineSeries::new(pts, style))
            .map_err(text)?
    };
    if !s.legend || s.name.is_empty() {
        return Ok(false);
    }
    let anno = anno.label(s.name.clone());
    if s.markers {
        anno.legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
    } else if s.dashed {
        anno.legend(move |(x, y)| {
            plotters::element::DashedPathElement::new(vec![(x, y), (x + 20, y)], 5, 3, dash)
        });
    } else {
        anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    Ok(true)
}
