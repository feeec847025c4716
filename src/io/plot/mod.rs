//! Figures: the one place where plots are drawn, on the `plotters` crate. Every figure is drawn once, onto
//! plotters' SVG backend and onto its bitmap backend (encoded as PNG), so the two files show the same thing.
//! Text goes through `ab_glyph` with the font shipped in `fonts/` compiled in (DejaVu Sans, cut down to the
//! characters the figures use), so a PNG renders the same on a machine with no system font; the SVG names the
//! family `sans-serif` and leaves the text to the viewer.
//!
//! The data model is small:
//! - [`Series`]: one curve (solid, dashed, with markers) or one filled polygon, in data coordinates;
//! - [`Chart`]: axes with labels (units in the label text), a title, series and a legend; with equal scales on
//!   both axes for scenes ([`Chart::equal_aspect`]);
//! - [`Figure`]: one or more charts placed on a canvas (a grid of small multiples, or any layout), optionally
//!   with a colour bar ([`ColorBar`]); [`Figure::files`] gives `NAME.svg` and `NAME.png`.
//!
//! [`walk`] builds the three-view figure of a walk (Kim & Kim, Figs. 6–8) from 3-D points.

mod draw;
pub mod walk;

pub use walk::{Stick, WalkScene};

use super::IoError;

/// An RGB colour.
pub type Rgb = (u8, u8, u8);

/// Default colour cycle (colour-blind safe, Okabe–Ito).
pub const COLORS: [Rgb; 8] = [
    (0x00, 0x72, 0xB2),
    (0xD5, 0x5E, 0x00),
    (0x00, 0x9E, 0x73),
    (0xCC, 0x79, 0xA7),
    (0xE6, 0x9F, 0x00),
    (0x56, 0xB4, 0xE9),
    (0x00, 0x00, 0x00),
    (0xF0, 0xE4, 0x42),
];

/// `COLORS[k % 8]`.
pub fn color(k: usize) -> Rgb {
    COLORS[k % COLORS.len()]
}

/// A colour of the viridis scale at `f` in [0, 1] (clamped): dark blue at 0, yellow at 1.
pub fn viridis(f: f64) -> Rgb {
    let c = plotters::style::colors::colormaps::ViridisRGB::get_color_normalized(
        f.clamp(0.0, 1.0),
        0.0,
        1.0,
    );
    (c.0, c.1, c.2)
}

/// `#RRGGBB` text of a colour.
pub fn hex(c: Rgb) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// One curve or polygon of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Points (x, y); a non-finite point breaks the line.
    pub points: Vec<(f64, f64)>,
    /// Stroke (and fill) colour.
    pub color: Rgb,
    /// Dashed stroke.
    pub dashed: bool,
    /// Stroke width (px).
    pub width: u32,
    /// A dot at every point.
    pub markers: bool,
    /// A closed polygon filled with the colour at this opacity (0–1), outlined by the stroke.
    pub fill: Option<f64>,
}

impl Series {
    /// A solid line of width 2 in colour [`color`]`(k)`.
    pub fn new(label: &str, points: Vec<(f64, f64)>, k: usize) -> Self {
        Self::rgb(label, points, color(k))
    }

    /// A solid line of width 2 in colour `c`.
    pub fn rgb(label: &str, points: Vec<(f64, f64)>, c: Rgb) -> Self {
        Self {
            label: label.into(),
            points,
            color: c,
            dashed: false,
            width: 2,
            markers: false,
            fill: None,
        }
    }

    /// Same series, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// Same series, stroke width `w` px.
    pub fn width(mut self, w: u32) -> Self {
        self.width = w;
        self
    }

    /// Same series, a dot at every point.
    pub fn markers(mut self) -> Self {
        self.markers = true;
        self
    }

    /// Same series as a closed polygon filled at opacity `alpha`.
    pub fn filled(mut self, alpha: f64) -> Self {
        self.fill = Some(alpha);
        self
    }
}

/// Where the legend goes inside the plotting area.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Top right corner.
    #[default]
    UpperRight,
    /// Top left corner.
    UpperLeft,
    /// Bottom right corner.
    LowerRight,
    /// Bottom left corner.
    LowerLeft,
    /// No legend.
    None,
}

