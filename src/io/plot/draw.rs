//! The drawing of a [`Figure`] on any plotters backend, and its two encodings (SVG text, PNG bytes).

use super::{tick_label, viridis, Area, Chart, ColorBar, Figure, Legend, Rgb, Series};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::OnceLock;

/// The family every text is drawn in (the SVG names it; the PNG uses [`FONT_BYTES`] registered under it).
const FONT: &str = "sans-serif";
/// DejaVu Sans, cut down (`fonts/README.md`).
const FONT_BYTES: &[u8] = include_bytes!("../../../fonts/DejaVuSans-plot.ttf");

/// Margin around a chart (px).
pub(super) const MARGIN: u32 = 8;
/// Height of the x-axis label area (tick labels and axis label, px).
pub(super) const X_LABEL_AREA: u32 = 44;
/// Width of the y-axis label area (px).
pub(super) const Y_LABEL_AREA: u32 = 64;
/// Font sizes (plotters' units; the SVG writes `font-size` = size / 1.24).
const TITLE_SIZE: f64 = 20.0;
const CAPTION_SIZE: f64 = 17.0;
const DESC_SIZE: f64 = 16.0;
const LABEL_SIZE: f64 = 14.0;

/// Registers the shipped font once.
fn font() -> Result<(), String> {
    static READY: OnceLock<Result<(), String>> = OnceLock::new();
    READY
        .get_or_init(|| {
            plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "the shipped font fonts/DejaVuSans-plot.ttf does not load".to_string())
        })
        .clone()
}

/// The SVG text of `fig`.
pub(super) fn svg(fig: &Figure) -> Result<String, String> {
    font()?;
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, fig.size).into_drawing_area();
        figure(fig, &root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(s)
}

/// The PNG bytes of `fig` (8-bit RGB).
pub(super) fn png(fig: &Figure) -> Result<Vec<u8>, String> {
    font()?;
    let (w, h) = fig.size;
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, fig.size).into_drawing_area();
        figure(fig, &root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Best);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut wr = enc.write_header().map_err(|e| e.to_string())?;
        wr.write_image_data(&rgb).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The sub-area `a` (fractions) of `body`.
fn sub<DB: DrawingBackend>(body: &DrawingArea<DB, Shift>, a: &Area) -> DrawingArea<DB, Shift> {
    let (w, h) = body.dim_in_pixel();
    let (x0, y0) = ((a[0] * w as f64).round(), (a[1] * h as f64).round());
    let (x1, y1) = ((a[2] * w as f64).round(), (a[3] * h as f64).round());
    body.clone().shrink(
        (x0 as i32, y0 as i32),
        ((x1 - x0).max(1.0) as u32, (y1 - y0).max(1.0) as u32),
    )
}

fn figure<DB: DrawingBackend>(fig: &Figure, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let body = if fig.title.is_empty() {
        root.clone()
    } else {
        root.titled(&fig.title, (FONT, TITLE_SIZE)).map_err(err)?
    };
    for (c, a) in &fig.panels {
        chart(c, &sub(&body, a))?;
    }
    if let Some((bar, a)) = &fig.colorbar {
        colorbar(bar, &sub(&body, a))?;
    }
    Ok(())
}

/// Data bounds of the finite points of `c` (a unit square when there are none).
fn bounds(c: &Chart) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in c.series.iter().flat_map(|s| s.points.iter()) {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        return (0.0, 1.0, 0.0, 1.0);
    }
    (x0, x1, y0, y1)
}

