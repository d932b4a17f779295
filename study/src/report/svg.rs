//! Minimal deterministic SVG charts for the pipeline report: line panels and a heat map.
//! Hand-written rather than a plotting crate: a few hundred bytes of markup per series,
//! no fonts to find, byte-identical output for identical data.

use std::fmt::Write as _;

const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];
const PW: f64 = 420.0;
const PH: f64 = 220.0;
const MARGIN: f64 = 62.0;

/// One line.
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) points.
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
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

fn nice_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 0.5, hi + 0.5);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Text escaped for SVG character data and attribute values.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Panels in a grid of `cols` columns, with a shared title.
pub fn panels(title: &str, panels: &[Panel], cols: usize) -> String {
    let rows = panels.len().div_ceil(cols);
    let (w, h) = (
        cols as f64 * (PW + MARGIN) + MARGIN,
        rows as f64 * (PH + 2.0 * MARGIN) + 40.0,
    );
    let mut s = String::new();
    let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\" font-size=\"11\">");
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{:.0}\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        esc(title)
    );
    for (k, p) in panels.iter().enumerate() {
        let ox = MARGIN + (k % cols) as f64 * (PW + MARGIN);
        let oy = 40.0 + (k / cols) as f64 * (PH + 2.0 * MARGIN) + 12.0;
        let all = p.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in all {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        let (x0, x1) = if x1 > x0 {
            (x0, x1)
        } else {
            nice_range(x0, x1)
        };
        let (y0, y1) = nice_range(y0, y1);
        let sx = |x: f64| ox + (x - x0) / (x1 - x0) * PW;
        let sy = |y: f64| oy + PH - (y - y0) / (y1 - y0) * PH;
        let _ = writeln!(s, "<rect x=\"{ox:.1}\" y=\"{oy:.1}\" width=\"{PW}\" height=\"{PH}\" fill=\"none\" stroke=\"#888\"/>");
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"12\">{}</text>",
            ox + PW / 2.0,
            oy - 6.0,
            esc(&p.title)
        );
        for i in 0..=4 {
            let f = i as f64 / 4.0;
            let (xv, yv) = (x0 + f * (x1 - x0), y0 + f * (y1 - y0));
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"#444\">{}</text>",
                sx(xv),
                oy + PH + 14.0,
                tick(xv)
            );
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" fill=\"#444\">{}</text>",
                ox - 4.0,
                sy(yv) + 4.0,
                tick(yv)
            );
            let _ = writeln!(
                s,
                "<line x1=\"{ox:.1}\" x2=\"{:.1}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"#eee\"/>",
                ox + PW,
                sy(yv),
                sy(yv)
            );
        }
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            ox + PW / 2.0,
            oy + PH + 30.0,
            esc(&p.x_label)
        );
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {:.1} {:.1})\">{}</text>", ox - 48.0, oy + PH / 2.0, ox - 48.0, oy + PH / 2.0, esc(&p.y_label));
        let mut legend_row = 0.0;
        for (j, ser) in p.series.iter().enumerate() {
            let step = (ser.points.len() / 600).max(1);
            let mut d = String::new();
            for &(x, y) in ser.points.iter().step_by(step) {
                if x.is_finite() && y.is_finite() {
                    let _ = write!(
                        d,
                        "{}{:.1},{:.1}",
                        if d.is_empty() { "M" } else { " L" },
                        sx(x),
                        sy(y.clamp(y0, y1))
                    );
                }
            }
            let color = PALETTE[ser.color.unwrap_or(j) % PALETTE.len()];
            let dash = if ser.dashed {
                " stroke-dasharray=\"5 3\""
            } else {
                ""
            };
            if ser.markers {
                for &(x, y) in ser
                    .points
                    .iter()
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                {
                    let _ = writeln!(
                        s,
                        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{color}\"/>",
                        sx(x),
                        sy(y.clamp(y0, y1))
                    );
                }
            } else {
                let _ = writeln!(
                    s,
                    "<path d=\"{d}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"1.4\"{dash}/>"
                );
            }
            if !ser.legend {
                continue;
            }
            let ly = oy + 14.0 + 13.0 * legend_row;
            legend_row += 1.0;
            let _ = writeln!(s, "<line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{ly:.1}\" y2=\"{ly:.1}\" stroke=\"{color}\" stroke-width=\"2\"{dash}/>", ox + PW - 110.0, ox + PW - 92.0);
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
                ox + PW - 88.0,
                ly + 4.0,
                esc(&ser.name)
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

fn tick(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-2..1e4).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

/// A heat map of z over the grid xs × ys (z row-major, y slowest), blue (low) to red.
pub fn heatmap(
    title: &str,
    x_label: &str,
    y_label: &str,
    xs: &[f64],
    ys: &[f64],
    z: &[f64],
) -> String {
    let (w, h) = (PW + 2.0 * MARGIN + 60.0, PH * 1.6 + 2.0 * MARGIN + 30.0);
    let (ox, oy, pw, ph) = (MARGIN + 10.0, 40.0, PW, PH * 1.6);
    let (lo, hi) = z
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let mut s = String::new();
    let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"sans-serif\" font-size=\"11\">");
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{:.0}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>",
        w / 2.0,
        esc(title)
    );
    let (cw, ch) = (pw / xs.len() as f64, ph / ys.len() as f64);
    for (j, _) in ys.iter().enumerate() {
        for (i, _) in xs.iter().enumerate() {
            let v = z[j * xs.len() + i];
            let f = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
            let (r, g, b) = (
                (255.0 * f) as u8,
                (255.0 * (1.0 - (2.0 * f - 1.0).abs())) as u8,
                (255.0 * (1.0 - f)) as u8,
            );
            let _ = writeln!(s, "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"rgb({r},{g},{b})\"/>", ox + i as f64 * cw, oy + ph - (j + 1) as f64 * ch, cw + 0.3, ch + 0.3);
        }
    }
    let _ = writeln!(s, "<rect x=\"{ox:.1}\" y=\"{oy:.1}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#444\"/>");
    let (x0, x1, y0, y1) = (xs[0], xs[xs.len() - 1], ys[0], ys[ys.len() - 1]);
    for i in 0..=4 {
        let f = i as f64 / 4.0;
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            ox + f * pw,
            oy + ph + 14.0,
            tick(x0 + f * (x1 - x0))
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            ox - 4.0,
            oy + ph - f * ph + 4.0,
            tick(y0 + f * (y1 - y0))
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
        ox + pw / 2.0,
        oy + ph + 30.0,
        esc(x_label)
    );
    let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {:.1} {:.1})\">{}</text>", ox - 40.0, oy + ph / 2.0, ox - 40.0, oy + ph / 2.0, esc(y_label));
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\">max {}</text>",
        ox + pw + 8.0,
        oy + 10.0,
        tick(hi)
    );
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\">min {}</text>",
        ox + pw + 8.0,
        oy + ph,
        tick(lo)
    );
    s.push_str("</svg>\n");
    s
}
