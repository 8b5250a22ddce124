//! The panel beside the picture: the legend, and the numbered list of the
//! plan's moves.

use super::{INVALID, LIST_LINES, PANEL, SMALL, dashed_ring, ends_at_goal, object_colour};
use crate::instance::Instance;
use crate::plan::Plan;
use svg::node::element::{Circle, Group, Polyline, Rectangle, Text};

pub(super) fn legend_height(inst: &Instance) -> f64 {
    let rows = if inst.radii.is_empty() { 6.0 } else { 7.0 };
    let turns = if inst.is_shaped() { 1.0 } else { 0.0 };
    (rows + turns) * 20.0 + 20.0
}

/// A legend's dashed ring on the row whose baseline is `y`.
fn legend_ring(x0: f64, y: f64, stroke: &str, width: f64, dash: &str) -> Circle {
    dashed_ring((x0 + 8.0, y - 4.0), 7.0, stroke, width, dash)
}

/// The legend, and the numbered list of the plan's moves.
pub(super) fn panel_layer(
    inst: &Instance,
    plan: Option<&Plan>,
    bad: Option<usize>,
    x0: f64,
) -> Group {
    let mut g = Group::new().set("class", "panel");
    let text = |x: f64, y: f64, t: &str, colour: &str| {
        Text::new(t)
            .set("x", x)
            .set("y", y)
            .set("font-size", SMALL)
            .set("font-family", "sans-serif")
            .set("fill", colour)
    };
    let mut y = 20.0;
    g = g.add(text(x0, y, "Legend", "#222").set("font-weight", "bold"));
    let c0 = object_colour(0);
    let row = |y: f64| y + 20.0;
    y = row(y);
    g = g.add(
        Circle::new()
            .set("cx", x0 + 8.0)
            .set("cy", y - 4.0)
            .set("r", 7)
            .set("fill", c0.clone())
            .set("stroke", "#222"),
    );
    g = g.add(text(x0 + 24.0, y, "start of object i (i)", "#222"));
    y = row(y);
    g = g.add(legend_ring(x0, y, &c0, 2.0, "3,2"));
    g = g.add(text(x0 + 24.0, y, "goal of object i (i')", "#222"));
    y = row(y);
    g = g.add(legend_ring(x0, y, "#888", 1.5, "1.5,2"));
    g = g.add(text(x0 + 24.0, y, "buffer of the instance (bk)", "#222"));
    y = row(y);
    g = g.add(
        Polyline::new()
            .set(
                "points",
                format!("{x0},{} {},{}", y - 4.0, x0 + 16.0, y - 4.0),
            )
            .set("stroke", c0.clone())
            .set("stroke-width", 2.5)
            .set("stroke-dasharray", "5,3"),
    );
    g = g.add(text(x0 + 24.0, y, "move that puts an object aside", "#222"));
    y = row(y);
    g = g.add(
        Rectangle::new()
            .set("x", x0 + 1.0)
            .set("y", y - 11.0)
            .set("width", 14)
            .set("height", 14)
            .set("rx", 7)
            .set("fill", "white")
            .set("stroke", c0),
    );
    g = g.add(text(x0 + 5.0, y, "k", "#222"));
    g = g.add(text(x0 + 24.0, y, "end of move number k", "#222"));
    if !inst.radii.is_empty() {
        y = row(y);
        let sizes: Vec<String> = inst
            .object_radii()
            .iter()
            .rev()
            .map(|r| format!("{r}"))
            .collect();
        g = g.add(text(
            x0,
            y,
            &format!("discs drawn to size: radii {}", sizes.join(", ")),
            "#222",
        ));
    }
    if inst.is_shaped() {
        y = row(y);
        g = g.add(super::turn_mark_at(
            x0 + 8.0,
            y - 4.0,
            0.3,
            2.6,
            &object_colour(0),
            None,
        ));
        g = g.add(text(
            x0 + 24.0,
            y,
            "turn in place (its angle on hover)",
            "#222",
        ));
    }
    if bad.is_some() {
        y = row(y);
        g = g.add(text(x0, y, "red: the first invalid move", INVALID));
    }

    let Some(plan) = plan else {
        return g;
    };
    let y0 = legend_height(inst) + 20.0;
    let title = format!(
        "{}: {}, {} moves",
        plan.planner,
        plan.status,
        plan.actions.len()
    );
    g = g.add(text(x0, y0, &title, "#222").set("font-weight", "bold"));
    if plan.stats.culprits.as_ref().is_some_and(|c| !c.is_empty()) {
        // An unsolved plan lists no moves: the line below the title is free.
        g = g.add(legend_ring(x0, y0 + 20.0, INVALID, 3.0, "none"));
        g = g.add(text(
            x0 + 24.0,
            y0 + 20.0,
            "red rings: what makes a plan impossible",
            INVALID,
        ));
    }
    for (k, a) in plan.actions.iter().enumerate() {
        let (col, line) = (k / LIST_LINES, k % LIST_LINES);
        let x = x0 + col as f64 * (PANEL - 40.0);
        let y = y0 + 16.0 + line as f64 * 14.0;
        let what = if a.object >= inst.n() {
            "?".to_string()
        } else if ends_at_goal(inst, a) {
            "to its goal".to_string()
        } else {
            "aside".to_string()
        };
        let colour = if bad == Some(k) { INVALID } else { "#222" };
        g = g.add(text(x, y, &format!("{:>3}", k + 1), colour).set("xml:space", "preserve"));
        if a.object < inst.n() {
            g = g.add(
                Circle::new()
                    .set("cx", x + 31.0)
                    .set("cy", y - 4.0)
                    .set("r", 4)
                    .set("fill", object_colour(a.object)),
            );
        }
        g = g.add(text(
            x + 40.0,
            y,
            &format!("object {} {what}", a.object),
            colour,
        ));
    }
    g
}
