//! Small, dependency-free SVG plots, written by hand because the plotting crates need a font backend for text
//! layout (SVG leaves text to the viewer). One data model ([`Plot`] of [`Series`]) and three layouts:
//! - [`Plot::to_svg`]: line charts with axes, ticks, legend and reference lines, and 2-D scenes with equal axis
//!   scales (stick figures, footprints), clipped to the frame, legend at the top right;
//! - [`Plot::to_study_svg`]: the 720 × 440 study figure (y axis from zero, legend at the top left above the
//!   curves, polylines), as the arm's load-torque and deflection figures are drawn;
//! - [`Plot::to_marker_svg`]: the 640 × 420 marker chart (axes from zero ending on round ticks, a dot at every
//!   point), as the structural study's deflection-versus-payload figure is drawn.

use std::fmt::Write;

/// Default colour cycle (colour-blind safe, Okabe–Ito).
pub const COLORS: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442",
];

/// One line of a chart or scene.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub color: String,
    /// Dashed stroke.
    pub dashed: bool,
    /// Stroke width (px).
    pub width: f64,
}

impl Series {
    /// A solid line in colour `COLORS[k % 8]`.
    pub fn new(label: &str, points: Vec<(f64, f64)>, k: usize) -> Self {
        Self {
            label: label.into(),
            points,
            color: COLORS[k % COLORS.len()].into(),
            dashed: false,
            width: 1.5,
        }
    }

    /// Same series, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// A chart or scene.
#[derive(Clone, Debug, Default)]
pub struct Plot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit.
    pub xlabel: String,
    /// y-axis label with unit.
    pub ylabel: String,
    /// Lines.
    pub series: Vec<Series>,
    /// Equal scales on both axes (scenes).
    pub equal_aspect: bool,
}

/// A round tick step (1, 2, 5 × 10ⁿ) giving about `ticks` intervals over `span`.
fn nice_step(span: f64, ticks: f64) -> f64 {
    let raw = span / ticks;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    mag * if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    }
}

/// `s` with the XML special characters escaped.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Opens an SVG document of `w` × `h` px (with a `viewBox` if asked) on a white background (the whole canvas
/// as `100%` or as `w` × `h`) and writes `title` centred above the plot.
fn open(s: &mut String, w: f64, h: f64, view_box: bool, percent_background: bool, title: &str) {
    let vb = if view_box {
        format!(" viewBox=\"0 0 {w} {h}\"")
    } else {
        String::new()
    };
    let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\"{vb} font-family=\"sans-serif\" font-size=\"12\">");
    if percent_background {
        let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    } else {
        let _ = writeln!(s, "<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>");
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{}</text>",
        w / 2.0,
        esc(title)
    );
}

/// An axis label centred at (`x`, `y`).
fn axis_label(s: &mut String, x: f64, y: f64, label: &str) {
    let _ = writeln!(
        s,
        "<text x=\"{x}\" y=\"{y}\" text-anchor=\"middle\">{}</text>",
        esc(label)
    );
}

/// A y-axis label written upwards, centred at (`x`, `y`).
fn vertical_label(s: &mut String, x: f64, y: f64, label: &str) {
    let _ = writeln!(
        s,
        "<text transform=\"translate({x},{y}) rotate(-90)\" text-anchor=\"middle\">{}</text>",
        esc(label)
    );
}

