//! SVG pictures of instances, their regions and plans.
//!
//! Starts are solid discs with the object's number, goals dashed circles with
//! the number and a prime (`3'`) drawn above everything else, the instance's
//! buffers dotted circles (`b0`, `b1`, ...); regions are filled with a colour
//! derived from their interference set. A plan's moves are drawn along their
//! exact polylines (dashed when the object is put down away from its goal),
//! each with a numbered badge at its end, placed where it overlaps no other
//! badge (a thin line leads back when it had to move away). A panel beside the
//! picture holds the legend and, for a plan, the numbered list of its moves.
//! The first invalid action of a plan, when there is one, is drawn in red.

use crate::geometry::Point;
use crate::instance::Instance;
use crate::plan::Plan;
use crate::regions::RegionGraph;
use panel::{legend_height, panel_layer};
use svg::Document;
use svg::node::element::{Circle, Group, Line, Polygon, Polyline, Rectangle, Text};

mod panel;

/// What to draw besides the instance.
#[derive(Default)]
pub struct RenderOptions<'a> {
    /// Regions, coloured by interference set.
    pub regions: Option<&'a RegionGraph>,
    /// A plan whose paths are drawn.
    pub plan: Option<&'a Plan>,
    /// The first invalid action of the plan (see `plan::check`), marked in red.
    pub bad_action: Option<usize>,
}

/// A colour for object `i`, distinct for neighbours in index order.
pub(crate) fn object_colour(i: usize) -> String {
    let hue = (i as f64 * 137.508) % 360.0;
    format!("hsl({hue:.1}, 70%, 45%)")
}

/// Maps plane coordinates to SVG coordinates (y pointing down).
#[derive(Clone, Copy)]
pub(crate) struct Frame {
    lo: Point,
    hi: Point,
    scale: f64,
}