/// The axis ranges of `c` drawn on a plotting area of `pw` × `ph` px.
pub(super) fn ranges(c: &Chart, pw: f64, ph: f64) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = bounds(c);
    if c.x_from_zero {
        x0 = x0.min(0.0);
    }
    if c.y_from_zero {
        y0 = y0.min(0.0);
    }
    let widen = |lo: &mut f64, hi: &mut f64| {
        if *hi - *lo < 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
            let d = 0.5 * (1.0 + lo.abs());
            *lo -= d;
            *hi += d;
        }
    };
    widen(&mut x0, &mut x1);
    widen(&mut y0, &mut y1);
    // 4 % headroom, not below a zero start
    let (px, py) = (0.04 * (x1 - x0), 0.04 * (y1 - y0));
    if !(c.x_from_zero && x0 == 0.0) {
        x0 -= if c.equal_aspect { px } else { 0.0 };
    }
    if c.equal_aspect {
        x1 += px;
    }
    if !(c.y_from_zero && y0 == 0.0) {
        y0 -= py;
    }
    y1 += py;
    // room above the curves for a legend at the top (its box: about 19 px per entry)
    let entries = c.series.iter().filter(|s| !s.label.is_empty()).count();
    if !c.equal_aspect && entries > 0 && matches!(c.legend, Legend::UpperLeft | Legend::UpperRight)
    {
        let share = ((20.0 + 19.0 * entries as f64) / ph.max(1.0)).min(0.6);
        y1 += share / (1.0 - share) * (y1 - y0);
    }
    if let Some(r) = c.x_range {
        (x0, x1) = r;
    }
    if let Some(r) = c.y_range {
        (y0, y1) = r;
    }
    if c.equal_aspect && pw > 0.0 && ph > 0.0 {
        let s = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        if c.x_range.is_none() {
            (x0, x1) = (cx - 0.5 * s * pw, cx + 0.5 * s * pw);
        }
        if c.y_range.is_none() {
            (y0, y1) = (cy - 0.5 * s * ph, cy + 0.5 * s * ph);
        }
    }
    ((x0, x1), (y0, y1))
}