/// The `points` attribute of a polyline: every point mapped to pixels, `prec` decimals.
fn polyline_points(
    points: &[(f64, f64)],
    px: impl Fn(f64) -> f64,
    py: impl Fn(f64) -> f64,
    prec: usize,
) -> String {
    points
        .iter()
        .map(|&(x, y)| format!("{:.prec$},{:.prec$}", px(x), py(y)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The dash attribute of a series (`pattern` as the layout writes it), empty for a solid line.
fn dash_attr(dashed: bool, pattern: &str) -> String {
    if dashed {
        format!(" stroke-dasharray=\"{pattern}\"")
    } else {
        String::new()
    }
}

impl Plot {
    /// New plot with title and axis labels.
    pub fn new(title: &str, xlabel: &str, ylabel: &str) -> Self {
        Self {
            title: title.into(),
            xlabel: xlabel.into(),
            ylabel: ylabel.into(),
            ..Default::default()
        }
    }

    /// Adds a series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// SVG text, `w`×`h` pixels.
    pub fn to_svg(&self, w: f64, h: f64) -> String {
        let (ml, mr, mt, mb) = (70.0, 20.0, 40.0, 55.0);
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if x1 - x0 < 1e-12 {
            x0 -= 0.5;
            x1 += 0.5;
        }
        if y1 - y0 < 1e-12 {
            y0 -= 0.5;
            y1 += 0.5;
        }
        let pad = 0.05 * (y1 - y0);
        y0 -= pad;
        y1 += pad;
        let (pw, ph) = (w - ml - mr, h - mt - mb);
        if self.equal_aspect {
            let s = ((x1 - x0) / pw).max((y1 - y0) / ph);
            let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
            (x0, x1, y0, y1) = (
                cx - 0.5 * s * pw,
                cx + 0.5 * s * pw,
                cy - 0.5 * s * ph,
                cy + 0.5 * s * ph,
            );
        }
        let sx = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| mt + (y1 - y) / (y1 - y0) * ph;
        let mut s = String::new();
        open(&mut s, w, h, true, true, &self.title);
        let _ = writeln!(s, "<rect x=\"{ml}\" y=\"{mt}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#444\"/>");
        for (lo, hi, is_x) in [(x0, x1, true), (y0, y1, false)] {
            let step = nice_step(hi - lo, 6.0);
            let mut t = (lo / step).ceil() * step;
            while t <= hi + 1e-9 * step {
                let label = if t.abs() < 1e-9 * step {
                    "0".to_string()
                } else {
                    format!("{}", (t / step).round() * step)
                };
                let label = if label.len() > 8 {
                    format!("{t:.3}")
                } else {
                    label
                };
                if is_x {
                    let x = sx(t);
                    let _ = writeln!(s, "<line x1=\"{x:.1}\" y1=\"{mt}\" x2=\"{x:.1}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{x:.1}\" y=\"{}\" text-anchor=\"middle\">{label}</text>", mt + ph, mt + ph + 16.0);
                } else {
                    let y = sy(t);
                    let _ = writeln!(s, "<line x1=\"{ml}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{label}</text>", ml + pw, ml - 6.0, y + 4.0);
                }
                t += step;
            }
        }
        axis_label(&mut s, ml + pw / 2.0, h - 12.0, &self.xlabel);
        vertical_label(&mut s, 16.0, mt + ph / 2.0, &self.ylabel);
        let _ = writeln!(s, "<clipPath id=\"c\"><rect x=\"{ml}\" y=\"{mt}\" width=\"{pw}\" height=\"{ph}\"/></clipPath><g clip-path=\"url(#c)\">");
        for se in &self.series {
            let mut d = String::new();
            let mut pen = false;
            for &(x, y) in &se.points {
                if !(x.is_finite() && y.is_finite()) {
                    pen = false;
                    continue;
                }
                let _ = write!(
                    d,
                    "{}{:.2},{:.2} ",
                    if pen { "L" } else { "M" },
                    sx(x),
                    sy(y)
                );
                pen = true;
            }
            let dash = dash_attr(se.dashed, "6,4");
            let _ = writeln!(
                s,
                "<path d=\"{d}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{dash}/>",
                se.color, se.width
            );
        }
        let _ = writeln!(s, "</g>");
        let mut ly = mt + 14.0;
        for se in self.series.iter().filter(|se| !se.label.is_empty()) {
            let dash = dash_attr(se.dashed, "6,4");
            let _ = writeln!(s, "<line x1=\"{}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{}\" stroke-width=\"2\"{dash}/><text x=\"{}\" y=\"{}\">{}</text>", ml + pw - 150.0, ml + pw - 125.0, se.color, ml + pw - 120.0, ly + 4.0, esc(&se.label));
            ly += 16.0;
        }
        s.push_str("</svg>\n");
        s
    }

    /// The study figure, 720 × 440 px: the y axis starts at zero or below, with headroom for the legend, which
    /// sits at the top left; each series is one polyline (its `width` is the stroke width).
    pub fn to_study_svg(&self) -> String {
        let (w, h, ml, mr, mt, mb) = (720.0, 440.0, 70.0, 20.0, 40.0, 55.0);
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in self.series.iter().flat_map(|s| s.points.iter()) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        y0 = y0.min(0.0);
        // headroom for the legend above the curves
        let pad = (0.12 + 0.07 * self.series.len() as f64) * (y1 - y0).max(1e-12);
        y1 += pad;
        if x1 <= x0 {
            x1 = x0 + 1.0;
        }
        let px = |x: f64| ml + (x - x0) / (x1 - x0) * (w - ml - mr);
        let py = |y: f64| h - mb - (y - y0) / (y1 - y0) * (h - mt - mb);
        let mut s = String::new();
        open(&mut s, w, h, false, false, &self.title);
        let _ = writeln!(
            s,
            "<rect x=\"{ml}\" y=\"{mt}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
            w - ml - mr,
            h - mt - mb
        );
        let xt = study_ticks(x0, x1);
        for &t in &xt {
            let x = px(t);
            let _ = writeln!(
                s,
                "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{mt}\" stroke=\"#ddd\"/><text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
                h - mb,
                h - mb + 16.0,
                study_tick_label(t, &xt)
            );
        }
        let yt = study_ticks(y0, y1);
        for &t in &yt {
            let y = py(t);
            let _ = writeln!(
                s,
                "<line x1=\"{ml}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
                w - mr,
                ml - 6.0,
                y + 4.0,
                study_tick_label(t, &yt)
            );
        }
        axis_label(&mut s, (ml + w - mr) / 2.0, h - 15.0, &self.xlabel);
        let _ = writeln!(
            s,
            "<text x=\"18\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {})\">{}</text>",
            (mt + h - mb) / 2.0,
            (mt + h - mb) / 2.0,
            esc(&self.ylabel)
        );
        for (k, se) in self.series.iter().enumerate() {
            let dash = dash_attr(se.dashed, "6 4");
            let _ = writeln!(
                s,
                "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{dash} points=\"{}\"/>",
                se.color,
                se.width,
                polyline_points(&se.points, px, py, 2)
            );
            let ly = mt + 16.0 + 16.0 * k as f64;
            let _ = writeln!(
                s,
                "<line x1=\"{:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"{}\" stroke-width=\"2\"{dash}/><text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
                ml + 10.0,
                ml + 34.0,
                se.color,
                ml + 40.0,
                ly + 4.0,
                esc(&se.label)
            );
        }
        s.push_str("</svg>\n");
        s
    }

    /// The marker chart, 640 × 420 px: both axes start at zero or below and end on a round tick, each series is
    /// a polyline with a dot at every point (its `width` is the stroke width), the legend sits at the top left.
    pub fn to_marker_svg(&self) -> String {
        let (w, h) = (640.0, 420.0);
        let (l, r, t, b) = (70.0, 20.0, 40.0, 60.0);
        let (mut x0, mut x1, mut y0, mut y1) =
            (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, f64::NEG_INFINITY);
        for &(x, y) in self.series.iter().flat_map(|s| s.points.iter()) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y1) = (0.0, 1.0, 1.0);
        }
        x0 = x0.min(0.0);
        let ys = nice_step(y1 - y0, 6.0);
        y1 = (y1 / ys).ceil() * ys;
        let xs = nice_step(x1 - x0, 10.0);
        x1 = (x1 / xs).ceil() * xs;
        let px = |x: f64| l + (x - x0) / (x1 - x0) * (w - l - r);
        let py = |y: f64| h - b - (y - y0) / (y1 - y0) * (h - t - b);
        let mut o = String::new();
        open(&mut o, w, h, true, false, &self.title);
        let mut y = y0;
        while y <= y1 + 1e-9 * ys {
            let _ = writeln!(o, "<line x1=\"{l}\" x2=\"{}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>", w - r, py(y), py(y), l - 6.0, py(y) + 4.0, marker_tick(y, ys));
            y += ys;
        }
        let mut x = x0;
        while x <= x1 + 1e-9 * xs {
            let _ = writeln!(o, "<line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>", px(x), px(x), t, h - b, px(x), h - b + 16.0, marker_tick(x, xs));
            x += xs;
        }
        let _ = writeln!(
            o,
            "<rect x=\"{l}\" y=\"{t}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
            w - l - r,
            h - t - b
        );
        axis_label(&mut o, (l + w - r) / 2.0, h - 20.0, &self.xlabel);
        vertical_label(&mut o, 18.0, (t + h - b) / 2.0, &self.ylabel);
        for (i, s) in self.series.iter().enumerate() {
            let dash = dash_attr(s.dashed, "6,4");
            let _ = writeln!(
                o,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{dash}/>",
                polyline_points(&s.points, px, py, 1),
                s.color,
                s.width
            );
            for &(x, y) in &s.points {
                let _ = writeln!(
                    o,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{}\"/>",
                    px(x),
                    py(y),
                    s.color
                );
            }
            let ly = t + 16.0 + 18.0 * i as f64;
            let _ = writeln!(o, "<line x1=\"{}\" x2=\"{}\" y1=\"{ly}\" y2=\"{ly}\" stroke=\"{}\" stroke-width=\"2\"{dash}/><text x=\"{}\" y=\"{}\">{}</text>", l + 12.0, l + 36.0, s.color, l + 42.0, ly + 4.0, esc(&s.label));
        }
        o.push_str("</svg>\n");
        o
    }
}

/// A tick label of the marker chart: integers for steps of 1 and more, else the step's decimals.
fn marker_tick(v: f64, step: f64) -> String {
    if step >= 1.0 {
        format!("{v:.0}")
    } else {
        let d = (-step.log10()).ceil() as usize;
        format!("{v:.d$}")
    }
}

/// Ticks of the study figure: steps of 1, 2, 2.5, 5 × 10ⁿ, about six intervals.
fn study_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-12);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut v = Vec::new();
    while t <= hi + 1e-9 * span {
        v.push(t);
        t += step;
    }
    v
}

