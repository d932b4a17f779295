//! A control surface as MATLAB's `gensurf` shows it: a faceted 3-D mesh in its default
//! view (azimuth −37.5°, elevation 30°), each facet coloured by its height with the heat
//! map's colour bar, painted back to front; masked facets outlined.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{axis, tick};
use super::map::Frame;
use super::{text, ticked, Drawn, Grid, FONT};

/// The 3-D view's size in pixels.
pub(super) const SIZE: (u32, u32) = (820, 620);

/// MATLAB's default 3-D view (`view(3)`): azimuth −37.5°, elevation 30°.
const AZIMUTH_DEG: f64 = -37.5;
/// See [`AZIMUTH_DEG`].
const ELEVATION_DEG: f64 = 30.0;

pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    g: &Grid,
) -> Drawn {
    let Some(fr) = Frame::of(root, title, g)? else {
        return Ok(());
    };
    let (z0, z1, zticks, zstep) = fr.z.clone();
    let frac = |v: f64| fr.frac(v);
    let (nx, ny) = (g.xs.len(), g.ys.len());
    let (x0, x1) = (g.xs[0], g.xs[nx - 1]);
    let (y0, y1) = (g.ys[0], g.ys[ny - 1]);
    let (_, _, xt, xstep) = axis(x0, x1);
    let (_, _, yt, ystep) = axis(y0, y1);
    let within = |t: Vec<f64>, a: f64, b: f64| -> Vec<f64> {
        t.into_iter()
            .filter(|v| *v >= a.min(b) - 1e-12 && *v <= a.max(b) + 1e-12)
            .collect()
    };
    // plotters' 3-D frame: x across, y up, z in depth; the inputs go on x and z.
    let mut chart = ChartBuilder::on(&fr.main)
        .margin(16)
        .build_cartesian_3d(
            ticked(x0..x1, within(xt, x0, x1)),
            ticked(z0..z1, zticks.clone()),
            // Reversed, so that the corner nearest the viewer is (min e, min ė) as in
            // MATLAB's view(3): e rising to the right, ė rising to the back left.
            // Its tick at the nearest corner is left to e's, which stands on the same
            // spot: two labels there would overprint each other.
            ticked(y1..y0, {
                let corner = |t: &f64| (t - y0).abs() <= 1e-9 * (y1 - y0).abs();
                within(yt, y0, y1)
                    .into_iter()
                    .filter(|t| !corner(t))
                    .collect()
            }),
        )
        .map_err(text)?;
    chart.with_projection(|mut p| {
        p.yaw = AZIMUTH_DEG.to_radians();
        p.pitch = ELEVATION_DEG.to_radians();
        p.scale = 0.78;
        p.into_matrix()
    });
    let (xl, zl, yl) = (
        |v: &f64| tick(*v, xstep),
        |v: &f64| tick(*v, zstep),
        |v: &f64| tick(*v, ystep),
    );
    chart
        .configure_axes()
        .x_formatter(&xl)
        .y_formatter(&zl)
        .z_formatter(&yl)
        .label_style((FONT, 13))
        .max_light_lines(0)
        .bold_grid_style(RGBColor(0xdd, 0xdd, 0xdd))
        .axis_panel_style(RGBColor(0xf6, 0xf6, 0xf6))
        .draw()
        .map_err(text)?;
    let mask = |k: usize| {
        g.mask
            .as_ref()
            .is_some_and(|(m, _)| m.get(k).copied().unwrap_or(false))
    };
    let z = |i: usize, j: usize| g.z[j * nx + i].clamp(z0, z1);
    let mut facets = Vec::with_capacity((nx - 1) * (ny - 1));
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let pts: Vec<(f64, f64, f64)> = c
                .iter()
                .map(|&(a, b)| (g.xs[a], z(a, b), g.ys[b]))
                .collect();
            let mean = c.iter().map(|&(a, b)| z(a, b)).sum::<f64>() / 4.0;
            let (cx, cy) = ((g.xs[i] + g.xs[i + 1]) / 2.0, (g.ys[j] + g.ys[j + 1]) / 2.0);
            let depth = chart.as_coord_spec().projected_depth(&cx, &mean, &cy);
            let wrong = c.iter().any(|&(a, b)| mask(b * nx + a));
            facets.push((depth, pts, mean, wrong));
        }
    }
    // Farthest first (plotters' projected depth grows away from the viewer), so nearer
    // facets cover them.
    facets.sort_by_key(|f| std::cmp::Reverse(f.0));
    for (_, pts, mean, wrong) in &facets {
        let (r, gr, b) = super::axes::viridis(frac(*mean));
        let edge = if *wrong {
            RGBColor(0xd6, 0x27, 0x28).stroke_width(2)
        } else {
            BLACK.mix(0.35).stroke_width(1)
        };
        let mut ring = pts.clone();
        ring.push(pts[0]);
        chart
            .draw_series([
                Polygon::new(pts.clone(), RGBColor(r, gr, b).filled()).into_dyn(),
                PathElement::new(ring, edge).into_dyn(),
            ])
            .map_err(text)?;
    }
    // The inputs' names beside their axes, below the floor's front edges.
    let below = |s: &str, p: (f64, f64, f64), h: HPos| {
        Text::new(
            s.to_string(),
            p,
            TextStyle::from((FONT, 14)).pos(Pos::new(h, VPos::Top)),
        )
    };
    let (xm, ym) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let dy = (y1 - y0) * 0.22;
    let dx = (x1 - x0) * 0.22;
    chart
        .draw_series([
            below(&g.x_label, (xm, z0, y0 - dy), HPos::Left),
            below(&g.y_label, (x0 - dx, z0, ym), HPos::Right),
        ])
        .map_err(text)?;
    if let Some((_, label)) = &g.mask {
        let (x, y) = (20, 6);
        fr.foot
            .draw(&Rectangle::new(
                [(x, y), (x + 16, y + 12)],
                RGBColor(0xd6, 0x27, 0x28).stroke_width(2),
            ))
            .map_err(text)?;
        fr.foot
            .draw(&Text::new(
                format!("{label} ({:.1} % of the grid)", g.masked_percent()),
                (x + 24, y),
                (FONT, 14),
            ))
            .map_err(text)?;
    }
    fr.colour_bar(&g.z_label)
}
