//! Heat maps: each grid point a cell coloured by its value (viridis), contour lines at
//! the colour bar's ticks (the contour view), masked cells hatched, a colour bar with
//! values — the bar shared with the 3-D surface.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{axis, contours, finite_range, tick, viridis};
use super::{text, ticked, Chart2d, Drawn, Grid, FONT};

/// The heat map's size in pixels.
pub(super) const SIZE: (u32, u32) = (720, 580);

/// Width of the colour bar's strip at the right.
pub(super) const BAR: u32 = 100;

/// The value axis of `z`: round ends and ticks over its finite range.
pub(super) fn value_axis(z: &[f64]) -> (f64, f64, Vec<f64>, f64) {
    let (lo, hi) = finite_range(z.iter().copied()).unwrap_or((f64::NAN, f64::NAN));
    axis(lo, hi)
}

/// The cell edges around grid positions `v`: midpoints between neighbours, the ends half
/// a step out.
fn edges(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(v[0] - (v[1] - v[0]) / 2.0);
    e.extend(v.windows(2).map(|w| (w[0] + w[1]) / 2.0));
    e.push(v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0);
    e
}

/// The value at fractional grid position `t` along `v`.
fn at(v: &[f64], t: f64) -> f64 {
    let k = (t.floor().max(0.0) as usize).min(v.len() - 2);
    v[k] + (t - k as f64) * (v[k + 1] - v[k])
}

fn rgb(f: f64) -> RGBColor {
    let (r, g, b) = viridis(f);
    RGBColor(r, g, b)
}

/// A grid figure's parts under its title: the plot, the colour bar's strip at the right,
/// the legend's strip below, and the value axis (ends, ticks, step) the bar shows.
pub(super) struct Frame<DB: DrawingBackend> {
    pub main: DrawingArea<DB, Shift>,
    pub bar: DrawingArea<DB, Shift>,
    pub foot: DrawingArea<DB, Shift>,
    pub z: (f64, f64, Vec<f64>, f64),
}

impl<DB: DrawingBackend> Frame<DB> {
    /// The frame of `g` under `title`; `None` (the title alone) when `g` cannot be drawn.
    pub fn of(
        root: &DrawingArea<DB, Shift>,
        title: &str,
        g: &Grid,
    ) -> Result<Option<Self>, String> {
        let body = root.titled(title, (FONT, 19)).map_err(text)?;
        if !g.drawable() {
            return Ok(None);
        }
        let (main, bar) = body.split_horizontally(body.dim_in_pixel().0 - BAR);
        let (main, foot) = main.split_vertically(main.dim_in_pixel().1 - 30);
        Ok(Some(Frame {
            main,
            bar,
            foot,
            z: value_axis(&g.z),
        }))
    }

    /// Where v falls on the value axis, 0 to 1 (½ on a flat one).
    pub fn frac(&self, v: f64) -> f64 {
        let (z0, z1) = (self.z.0, self.z.1);
        if z1 > z0 {
            (v - z0) / (z1 - z0)
        } else {
            0.5
        }
    }

    /// The colour bar of the value axis, named `label`.
    pub fn colour_bar(&self, label: &str) -> Drawn {
        let (z0, z1, ticks, step) = &self.z;
        colour_bar(&self.bar, (*z0, *z1, ticks, *step), label)
    }
}

pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    g: &Grid,
) -> Drawn {
    let Some(fr) = Frame::of(root, title, g)? else {
        return Ok(());
    };
    let (main, foot) = (&fr.main, &fr.foot);
    let zticks = &fr.z.2;
    let frac = |v: f64| fr.frac(v);
    let (ex, ey) = (edges(&g.xs), edges(&g.ys));
    let (nx, ny) = (g.xs.len(), g.ys.len());
    let inside = |v: &[f64], e: &[f64]| {
        let (_, _, t, step) = axis(v[0], v[v.len() - 1]);
        let (a, b) = (e[0].min(e[e.len() - 1]), e[0].max(e[e.len() - 1]));
        (
            t.into_iter()
                .filter(|t| *t >= a && *t <= b)
                .collect::<Vec<_>>(),
            step,
        )
    };
    let ((xt, xstep), (yt, ystep)) = (inside(&g.xs, &ex), inside(&g.ys, &ey));
    let mut chart = ChartBuilder::on(main)
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(ticked(ex[0]..ex[nx], xt), ticked(ey[0]..ey[ny], yt))
        .map_err(text)?;
    let (xl, yl) = (|v: &f64| tick(*v, xstep), |v: &f64| tick(*v, ystep));
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&g.x_label)
        .y_desc(&g.y_label)
        .x_label_formatter(&xl)
        .y_label_formatter(&yl)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(text)?;
    let cells = (0..ny).flat_map(|j| (0..nx).map(move |i| (i, j)));
    chart
        .draw_series(cells.clone().map(|(i, j)| {
            let c = rgb(frac(g.z[j * nx + i]));
            Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], c.filled())
        }))
        .map_err(text)?;
    // Contour lines thin and white over the colours, so the colour bar's levels can be
    // followed across the map.
    let lines = contours(nx, ny, &g.z, zticks);
    let white = WHITE.mix(0.75).stroke_width(1);
    chart
        .draw_series(lines.iter().map(|[a, b]| {
            PathElement::new(
                vec![
                    (at(&g.xs, a.0), at(&g.ys, a.1)),
                    (at(&g.xs, b.0), at(&g.ys, b.1)),
                ],
                white,
            )
        }))
        .map_err(text)?;
    if let Some((m, label)) = &g.mask {
        let hatched = cells.filter(|(i, j)| m.get(j * nx + i).copied().unwrap_or(false));
        for (i, j) in hatched {
            hatch(&mut chart, [ex[i], ex[i + 1]], [ey[j], ey[j + 1]])?;
        }
        legend(foot, label, g.masked_percent())?;
    }
    fr.colour_bar(&g.z_label)
}

/// Diagonal hatching over one cell: a stroke corner to corner, white under black so it
/// reads on dark and light colours; adjacent cells' strokes join into stripes.
fn hatch<DB: DrawingBackend>(chart: &mut Chart2d<'_, DB>, x: [f64; 2], y: [f64; 2]) -> Drawn {
    for style in [WHITE.mix(0.8).stroke_width(3), BLACK.stroke_width(1)] {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x[0], y[0]), (x[1], y[1])],
                style,
            )))
            .map_err(text)?;
    }
    Ok(())
}

/// The hatch's legend under the map: a hatched swatch, what it marks and how much.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, label: &str, share: f64) -> Drawn {
    let (x, y) = (76, 8);
    area.draw(&Rectangle::new(
        [(x, y), (x + 16, y + 12)],
        RGBColor(0x88, 0x88, 0x88).filled(),
    ))
    .map_err(text)?;
    for (style, width) in [(WHITE, 3), (BLACK, 1)] {
        area.draw(&PathElement::new(
            vec![(x, y + 12), (x + 12, y)],
            style.stroke_width(width),
        ))
        .map_err(text)?;
    }
    area.draw(&Text::new(
        format!("{label} ({share:.1} % of the grid)"),
        (x + 24, y),
        (FONT, 14),
    ))
    .map_err(text)
}

/// A vertical viridis colour bar over the value axis (z0, z1, ticks, step): 64 bands,
/// round ticks with their values, the quantity named beside it.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (z0, z1, ticks, step): (f64, f64, &[f64], f64),
    label: &str,
) -> Drawn {
    let mut bar = ChartBuilder::on(area)
        .caption(label, (FONT, 15))
        .margin_top(12)
        .margin_bottom(82)
        .margin_right(30)
        .set_label_area_size(LabelAreaPosition::Right, 44)
        .build_cartesian_2d(ticked(0.0..1.0, Vec::new()), ticked(z0..z1, ticks.to_vec()))
        .map_err(text)?;
    // A space apart from the tick marks (the bitmap backend sets labels flush to them).
    let zl = |v: &f64| format!(" {}", tick(*v, step));
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&zl)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(text)?;
    let dz = (z1 - z0) / 64.0;
    bar.draw_series((0..64).map(|k| {
        let (a, b) = (z0 + k as f64 * dz, z0 + (k + 1) as f64 * dz);
        Rectangle::new([(0.0, a), (1.0, b)], rgb((k as f64 + 0.5) / 64.0).filled())
    }))
    .map_err(text)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_centred_on_the_grid() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), [-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(at(&[0.0, 1.0, 3.0], 1.5), 2.0);
        assert_eq!(at(&[0.0, 1.0, 3.0], 2.0), 3.0);
    }
}