impl Frame {
    /// A frame fitting the instance's workspace into about 800 pixels.
    pub(crate) fn new(inst: &Instance) -> Self {
        let (lo, hi) = crate::geometry::bbox(&inst.workspace.ring());
        let pad = inst.radius * 0.5;
        let (lo, hi) = (
            lo.minus(Point::new(pad, pad)),
            hi.plus(Point::new(pad, pad)),
        );
        let scale = 800.0 / (hi.x - lo.x).max(hi.y - lo.y);
        Frame { lo, hi, scale }
    }
    /// SVG coordinates of a plane point.
    pub(crate) fn map(&self, p: Point) -> (f64, f64) {
        (
            (p.x - self.lo.x) * self.scale,
            (self.hi.y - p.y) * self.scale,
        )
    }
    /// A plane length in pixels.
    pub(crate) fn len(&self, l: f64) -> f64 {
        l * self.scale
    }
    /// Width and height in pixels.
    pub(crate) fn size(&self) -> (f64, f64) {
        (
            (self.hi.x - self.lo.x) * self.scale,
            (self.hi.y - self.lo.y) * self.scale,
        )
    }
    /// An SVG `points` attribute for a polyline.
    pub(crate) fn points(&self, pts: &[Point]) -> String {
        pts.iter()
            .map(|&p| {
                let (x, y) = self.map(p);
                format!("{x:.2},{y:.2}")
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// Width of the panel beside the picture: legend and list of moves.
const PANEL: f64 = 230.0;
/// Lines of the list of moves per column of the panel.
const LIST_LINES: usize = 52;
/// Font size of badges, labels and the panel, in pixels.
const SMALL: f64 = 11.0;
/// Colour of an invalid action.
const INVALID: &str = "#d00000";

/// The workspace, obstacles, starts and goals (and optional regions and plan) as an SVG document.
pub fn render(inst: &Instance, opts: &RenderOptions) -> String {
    let f = Frame::new(inst);
    let (w, h) = f.size();
    let moves = opts.plan.map_or(0, |p| p.actions.len());
    let columns = moves.div_ceil(LIST_LINES).max(1);
    let panel = PANEL + (columns - 1) as f64 * (PANEL - 40.0);
    let total_h = h.max(legend_height(inst) + 30.0 + (moves.min(LIST_LINES) as f64 + 1.0) * 14.0);
    let mut doc = Document::new()
        .set("viewBox", (0.0, 0.0, w + panel, total_h))
        .set("width", w + panel)
        .set("height", total_h)
        .add(
            Rectangle::new()
                .set("width", w + panel)
                .set("height", total_h)
                .set("fill", "white"),
        );
    doc = doc.add(
        Polygon::new()
            .set("points", f.points(&inst.workspace.ring()))
            .set("fill", "#f4f4f0")
            .set("stroke", "#333")
            .set("stroke-width", 2),
    );
    if let Some(g) = opts.regions {
        doc = doc.add(regions_layer(g, &f));
    }
    for o in &inst.obstacles {
        doc = doc.add(
            Polygon::new()
                .set("points", f.points(o))
                .set("fill", "#777")
                .set("stroke", "#333"),
        );
    }
    doc = doc.add(buffers_layer(inst, &f));
    doc = doc.add(goals_layer(inst, &f));
    if let Some(plan) = opts.plan {
        doc = doc.add(paths_layer(inst, plan, &f, opts.bad_action));
    }
    doc = doc.add(starts_layer(inst, &f));
    doc = doc.add(goal_labels_layer(inst, &f));
    if let Some(plan) = opts.plan {
        doc = doc.add(badges_layer(inst, plan, &f, opts.bad_action));
        doc = doc.add(culprits_layer(inst, plan, &f));
    }
    doc = doc.add(panel_layer(inst, opts.plan, opts.bad_action, w + 15.0));
    doc.to_string()
}

fn label(x: f64, y: f64, size: f64, text: &str, colour: &str) -> Text {
    Text::new(text)
        .set("x", x)
        .set("y", y + size * 0.35)
        .set("font-size", size)
        .set("font-family", "sans-serif")
        .set("text-anchor", "middle")
        .set("fill", colour)
}

/// A label with a white halo, legible over anything.
fn halo_label(x: f64, y: f64, size: f64, text: &str, colour: &str) -> Text {
    label(x, y, size, text, colour)
        .set("stroke", "white")
        .set("stroke-width", (size * 0.25).max(2.0))
        .set("stroke-linejoin", "round")
        .set("paint-order", "stroke")
        .set("font-weight", "bold")
}

fn disc_font(inst: &Instance, f: &Frame) -> f64 {
    let smallest = if inst.is_shaped() {
        (0..inst.n())
            .map(|i| object_size(inst, i))
            .fold(f64::INFINITY, f64::min)
    } else {
        inst.smallest_radius()
    };
    (f.len(smallest) * 0.9).clamp(6.0, 24.0)
}

/// Object `i`'s outline placed at `pose`, for a table of shapes (`None`
/// for a disc, drawn as a circle).
pub(crate) fn placed_outline(
    inst: &Instance,
    i: usize,
    pose: crate::geometry::shape::Pose,
) -> Option<Vec<Point>> {
    let shape = inst.shape_of(i);
    if !inst.is_shaped() || shape.is_disc() {
        return None;
    }
    Some(
        shape
            .outline(48)
            .into_iter()
            .map(|v| crate::geometry::shape::rotate(v, pose.theta).plus(pose.at))
            .collect(),
    )
}

/// Object `i`'s radius as drawn: its disc's (on a table of shapes, the
/// disc shape's radius).
pub(crate) fn drawn_radius(inst: &Instance, i: usize) -> f64 {
    if inst.is_shaped() {
        inst.shape_of(i).reach()
    } else {
        inst.radius_of(i)
    }
}

/// The size of object `i` for its label and rings: its radius, or for a
/// shape the radius of the disc of its area.
fn object_size(inst: &Instance, i: usize) -> f64 {
    if inst.is_shaped() {
        (inst.shape_of(i).area() / std::f64::consts::PI).sqrt()
    } else {
        inst.radius_of(i)
    }
}

fn buffers_layer(inst: &Instance, f: &Frame) -> Group {
    let mut g = Group::new().set("class", "buffers");
    // A buffer of the instance holds the smallest disc (and larger ones
    // where they fit).
    let r = f.len(inst.smallest_radius());
    for (i, b) in inst.buffers.iter().enumerate() {
        let (x, y) = f.map(*b);
        g = g.add(dashed_ring((x, y), r, "#888", 1.5, "1.5,3").set("data-buffer", i));
        g = g.add(halo_label(x, y, SMALL, &format!("b{i}"), "#666"));
    }
    g
}

fn goals_layer(inst: &Instance, f: &Frame) -> Group {
    let mut g = Group::new().set("class", "goals");
    for (i, goal) in inst.goals.iter().enumerate() {
        let (x, y) = f.map(*goal);
        if let Some(ring) = placed_outline(inst, i, inst.goal_pose(i)) {
            g = g.add(
                Polygon::new()
                    .set("points", f.points(&ring))
                    .set("fill", "none")
                    .set("stroke", object_colour(i))
                    .set("stroke-width", 2.0)
                    .set("stroke-dasharray", "5,4"),
            );
            continue;
        }
        let r = f.len(drawn_radius(inst, i));
        g = g.add(dashed_ring((x, y), r, &object_colour(i), 2.0, "5,4"));
    }
    g
}

fn starts_layer(inst: &Instance, f: &Frame) -> Group {
    let mut g = Group::new().set("class", "starts");
    let font = disc_font(inst, f);
    for (i, s) in inst.starts.iter().enumerate() {
        let (x, y) = f.map(*s);
        if let Some(ring) = placed_outline(inst, i, inst.start_pose(i)) {
            g = g.add(
                Polygon::new()
                    .set("points", f.points(&ring))
                    .set("fill", object_colour(i))
                    .set("fill-opacity", 0.85)
                    .set("stroke", "#222"),
            );
        } else {
            let r = f.len(drawn_radius(inst, i));
            g = g.add(
                Circle::new()
                    .set("cx", x)
                    .set("cy", y)
                    .set("r", r)
                    .set("fill", object_colour(i))
                    .set("fill-opacity", 0.85)
                    .set("stroke", "#222"),
            );
        }
        g = g.add(label(x, y, font, &i.to_string(), "white"));
    }
    g
}

/// Goal labels, drawn over the discs so that none hides under a start.
fn goal_labels_layer(inst: &Instance, f: &Frame) -> Group {
    let mut g = Group::new().set("class", "goal-labels");
    let font = (disc_font(inst, f) * 0.8).max(SMALL);
    for (i, goal) in inst.goals.iter().enumerate() {
        let (x, y) = f.map(*goal);
        let r = f.len(object_size(inst, i));
        // In the upper half of the goal circle, where a start disc that
        // covers the goal's centre leaves the label apart from its own number.
        g = g.add(halo_label(
            x,
            y - 0.5 * r,
            font,
            &format!("{i}'"),
            &object_colour(i),
        ));
    }
    g
}

fn ends_at_goal(inst: &Instance, a: &crate::plan::Action) -> bool {
    a.path
        .last()
        .is_some_and(|&e| e.dist(inst.goals[a.object]) <= 1e-9 * inst.radius.max(1.0))
}

fn paths_layer(inst: &Instance, plan: &Plan, f: &Frame, bad: Option<usize>) -> Group {
    let mut layer = Group::new().set("class", "plan");
    for (k, a) in plan.actions.iter().enumerate() {
        if a.object >= inst.n() || a.path.is_empty() {
            continue;
        }
        let invalid = bad == Some(k);
        let mut line = Polyline::new()
            .set("points", f.points(&a.path))
            .set("fill", "none")
            .set(
                "stroke",
                if invalid {
                    INVALID.to_string()
                } else {
                    object_colour(a.object)
                },
            )
            .set("stroke-width", if invalid { 4.0 } else { 2.5 })
            .set("stroke-linejoin", "round")
            .set("stroke-opacity", 0.9)
            .set("data-move", k + 1);
        if !ends_at_goal(inst, a) || invalid {
            line = line.set("stroke-dasharray", "7,4");
        }
        layer = layer.add(line);
        for (at, from, to) in turns_in_place(a) {
            layer = layer.add(turn_mark(
                f,
                at,
                from,
                to,
                &object_colour(a.object),
                a.object,
            ));
        }
        if !ends_at_goal(inst, a) {
            // Where the object is put down: a small diamond.
            let (x, y) = f.map(*a.path.last().unwrap());
            let d = 4.0;
            layer = layer.add(
                Polygon::new()
                    .set(
                        "points",
                        format!("{x},{} {},{y} {x},{} {},{y}", y - d, x + d, y + d, x - d),
                    )
                    .set("fill", object_colour(a.object))
                    .set("stroke", "#222")
                    .set("stroke-width", 0.8),
            );
        }
    }
    layer
}

/// The turns in place of an action: where, and from which angle to which
/// (consecutive turn steps at one point merged), in order.
pub(crate) fn turns_in_place(a: &crate::plan::Action) -> Vec<(Point, f64, f64)> {
    let mut out: Vec<(Point, f64, f64)> = Vec::new();
    if a.angles.len() != a.path.len() {
        return out;
    }
    let mut merging = false;
    for k in 1..a.path.len() {
        if a.angles[k] == a.angles[k - 1] {
            merging = false;
            continue;
        }
        match out.last_mut() {
            Some(last) if merging && last.0 == a.path[k] => last.2 = a.angles[k],
            _ => out.push((a.path[k - 1], a.angles[k - 1], a.angles[k])),
        }
        merging = true;
    }
    out
}

/// A turn in place drawn as an arc round the pivot, through the angles it
/// sweeps (at most nearly a whole turn), with an arrowhead at its end and a
/// tooltip naming the object and the angle.
fn turn_mark(f: &Frame, at: Point, from: f64, to: f64, colour: &str, object: usize) -> Group {
    let (cx, cy) = f.map(at);
    turn_mark_at(cx, cy, from, to, colour, Some(object))
}

/// [`turn_mark`] at picture coordinates `cx, cy` (the legend's has no object).
pub(crate) fn turn_mark_at(
    cx: f64,
    cy: f64,
    from: f64,
    to: f64,
    colour: &str,
    object: Option<usize>,
) -> Group {
    use std::f64::consts::PI;
    // Round the badge that may stand on the pivot.
    let r = if object.is_some() { 13.0 } else { 7.0 };
    let sweep = (to - from).clamp(-1.95 * PI, 1.95 * PI);
    // The plane's y points up, the picture's down: angles flip sign.
    let point = |t: f64| (cx + r * t.cos(), cy - r * t.sin());
    let (x0, y0) = point(from);
    let (x1, y1) = point(from + sweep);
    let large = u8::from(sweep.abs() > PI);
    // SVG's sweep flag 1 is clockwise on the screen: a turn clockwise in the plane.
    let flag = u8::from(sweep < 0.0);
    let d = format!("M {x0:.2} {y0:.2} A {r} {r} 0 {large} {flag} {x1:.2} {y1:.2}");
    // The arrowhead points along the turn at its end.
    let end = from + sweep;
    let dir = if sweep > 0.0 { 1.0 } else { -1.0 };
    let (tx, ty) = (-end.sin() * dir, -end.cos() * dir); // along the arc, on the screen
    let (nx, ny) = (end.cos(), -end.sin()); // outwards, on the screen
    let head = format!(
        "{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}",
        x1 + 5.0 * tx,
        y1 + 5.0 * ty,
        x1 + 3.5 * nx,
        y1 + 3.5 * ny,
        x1 - 3.5 * nx,
        y1 - 3.5 * ny
    );
    let mut g = Group::new().set("class", "turn");
    if let Some(i) = object {
        g = g.add(svg::node::element::Title::new(format!(
            "object {i} turns {:+.0}\u{b0} here",
            (to - from).to_degrees()
        )));
    }
    // A white halo keeps the arc visible over the object's own colour.
    g.add(
        svg::node::element::Path::new()
            .set("d", d.clone())
            .set("fill", "none")
            .set("stroke", "white")
            .set("stroke-width", 4.5),
    )
    .add(
        svg::node::element::Path::new()
            .set("d", d)
            .set("fill", "none")
            .set("stroke", colour.to_string())
            .set("stroke-width", 2.0),
    )
    .add(
        Polygon::new()
            .set("points", head)
            .set("fill", colour.to_string())
            .set("stroke", "white")
            .set("stroke-width", 0.8),
    )
}

/// Badge boxes placed so far: centres and half sizes, to keep badges apart.
struct Placed(Vec<(f64, f64, f64, f64)>);

impl Placed {
    fn free(&self, x: f64, y: f64, hw: f64, hh: f64) -> bool {
        self.0
            .iter()
            .all(|&(px, py, pw, ph)| (x - px).abs() >= hw + pw || (y - py).abs() >= hh + ph)
    }
}

/// Move numbers in badges at the end of each move, each placed at the first
/// of a spiral of spots around the end point where it overlaps no badge.
fn badges_layer(inst: &Instance, plan: &Plan, f: &Frame, bad: Option<usize>) -> Group {
    let mut layer = Group::new().set("class", "badges");
    let mut placed = Placed(Vec::new());
    let step = (f.len(inst.radius) * 0.6).max(10.0);
    for (k, a) in plan.actions.iter().enumerate() {
        let Some(&end) = a.path.last() else { continue };
        if a.object >= inst.n() {
            continue;
        }
        let text = format!("{}", k + 1);
        let hw = 3.5 + 3.3 * text.len() as f64;
        let hh = 7.0;
        let (ex, ey) = f.map(end);
        let mut at = (ex, ey);
        'search: for ring in 0..8 {
            let spots = if ring == 0 { 1 } else { 8 * ring };
            for j in 0..spots {
                let ang =
                    std::f64::consts::TAU * j as f64 / spots as f64 - std::f64::consts::FRAC_PI_2;
                let (x, y) = (
                    ex + ring as f64 * step * ang.cos(),
                    ey + ring as f64 * step * ang.sin(),
                );
                if placed.free(x, y, hw, hh) {
                    at = (x, y);
                    break 'search;
                }
            }
        }
        placed.0.push((at.0, at.1, hw, hh));
        let invalid = bad == Some(k);
        let colour = if invalid {
            INVALID.to_string()
        } else {
            object_colour(a.object)
        };
        if (at.0 - ex).hypot(at.1 - ey) > 1.0 {
            layer = layer.add(
                Line::new()
                    .set("x1", ex)
                    .set("y1", ey)
                    .set("x2", at.0)
                    .set("y2", at.1)
                    .set("stroke", "#555")
                    .set("stroke-width", 0.8),
            );
        }
        layer = layer.add(
            Rectangle::new()
                .set("x", at.0 - hw)
                .set("y", at.1 - hh)
                .set("width", 2.0 * hw)
                .set("height", 2.0 * hh)
                .set("rx", hh)
                .set("fill", "white")
                .set("stroke", colour.clone())
                .set("stroke-width", if invalid { 2.5 } else { 1.5 })
                .set("data-badge", k + 1),
        );
        layer = layer.add(label(at.0, at.1, SMALL, &text, "#222"));
    }
    layer
}

/// Red rings round the starts of the objects that make the instance
/// impossible (a plan's `culprits`), and round their goals, dashed.
fn culprits_layer(inst: &Instance, plan: &Plan, f: &Frame) -> Group {
    let mut g = Group::new().set("class", "culprits");
    for &i in plan.stats.culprits.iter().flatten() {
        if i >= inst.n() {
            continue;
        }
        let r = f.len(object_size(inst, i));
        // The start ringed solid, the goal dashed.
        for (at, width, dashes) in [(inst.starts[i], 3.0, "none"), (inst.goals[i], 2.0, "4,3")] {
            g = g.add(dashed_ring(f.map(at), r + 3.0, INVALID, width, dashes));
        }
    }
    g
}

/// A dashed ring (a goal, a buffer) centred at `c` in pixels.
pub(crate) fn dashed_ring(c: (f64, f64), r: f64, stroke: &str, width: f64, dash: &str) -> Circle {
    Circle::new()
        .set("cx", c.0)
        .set("cy", c.1)
        .set("r", r)
        .set("fill", "none")
        .set("stroke", stroke)
        .set("stroke-width", width)
        .set("stroke-dasharray", dash)
}

fn regions_layer(g: &RegionGraph, f: &Frame) -> Group {
    let mut layer = Group::new()
        .set("class", "regions")
        .set("fill-rule", "evenodd");
    // With discs of several sizes, the regions of the first layer (the
    // largest discs'): the others cover the same plane again.
    for (i, r) in g.regions.iter().enumerate().filter(|(_, r)| r.layer == 0) {
        let mut h: u64 = 0xcbf29ce484222325;
        for &w in r.interference.words() {
            h = (h ^ w).wrapping_mul(0x100000001b3);
        }
        let hue = h % 360;
        let light = 60 + (h >> 20) % 25;
        let d: String = r
            .shape
            .iter()
            .map(|ring| {
                format!(
                    "M {} Z ",
                    f.points(&g.space().grid.points(ring)).replace(' ', " L ")
                )
            })
            .collect();
        layer = layer.add(
            svg::node::element::Path::new()
                .set("d", d)
                .set("fill", format!("hsl({hue}, 55%, {light}%)"))
                .set("fill-opacity", 0.6)
                .set("stroke", "#fff")
                .set("stroke-width", 0.5)
                .set("data-region", i)
                .set("data-interference", format!("{:?}", r.interference)),
        );
    }
    layer
}