/// The runs of consecutive finite points of `s`.
fn runs(s: &Series) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in &s.points {
        if x.is_finite() && y.is_finite() {
            out.last_mut().expect("one run at least").push((x, y));
        } else if !out.last().expect("one run at least").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

fn chart<DB: DrawingBackend>(c: &Chart, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
    let area = if c.title.is_empty() {
        area.clone()
    } else {
        area.titled(&c.title, (FONT, CAPTION_SIZE)).map_err(err)?
    };
    let (w, h) = area.dim_in_pixel();
    let pw = w as f64 - 2.0 * MARGIN as f64 - Y_LABEL_AREA as f64;
    let ph = h as f64 - 2.0 * MARGIN as f64 - X_LABEL_AREA as f64;
    let ((x0, x1), (y0, y1)) = ranges(c, pw, ph);
    let mut ch = ChartBuilder::on(&area)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let fmt = |v: &f64| tick_label(*v);
    let n_x = ((pw / 70.0).round() as usize).clamp(5, 14);
    let n_y = ((ph / 40.0).round() as usize).clamp(6, 14);
    ch.configure_mesh()
        .max_light_lines(0)
        .bold_line_style(RGBColor(225, 225, 225))
        .axis_style(RGBColor(90, 90, 90))
        .x_labels(n_x)
        .y_labels(n_y)
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .x_desc(c.xlabel.as_str())
        .y_desc(c.ylabel.as_str())
        .label_style((FONT, LABEL_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .draw()
        .map_err(err)?;
    for s in &c.series {
        let style = ShapeStyle {
            color: rgb(s.color).to_rgba(),
            filled: false,
            stroke_width: s.width,
        };
        let mut first = true;
        for run in runs(s) {
            if let Some(alpha) = s.fill {
                ch.draw_series(std::iter::once(Polygon::new(
                    run.clone(),
                    rgb(s.color).mix(alpha).filled(),
                )))
                .map_err(err)?;
            }
            let anno = if s.dashed {
                ch.draw_series(DashedLineSeries::new(run.clone(), 7, 4, style))
                    .map_err(err)?
            } else {
                ch.draw_series(LineSeries::new(run.clone(), style))
                    .map_err(err)?
            };
            if first && !s.label.is_empty() {
                let (dashed, markers) = (s.dashed, s.markers);
                let seg1 = if dashed {
                    vec![(0, 0), (8, 0)]
                } else {
                    vec![(0, 0), (22, 0)]
                };
                let seg2 = if dashed {
                    vec![(14, 0), (22, 0)]
                } else {
                    vec![(0, 0), (22, 0)]
                };
                let dot = if markers {
                    style.filled()
                } else {
                    ShapeStyle {
                        color: TRANSPARENT,
                        filled: true,
                        stroke_width: 0,
                    }
                };
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(seg1.clone(), style)
                        + PathElement::new(seg2.clone(), style)
                        + Circle::new((11, 0), 3, dot)
                });
            }
            first = false;
            if s.markers {
                ch.draw_series(run.iter().map(|p| Circle::new(*p, 3, style.filled())))
                    .map_err(err)?;
            }
        }
    }
    let pos = match c.legend {
        Legend::UpperRight => Some(SeriesLabelPosition::UpperRight),
        Legend::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        Legend::LowerRight => Some(SeriesLabelPosition::LowerRight),
        Legend::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        Legend::None => None,
    };
    if let Some(pos) = pos {
        if c.series.iter().any(|s| !s.label.is_empty()) {
            ch.configure_series_labels()
                .position(pos)
                .margin(8)
                .legend_area_size(26)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .label_font((FONT, LABEL_SIZE))
                .draw()
                .map_err(err)?;
        }
    }
    Ok(())
}

fn colorbar<DB: DrawingBackend>(
    bar: &ColorBar,
    area: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let (t0, t1) = bar.range;
    let (t0, t1) = if t1 > t0 { (t0, t1) } else { (t0, t0 + 1.0) };
    let mut ch = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_top(3 * MARGIN)
        .margin_right(2)
        .x_label_area_size(X_LABEL_AREA)
        .right_y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(0.0..1.0, t0..t1)
        .map_err(err)?;
    let fmt = |v: &f64| tick_label(*v);
    ch.configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_labels(8)
        .y_label_formatter(&fmt)
        .y_desc(bar.label.as_str())
        .label_style((FONT, LABEL_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .draw()
        .map_err(err)?;
    let n = 64;
    ch.draw_series((0..n).map(|k| {
        let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        Rectangle::new(
            [(0.0, t0 + a * (t1 - t0)), (1.0, t0 + b * (t1 - t0))],
            rgb(viridis(0.5 * (a + b))).filled(),
        )
    }))
    .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{Chart, Series};
    use super::*;

    /// The plotting area plotters builds is the one [`ranges`] assumed for the equal-scale scenes.
    #[test]
    fn plotting_area_is_the_one_assumed() {
        font().unwrap();
        let mut s = String::new();
        let root = SVGBackend::with_string(&mut s, (700, 400)).into_drawing_area();
        let ch = ChartBuilder::on(&root)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .unwrap();
        let (pw, ph) = ch.plotting_area().dim_in_pixel();
        assert_eq!(pw, 700 - 2 * MARGIN - Y_LABEL_AREA);
        assert_eq!(ph, 400 - 2 * MARGIN - X_LABEL_AREA);
    }

    /// Equal scales: one metre is as many pixels along x as along y.
    #[test]
    fn equal_aspect_ranges_have_one_scale() {
        let mut c =
            Chart::new("", "x [m]", "z [m]").with(Series::new("", vec![(0.0, 0.0), (2.0, 0.5)], 0));
        c.equal_aspect = true;
        let ((x0, x1), (y0, y1)) = ranges(&c, 600.0, 300.0);
        assert!(((x1 - x0) / 600.0 - (y1 - y0) / 300.0).abs() < 1e-12);
        assert!(x0 <= 0.0 && x1 >= 2.0 && y0 <= 0.0 && y1 >= 0.5);
    }
}
