//! Line charts as SVG, laid out in grids like the paper's figures.

use svg::Document;
use svg::node::element::{Circle, Group, Line, Polyline, Rectangle, Text};

/// One line of a chart.
pub(crate) struct Series {
    /// Legend name.
    pub(crate) name: String,
    /// Points `(x, y)`; NaN values are skipped.
    pub(crate) points: Vec<(f64, f64)>,
}

/// One chart of a figure.
pub(crate) struct Chart {
    /// Title above the chart.
    pub(crate) title: String,
    /// Label of the x axis.
    pub(crate) x_label: String,
    /// Label of the y axis.
    pub(crate) y_label: String,
    /// The lines.
    pub(crate) series: Vec<Series>,
    /// Logarithmic y axis (for times).
    pub(crate) log_y: bool,
    /// Logarithmic x axis (for growth over orders of magnitude).
    pub(crate) log_x: bool,
}

impl Chart {
    /// A chart of `series` against the number of objects.
    pub(crate) fn by_objects(
        title: String,
        y_label: &str,
        series: Vec<Series>,
        log_y: bool,
    ) -> Chart {
        Chart {
            title,
            x_label: "objects".into(),
            y_label: y_label.into(),
            series,
            log_y,
            log_x: false,
        }
    }
}

const W: f64 = 420.0;
const H: f64 = 300.0;
const ML: f64 = 60.0;
const MR: f64 = 110.0;
const MT: f64 = 30.0;
const MB: f64 = 45.0;

fn colour(i: usize) -> &'static str {
    [
        "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    ][i % 8]
}

fn text(x: f64, y: f64, s: &str, size: f64, anchor: &str) -> Text {
    Text::new(s)
        .set("x", x)
        .set("y", y)
        .set("font-size", size)
        .set("font-family", "sans-serif")
        .set("text-anchor", anchor)
}

/// The smallest of 1, 2, 2.5, 5 times a power of ten at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let e = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * e)
}

