//! The figure of a walk as Kim & Kim draw it in Figs. 6–8 ("A study on the motion trajectory planning and
//! dynamic simulation of biped walking robot"): the robot's configuration at instants spaced in time, seen
//! from the side (x–z), the front (y–z) and the top (x–y), each configuration in the colour of its time on a
//! viridis scale with a colour bar, the ground under the walk (tilted on a slope) and, in the top view, the
//! footprints with the planned ZMP and the ZMP of the motion over them. The points are 3-D, in a frame with z
//! up against gravity; this module only projects them.

use super::{viridis, Area, Chart, ColorBar, Figure, Legend, Rgb, Series};

/// A 3-D point (m).
pub type P3 = [f64; 3];

/// One configuration of the robot: polylines (legs, soles, pelvis, trunk) at time `t`.
#[derive(Clone, Debug)]
pub struct Stick {
    /// Time (s).
    pub t: f64,
    /// The polylines of the configuration.
    pub lines: Vec<Vec<P3>>,
}

/// A walk to draw.
#[derive(Clone, Debug, Default)]
pub struct WalkScene {
    /// Title of the figure.
    pub title: String,
    /// Configurations spaced in time.
    pub sticks: Vec<Stick>,
    /// Sole outlines where a foot stood on the ground (closed polygons).
    pub footprints: Vec<Vec<P3>>,
    /// The ground surface under the walk (closed polygon).
    pub ground: Vec<P3>,
    /// Planned ZMP path (on the ground).
    pub zmp_planned: Vec<P3>,
    /// ZMP of the computed motion (on the ground).
    pub zmp: Vec<P3>,
    /// Time of the first and last samples (the colour scale).
    pub time_range: (f64, f64),
    /// Time between two configurations (s).
    pub spacing: f64,
}

/// A view: which coordinates go across and up, and their axis labels.
#[derive(Clone, Copy)]
enum View {
    Side,
    Front,
    Top,
}

impl View {
    fn project(self, p: &P3) -> (f64, f64) {
        match self {
            View::Side => (p[0], p[2]),
            View::Front => (p[1], p[2]),
            View::Top => (p[0], p[1]),
        }
    }

    fn labels(self) -> (&'static str, &'static str, &'static str) {
        match self {
            View::Side => ("side view", "x, forward [m]", "z, up [m]"),
            View::Front => ("front view", "y, to the left [m]", "z, up [m]"),
            View::Top => ("top view", "x, forward [m]", "y, to the left [m]"),
        }
    }
}

const GROUND: Rgb = (120, 110, 95);
const FOOTPRINT: Rgb = (150, 150, 150);
const ZMP_PLANNED: Rgb = (0, 0, 0);
const ZMP_MOTION: Rgb = (213, 94, 0);

