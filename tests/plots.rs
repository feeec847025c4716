//! The figures show the data of the CSV files: a plotted series read back from the SVG (through the axis
//! transform the SVG's own tick labels give) equals the CSV column to the pixel; every figure of the studies
//! comes as SVG and PNG, and the PNG is a picture of the figure's size that is not blank.
use biped_cosim::arm::io::builtin_model;
use biped_cosim::io::csv;
use biped_cosim::io::plot::{color, hex};
use biped_cosim::studies::gait::{self, GaitInput};
use biped_cosim::studies::{load_torque, servo, Files};

/// A `<text>` element: x, y, text-anchor, text.
type Text = (f64, f64, String, String);

/// The `<text>` elements of an SVG written by plotters.
fn texts(svg: &str) -> Vec<Text> {
    let mut out = Vec::new();
    for part in svg.split("<text ").skip(1) {
        let (head, rest) = part.split_once('>').unwrap();
        let body = rest.split("</text>").next().unwrap().trim().to_string();
        out.push((
            attr(head, "x").parse().unwrap(),
            attr(head, "y").parse().unwrap(),
            attr(head, "text-anchor"),
            body,
        ));
    }
    out
}

fn attr(head: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    let head = format!(" {head}");
    let i = head
        .find(&key)
        .unwrap_or_else(|| panic!("no {name} in {head}"))
        + key.len();
    head[i..].split('"').next().unwrap().to_string()
}

/// Least-squares line `px = a + b v` through (value, pixel) pairs, with its largest residual (px).
fn fit(pairs: &[(f64, f64)]) -> (f64, f64, f64) {
    assert!(pairs.len() >= 3, "{} tick labels", pairs.len());
    let n = pairs.len() as f64;
    let (sv, sp) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mv, mp) = (sv / n, sp / n);
    let (mut num, mut den) = (0.0, 0.0);
    for &(v, p) in pairs {
        num += (v - mv) * (p - mp);
        den += (v - mv) * (v - mv);
    }
    let b = num / den;
    let a = mp - b * mv;
    let res = pairs
        .iter()
        .map(|&(v, p)| (a + b * v - p).abs())
        .fold(0.0, f64::max);
    (a, b, res)
}

/// The points of the longest polyline stroked in `stroke`.
fn polyline(svg: &str, stroke: &str) -> Vec<(f64, f64)> {
    svg.split("<polyline ")
        .skip(1)
        .map(|p| p.split("/>").next().unwrap())
        .filter(|p| attr(p, "stroke") == stroke)
        .map(|p| {
            attr(p, "points")
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect::<Vec<(f64, f64)>>()
        })
        .max_by_key(|v| v.len())
        .unwrap_or_default()
}

fn file<'a>(files: &'a Files, name: &str) -> &'a [u8] {
    &files
        .iter()
        .find(|f| f.0 == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .1
}

/// Every `.svg` has its `.png`, a PNG of the SVG's size with a drawing on it (not one colour).
fn every_svg_has_its_png(files: &Files) {
    let svgs: Vec<&String> = files
        .iter()
        .map(|f| &f.0)
        .filter(|n| n.ends_with(".svg"))
        .collect();
    assert!(!svgs.is_empty());
    for name in svgs {
        let svg = String::from_utf8(file(files, name).to_vec()).unwrap();
        let w: u32 = attr(&svg, "width").parse().unwrap();
        let h: u32 = attr(&svg, "height").parse().unwrap();
        let png = file(files, &name.replace(".svg", ".png"));
        let mut dec = png::Decoder::new(png).read_info().unwrap();
        let mut buf = vec![0; dec.output_buffer_size()];
        let info = dec.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (w, h), "{name}");
        let px = &buf[..info.buffer_size()];
        let ink = px.chunks(3).filter(|c| c.iter().any(|&v| v < 200)).count();
        let share = ink as f64 / (w * h) as f64;
        assert!(
            share > 0.01 && share < 0.6,
            "{name}: {share:.3} of the PNG inked"
        );
    }
}

/// The trunk torque T1 of experiment 1 read back from `torque_trunk.svg` equals `gait.csv`'s column, and the
/// planned ZMP read back from `zmp.svg` equals the CSV's planned ZMP.
#[test]
fn plotted_series_equal_the_csv_columns() {
    let case = gait::prepare(&GaitInput::Experiment {
        n: 1,
        cycles: 1,
        dt: 0.01,
    })
    .unwrap();
    let files = gait::run(case).unwrap().files().unwrap();
    every_svg_has_its_png(&files);
    let table = csv::parse_text(
        std::str::from_utf8(file(&files, "gait.csv")).unwrap(),
        "gait.csv",
    )
    .unwrap();
    let col = |name: &str| -> Vec<f64> {
        (0..table.rows.len())
            .map(|r| table.num(r, name).unwrap().unwrap())
            .collect()
    };
    for (svg_name, stroke, xcol, ycol) in [
        ("torque_trunk.svg", hex(color(0)), "time", "tau_T1"),
        ("zmp.svg", "#000000".to_string(), "zmp_plan_x", "zmp_plan_y"),
    ] {
        let svg = String::from_utf8(file(&files, svg_name).to_vec()).unwrap();
        let t = texts(&svg);
        let ticks = |anchor: &str, pick: &dyn Fn(&Text) -> f64| {
            t.iter()
                .filter(|e| e.2 == anchor)
                .filter_map(|e| e.3.parse::<f64>().ok().map(|v| (v, pick(e))))
                .collect::<Vec<_>>()
        };
        let (ax, bx, rx) = fit(&ticks("middle", &|e| e.0));
        let (ay, by, ry) = fit(&ticks("end", &|e| e.1));
        assert!(
            rx < 1.0 && ry < 1.0,
            "{svg_name}: tick labels off a line by {rx}, {ry} px"
        );
        let pts = polyline(&svg, &stroke);
        let (xs, ys) = (col(xcol), col(ycol));
        assert_eq!(pts.len(), xs.len(), "{svg_name}: one point per CSV row");
        // one pixel (integer coordinates) in data units, and half a pixel of rounding
        let (tol_x, tol_y) = (1.0 / bx.abs(), 1.0 / by.abs());
        for (k, &(px, py)) in pts.iter().enumerate() {
            let (x, y) = ((px - ax) / bx, (py - ay) / by);
            assert!(
                (x - xs[k]).abs() <= tol_x,
                "{svg_name} point {k}: x {x} vs {}",
                xs[k]
            );
            assert!(
                (y - ys[k]).abs() <= tol_y,
                "{svg_name} point {k}: y {y} vs {}",
                ys[k]
            );
        }
    }
}

/// The arm studies' figures come as SVG and PNG.
#[test]
fn arm_figures_come_as_svg_and_png() {
    let m = builtin_model().unwrap();
    every_svg_has_its_png(&load_torque::run(&m).unwrap().files);
    every_svg_has_its_png(&servo::run(&m).unwrap().files);
}