fn chart_group(c: &Chart) -> Group {
    let pts: Vec<(f64, f64)> = c
        .series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|p| {
            p.0.is_finite() && p.1.is_finite() && (!c.log_y || p.1 > 0.0) && (!c.log_x || p.0 > 0.0)
        })
        .collect();
    let tx = |x: f64| if c.log_x { x.max(1e-9).log10() } else { x };
    let (mut x0, mut x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(tx(p.0)), a.1.max(tx(p.0)))
    });
    if !x0.is_finite() {
        (x0, x1) = (0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let ty = |y: f64| if c.log_y { y.max(1e-4).log10() } else { y };
    let (mut y0, mut y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(ty(p.1)), a.1.max(ty(p.1)))
    });
    if !y0.is_finite() {
        (y0, y1) = (0.0, 1.0);
    }
    if c.log_y {
        y0 = y0.floor();
        y1 = y1.ceil().max(y0 + 1.0);
    } else {
        y0 = y0.min(0.0);
        let top = if y1 <= y0 { y0 + 1.0 } else { y1 };
        y1 = y0 + nice_step((top - y0) / 5.0) * 5.0;
    }
    let pw = W - ML - MR;
    let ph = H - MT - MB;
    let sx = |x: f64| ML + (tx(x) - x0) / (x1 - x0) * pw;
    let sy = |y: f64| MT + ph - (ty(y) - y0) / (y1 - y0) * ph;
    let mut g = Group::new();
    g = g.add(
        Rectangle::new()
            .set("x", ML)
            .set("y", MT)
            .set("width", pw)
            .set("height", ph)
            .set("fill", "none")
            .set("stroke", "#444"),
    );
    g = g.add(text(ML + pw / 2.0, 18.0, &c.title, 13.0, "middle"));
    g = g.add(text(ML + pw / 2.0, H - 8.0, &c.x_label, 11.0, "middle"));
    g = g.add(
        text(14.0, MT + ph / 2.0, &c.y_label, 11.0, "middle")
            .set("transform", format!("rotate(-90 14 {})", MT + ph / 2.0)),
    );
    // Ticks.
    let xs: Vec<f64> = {
        let mut v: Vec<f64> = pts.iter().map(|p| p.0).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        if v.len() > 8 {
            let step = v.len().div_ceil(8);
            v = v.into_iter().step_by(step).collect();
        }
        v
    };
    for x in xs {
        g = g.add(
            Line::new()
                .set("x1", sx(x))
                .set("x2", sx(x))
                .set("y1", MT + ph)
                .set("y2", MT + ph + 4.0)
                .set("stroke", "#444"),
        );
        g = g.add(text(sx(x), MT + ph + 16.0, &trim(x), 10.0, "middle"));
    }
    let yticks: Vec<f64> = if c.log_y {
        (y0 as i32..=y1 as i32).map(|e| 10f64.powi(e)).collect()
    } else {
        (0..=5).map(|i| y0 + (y1 - y0) * i as f64 / 5.0).collect()
    };
    for y in yticks {
        g = g.add(
            Line::new()
                .set("x1", ML - 4.0)
                .set("x2", ML + pw)
                .set("y1", sy(y))
                .set("y2", sy(y))
                .set("stroke", "#ddd"),
        );
        g = g.add(text(ML - 6.0, sy(y) + 3.0, &trim(y), 10.0, "end"));
    }
    for (i, s) in c.series.iter().enumerate() {
        let p: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| {
                p.0.is_finite()
                    && p.1.is_finite()
                    && (!c.log_y || p.1 > 0.0)
                    && (!c.log_x || p.0 > 0.0)
            })
            .collect();
        let attr: String = p
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", sx(x), sy(y)))
            .collect::<Vec<_>>()
            .join(" ");
        g = g.add(
            Polyline::new()
                .set("points", attr)
                .set("fill", "none")
                .set("stroke", colour(i))
                .set("stroke-width", 2),
        );
        for &(x, y) in &p {
            g = g.add(
                Circle::new()
                    .set("cx", sx(x))
                    .set("cy", sy(y))
                    .set("r", 3)
                    .set("fill", colour(i)),
            );
        }
        let ly = MT + 10.0 + 16.0 * i as f64;
        g = g.add(
            Line::new()
                .set("x1", W - MR + 8.0)
                .set("x2", W - MR + 24.0)
                .set("y1", ly)
                .set("y2", ly)
                .set("stroke", colour(i))
                .set("stroke-width", 2),
        );
        g = g.add(text(W - MR + 28.0, ly + 4.0, &s.name, 10.0, "start"));
    }
    g
}

fn trim(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 100.0 || x.fract() == 0.0 {
        format!("{x:.0}")
    } else if x.abs() >= 1.0 {
        format!("{x:.1}")
    } else {
        let s = format!("{x:.3}");
        s.trim_end_matches('0').to_string()
    }
}

/// A figure: charts in a grid of `cols` columns, row by row.
pub(crate) fn figure(title: &str, charts: &[Chart], cols: usize) -> String {
    let rows = charts.len().div_ceil(cols.max(1));
    let (fw, fh) = (W * cols as f64, H * rows as f64 + 30.0);
    let mut doc = Document::new()
        .set("viewBox", (0.0, 0.0, fw, fh))
        .set("width", fw)
        .set("height", fh)
        .add(
            Rectangle::new()
                .set("width", fw)
                .set("height", fh)
                .set("fill", "white"),
        )
        .add(text(fw / 2.0, 20.0, title, 15.0, "middle"));
    for (i, c) in charts.iter().enumerate() {
        let (r, col) = (i / cols, i % cols);
        doc = doc.add(chart_group(c).set(
            "transform",
            format!("translate({}, {})", col as f64 * W, 30.0 + r as f64 * H),
        ));
    }
    doc.to_string()
}