/// A chart: axes, labels, series.
#[derive(Clone, Debug, Default)]
pub struct Chart {
    /// Title above the plotting area.
    pub title: String,
    /// x-axis label, with the unit.
    pub xlabel: String,
    /// y-axis label, with the unit.
    pub ylabel: String,
    /// Curves and polygons, drawn in order.
    pub series: Vec<Series>,
    /// Equal scales on both axes (scenes): the range of one axis is widened to fill the area.
    pub equal_aspect: bool,
    /// The x axis starts at zero (or below).
    pub x_from_zero: bool,
    /// The y axis starts at zero (or below).
    pub y_from_zero: bool,
    /// Fixed x range (else from the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (else from the data).
    pub y_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: Legend,
}

impl Chart {
    /// A chart with a title and axis labels.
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

    /// Same chart, legend at `l`.
    pub fn legend(mut self, l: Legend) -> Self {
        self.legend = l;
        self
    }

    /// Same chart, the y axis from zero (or below).
    pub fn y_from_zero(mut self) -> Self {
        self.y_from_zero = true;
        self
    }

    /// Same chart, both axes from zero (or below).
    pub fn from_zero(mut self) -> Self {
        self.x_from_zero = true;
        self.y_from_zero = true;
        self
    }

    /// The figure of this chart alone, `w` × `h` px, titled by the chart's title.
    pub fn figure(self, w: u32, h: u32) -> Figure {
        Figure {
            title: String::new(),
            size: (w, h),
            panels: vec![(self, [0.0, 0.0, 1.0, 1.0])],
            colorbar: None,
        }
    }
}

/// A vertical colour bar of the viridis scale ([`viridis`]) with its own axis.
#[derive(Clone, Debug)]
pub struct ColorBar {
    /// Axis label, with the unit.
    pub label: String,
    /// Values at the bottom and the top of the bar.
    pub range: (f64, f64),
}

/// A rectangle of the canvas below the figure title, as fractions `[x0, y0, x1, y1]` of its width and height
/// (y downwards).
pub type Area = [f64; 4];

/// Charts placed on a canvas.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Title above everything (empty: none).
    pub title: String,
    /// Canvas size (px).
    pub size: (u32, u32),
    /// The charts and where they go.
    pub panels: Vec<(Chart, Area)>,
    /// A colour bar and where it goes.
    pub colorbar: Option<(ColorBar, Area)>,
}

impl Figure {
    /// Small multiples: `charts` in a grid of `columns` columns, row by row, on a `w` × `h` px canvas.
    pub fn grid(title: &str, charts: Vec<Chart>, columns: usize, w: u32, h: u32) -> Self {
        let cols = columns.max(1);
        let rows = charts.len().div_ceil(cols).max(1);
        let panels = charts
            .into_iter()
            .enumerate()
            .map(|(k, c)| {
                let (i, j) = ((k / cols) as f64, (k % cols) as f64);
                let (fw, fh) = (1.0 / cols as f64, 1.0 / rows as f64);
                (c, [j * fw, i * fh, (j + 1.0) * fw, (i + 1.0) * fh])
            })
            .collect();
        Self {
            title: title.into(),
            size: (w, h),
            panels,
            colorbar: None,
        }
    }

    /// The SVG text of the figure.
    pub fn svg(&self) -> Result<String, IoError> {
        draw::svg(self).map_err(|reason| self.error(reason))
    }

    /// The PNG bytes of the figure.
    pub fn png(&self) -> Result<Vec<u8>, IoError> {
        draw::png(self).map_err(|reason| self.error(reason))
    }

    /// `NAME.svg` and `NAME.png` of the figure.
    pub fn files(&self, name: &str) -> Result<Vec<(String, Vec<u8>)>, IoError> {
        Ok(vec![
            (format!("{name}.svg"), self.svg()?.into_bytes()),
            (format!("{name}.png"), self.png()?),
        ])
    }

    fn error(&self, reason: String) -> IoError {
        let title = match (self.title.is_empty(), self.panels.first()) {
            (false, _) | (true, None) => self.title.clone(),
            (true, Some((c, _))) => c.title.clone(),
        };
        IoError::Plot {
            figure: title,
            reason,
        }
    }
}

/// A tick label: the value with at most six decimals and no trailing zeros (`1.4`, not `1.400`).
pub fn tick_label(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}