/// A tick label of the study figure, with as many decimals as the tick step needs.
fn study_tick_label(t: f64, ticks: &[f64]) -> String {
    let step = if ticks.len() > 1 {
        ticks[1] - ticks[0]
    } else {
        1.0
    };
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{:.*}", decimals, t + 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The marker layout draws what the fea crate's own chart drew, byte for byte.
    #[test]
    fn marker_chart_equals_the_fea_chart() {
        let a = vec![(0.0, 0.0), (1.0, 1.47), (2.0, 2.94), (10.0, 14.8)];
        let b = vec![(1.0, 3.0), (5.0, 7.5), (10.0, 15.2)];
        let fea_svg = fea::io::svg::line_chart(
            "deflection & payload",
            "payload (kg)",
            "displacement (mm)",
            &[
                fea::io::svg::Series {
                    label: "FEM",
                    color: "#1f77b4",
                    points: a.clone(),
                    dashed: false,
                },
                fea::io::svg::Series {
                    label: "measured",
                    color: "#d62728",
                    points: b.clone(),
                    dashed: true,
                },
            ],
        );
        let mut fem = Series::new("FEM", a, 0);
        fem.color = "#1f77b4".into();
        fem.width = 2.0;
        let mut measured = Series::new("measured", b, 0).dashed();
        measured.color = "#d62728".into();
        measured.width = 2.0;
        let p = Plot::new("deflection & payload", "payload (kg)", "displacement (mm)")
            .with(fem)
            .with(measured);
        assert_eq!(p.to_marker_svg(), fea_svg);
    }
}