impl WalkScene {
    fn colour(&self, t: f64) -> Rgb {
        let (t0, t1) = self.time_range;
        viridis(if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 })
    }

    fn project(view: View, pts: &[P3]) -> Vec<(f64, f64)> {
        pts.iter().map(|p| view.project(p)).collect()
    }

    fn ground_series(&self, view: View) -> Series {
        let s = Series::rgb("ground", Self::project(view, &self.ground), GROUND);
        match view {
            View::Top => s.filled(0.12).width(1),
            _ => s.filled(0.12).width(2),
        }
    }

    fn footprint_series(&self, view: View) -> Vec<Series> {
        self.footprints
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let label = if k == 0 { "footprints" } else { "" };
                Series::rgb(label, Self::project(view, f), FOOTPRINT)
                    .filled(0.3)
                    .width(1)
            })
            .collect()
    }

    fn zmp_series(&self, view: View) -> [Series; 2] {
        [
            Series::rgb(
                "planned ZMP",
                Self::project(view, &self.zmp_planned),
                ZMP_PLANNED,
            ),
            Series::rgb(
                "ZMP of the motion",
                Self::project(view, &self.zmp),
                ZMP_MOTION,
            )
            .dashed(),
        ]
    }

    fn view(&self, view: View) -> Chart {
        let (title, x, y) = view.labels();
        let title = match view {
            View::Side => format!(
                "{title}, a configuration every {} s",
                super::tick_label(self.spacing)
            ),
            _ => title.to_string(),
        };
        let mut c = Chart::new(&title, x, y).legend(Legend::None);
        c.equal_aspect = true;
        c = c.with(self.ground_series(view));
        if let View::Top = view {
            c.series.extend(self.footprint_series(view));
            c.legend = Legend::UpperLeft;
        }
        for s in &self.sticks {
            let col = self.colour(s.t);
            for l in &s.lines {
                c = c.with(Series::rgb("", Self::project(view, l), col).width(1));
            }
        }
        if let View::Top = view {
            c.series.extend(self.zmp_series(view));
        }
        c
    }

    /// The top view alone: the footprints, the planned ZMP and the ZMP of the motion.
    pub fn zmp_chart(&self) -> Chart {
        let mut c = Chart::new(&self.title, "x, forward [m]", "y, to the left [m]")
            .legend(Legend::UpperLeft);
        c.equal_aspect = true;
        c = c.with(self.ground_series(View::Top));
        c.series.extend(self.footprint_series(View::Top));
        c.series.extend(self.zmp_series(View::Top));
        c
    }

    /// The three views with the colour bar, drawn to one scale (px per metre) so that the side view stands
    /// above the top view with the same x axis and beside the front view with the same z axis; the canvas is
    /// `w` px wide and as high as that scale needs (at most `h_max` px, the width shrinking then).
    pub fn figure(&self, w: u32, h_max: u32) -> Figure {
        let extent = |f: &dyn Fn(&P3) -> f64| {
            let v = self
                .sticks
                .iter()
                .flat_map(|s| s.lines.iter().flatten())
                .chain(self.ground.iter())
                .chain(self.footprints.iter().flatten())
                .map(f);
            let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
            if hi > lo {
                1.08 * (hi - lo)
            } else {
                1.0
            }
        };
        let (sx, sy, sz) = (extent(&|p| p[0]), extent(&|p| p[1]), extent(&|p| p[2]));
        // what each panel needs beside its plotting area (margins, tick and axis labels, caption), and the
        // figure title and the colour bar
        let ox = (2 * super::draw::MARGIN + super::draw::Y_LABEL_AREA) as f64;
        let oy = (2 * super::draw::MARGIN + super::draw::X_LABEL_AREA) as f64 + 28.0;
        let (title, bar_w) = (34.0, 130.0);
        let mut k = (w as f64 - 2.0 * ox) / (sx + sy);
        k = k.min((w as f64 - ox - bar_w) / sx);
        let h = title + 2.0 * oy + k * (sz + sy);
        let k = if h > h_max as f64 {
            (h_max as f64 - title - 2.0 * oy) / (sz + sy)
        } else {
            k
        };
        let fw = (2.0 * ox + k * (sx + sy)).max(ox + k * sx + bar_w).round();
        let fh = (title + 2.0 * oy + k * (sz + sy)).round();
        let (bw, bh) = (fw, fh - title);
        let col = (ox + k * sx) / bw;
        let row = (oy + k * sz) / bh;
        let side: Area = [0.0, 0.0, col, row];
        let top: Area = [0.0, row, col, 1.0];
        let front: Area = [col, 0.0, 1.0, row];
        let bar_x0 = col + 0.5 * (1.0 - col) - 0.5 * bar_w / bw;
        let bar: Area = [bar_x0.max(col), row, (bar_x0 + bar_w / bw).min(1.0), 1.0];
        Figure {
            title: self.title.clone(),
            size: (fw as u32, fh as u32),
            panels: vec![
                (self.view(View::Side), side),
                (self.view(View::Front), front),
                (self.view(View::Top), top),
            ],
            colorbar: Some((
                ColorBar {
                    label: "time [s]".into(),
                    range: self.time_range,
                },
                bar,
            )),
        }
    }
}
