//! A self-contained HTML plan viewer: the instance as SVG, the objects as discs
//! or outlines that move one at a time along the plan's exact polylines (and
//! turn where the plan turns them), with play, pause, step and speed
//! controls. No network access, no external files.

use crate::instance::Instance;
use crate::plan::Plan;
use crate::render::{Frame, object_colour};
use serde_json::json;

/// The viewer page for `plan` on `inst`.
pub fn viewer_html(inst: &Instance, plan: &Plan) -> String {
    let f = Frame::new(inst);
    let (w, h) = f.size();
    let map = |p: crate::geometry::Point| {
        let (x, y) = f.map(p);
        [round2(x), round2(y)]
    };
    let culprits = plan.stats.culprits.clone().unwrap_or_default();
    // Pixels point down: a plane angle turns the other way on the screen.
    let outline = |i: usize| -> Option<Vec<[f64; 2]>> {
        let shape = inst.shape_of(i);
        (inst.is_shaped() && !shape.is_disc()).then(|| {
            shape
                .outline(48)
                .iter()
                .map(|v| [round2(f.len(v.x)), round2(-f.len(v.y))])
                .collect()
        })
    };
    let objects: Vec<_> = (0..inst.n())
        .map(|i| {
            json!({
                "start": map(inst.starts[i]),
                "angle": inst.start_pose(i).theta,
                "goal": map(inst.goals[i]),
                "colour": object_colour(i),
                "radius": round2(f.len(crate::render::drawn_radius(inst, i))),
                "reach": round2(f.len(inst.shape_of(i).reach())),
                "outline": outline(i),
                "culprit": culprits.contains(&i),
            })
        })
        .collect();
    // Actions the instance cannot show (see `plan::check_shape`) are left out.
    let moves: Vec<_> = plan
        .actions
        .iter()
        .filter_map(|a| Some((a, *a.path.last()?)))
        .filter(|(a, _)| a.object < inst.n())
        .map(|(a, end)| {
            let to_goal = end.dist(inst.goals[a.object]) <= 1e-9 * inst.radius.max(1.0);
            json!({
                "object": a.object,
                "path": a.path.iter().map(|&p| map(p)).collect::<Vec<_>>(),
                "angles": (0..a.path.len()).map(|k| a.angle(k)).collect::<Vec<_>>(),
                "to_goal": to_goal,
            })
        })
        .collect();
    let data = json!({
        "radius": round2(f.len(inst.smallest_radius())),
        "objects": objects,
        "moves": moves,
        "status": plan.status.to_string(),
        "reason": plan.stats.reason.clone().unwrap_or_default(),
        "planner": plan.planner,
    });
    let background = background_svg(inst, &f);
    TEMPLATE
        .replace("__WIDTH__", &format!("{w:.0}"))
        .replace("__HEIGHT__", &format!("{h:.0}"))
        .replace("__BACKGROUND__", &background)
        .replace("__DATA__", &data.to_string())
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// Workspace, obstacles, buffers and goal outlines (the static layer).
fn background_svg(inst: &Instance, f: &Frame) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        r##"<polygon points="{}" fill="#f4f4f0" stroke="#333" stroke-width="2"/>"##,
        f.points(&inst.workspace.ring())
    ));
    for o in &inst.obstacles {
        s.push_str(&format!(
            r##"<polygon points="{}" fill="#777" stroke="#333"/>"##,
            f.points(o)
        ));
    }
    let r = f.len(inst.smallest_radius());
    for b in &inst.buffers {
        let (x, y) = f.map(*b);
        s.push_str(&format!(
            r##"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" fill="none" stroke="#999" stroke-dasharray="2,3"/>"##
        ));
    }
    let font = (r * 0.9).clamp(6.0, 24.0);
    for (i, g) in inst.goals.iter().enumerate() {
        let (x, y) = f.map(*g);
        let c = object_colour(i);
        if let Some(ring) = crate::render::placed_outline(inst, i, inst.goal_pose(i)) {
            s.push_str(&format!(
                r##"<polygon points="{}" fill="none" stroke="{c}" stroke-width="2" stroke-dasharray="5,4"/><text x="{x:.2}" y="{:.2}" font-size="{font:.1}" font-family="sans-serif" text-anchor="middle" fill="{c}">{i}'</text>"##,
                f.points(&ring),
                y + font * 0.35
            ));
            continue;
        }
        let r = f.len(crate::render::drawn_radius(inst, i));
        s.push_str(&format!(
            r##"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" fill="none" stroke="{c}" stroke-width="2" stroke-dasharray="5,4"/><text x="{x:.2}" y="{:.2}" font-size="{font:.1}" font-family="sans-serif" text-anchor="middle" fill="{c}">{i}'</text>"##,
            y + font * 0.35
        ));
    }
    s
}

const TEMPLATE: &str = r##"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>rearrange plan viewer</title>
<style>
  body { font-family: sans-serif; margin: 16px; color: #222; }
  #controls { margin: 8px 0; display: flex; gap: 8px; align-items: center; flex-wrap: wrap; }
  button { font-size: 15px; padding: 4px 10px; display: inline-flex; align-items: center; gap: 5px; }
  .icon { fill: currentColor; }
  #info { font-size: 15px; min-width: 24em; }
  svg { border: 1px solid #ccc; max-width: 100%; height: auto; }
</style>
</head>
<body>
<div id="controls">
  <button id="first" title="back to the start (Home)"><svg class="icon" viewBox="0 0 14 14" width="14" height="14" aria-hidden="true"><rect x="2" y="2" width="2" height="10"/><polygon points="12,2 12,12 5,7"/></svg> first</button>
  <button id="back" title="previous move (Left)"><svg class="icon" viewBox="0 0 14 14" width="14" height="14" aria-hidden="true"><polygon points="11,2 11,12 4,7"/></svg> back</button>
  <button id="play" title="play or pause (Space)"><span id="play-icon"><svg class="icon" viewBox="0 0 14 14" width="14" height="14" aria-hidden="true"><polygon points="3,2 3,12 12,7"/></svg></span> <span id="play-word">play</span></button>
  <button id="next" title="next move (Right)"><svg class="icon" viewBox="0 0 14 14" width="14" height="14" aria-hidden="true"><polygon points="3,2 3,12 10,7"/></svg> next</button>
  <button id="last" title="the end (End)"><svg class="icon" viewBox="0 0 14 14" width="14" height="14" aria-hidden="true"><polygon points="2,2 2,12 9,7"/><rect x="10" y="2" width="2" height="10"/></svg> last</button>
  <label>speed <input id="speed" type="range" min="0.25" max="4" step="0.25" value="1"></label>
  <span id="info"></span>
</div>
<svg id="view" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 __WIDTH__ __HEIGHT__" width="__WIDTH__" height="__HEIGHT__">
<rect width="__WIDTH__" height="__HEIGHT__" fill="white"/>
<g id="background">__BACKGROUND__</g>
<g id="trails"></g>
<g id="discs"></g>
</svg>
<script>
"use strict";
const DATA = __DATA__;
const NS = "http://www.w3.org/2000/svg";
const PLAY_ICON = '<svg class="icon" viewBox="0 0 14 14" width="14" height="14" aria-hidden="true"><polygon points="3,2 3,12 12,7"/></svg>';
const PAUSE_ICON = '<svg class="icon" viewBox="0 0 14 14" width="14" height="14" aria-hidden="true"><rect x="3" y="2" width="3" height="10"/><rect x="8" y="2" width="3" height="10"/></svg>';
const discs = document.getElementById("discs");
const trails = document.getElementById("trails");
const info = document.getElementById("info");
const playButton = document.getElementById("play");
const speed = document.getElementById("speed");
const r = DATA.radius;
const font = Math.min(24, Math.max(6, r * 0.9));
// Positions after each prefix of moves: positions[k][i] is object i after k moves.
// A pose is [x, y, angle] (pixels, radians counter-clockwise in the plane).
const poses = m => m.path.map((p, k) => [p[0], p[1], m.angles[k]]);
const positions = [DATA.objects.map(o => [o.start[0], o.start[1], o.angle])];
for (const m of DATA.moves) {
  const next = positions[positions.length - 1].slice();
  const ps = poses(m);
  next[m.object] = ps[ps.length - 1];
  positions.push(next);
}
const shapes = [];
const nodes = DATA.objects.map((o, i) => {
  const g = document.createElementNS(NS, "g");
  g.setAttribute("data-object", i);
  let c;
  if (o.outline) {
    c = document.createElementNS(NS, "polygon");
    c.setAttribute("points", o.outline.map(p => p.join(",")).join(" "));
  } else {
    c = document.createElementNS(NS, "circle");
    c.setAttribute("r", o.radius);
  }
  shapes.push(c);
  c.setAttribute("fill", o.colour);
  c.setAttribute("fill-opacity", "0.85");
  c.setAttribute("stroke", o.culprit ? "#d00000" : "#222");
  if (o.culprit) c.setAttribute("stroke-width", Math.max(2, o.radius * 0.25));
  const t = document.createElementNS(NS, "text");
  t.textContent = i;
  t.setAttribute("font-size", font);
  t.setAttribute("font-family", "sans-serif");
  t.setAttribute("text-anchor", "middle");
  t.setAttribute("fill", "white");
  t.setAttribute("y", font * 0.35);
  g.appendChild(c);
  g.appendChild(t);
  discs.appendChild(g);
  return g;
});
function place(i, p) {
  nodes[i].setAttribute("transform", `translate(${p[0]},${p[1]})`);
  // The outline turns (the plane's counter-clockwise is clockwise on screen); the label stays upright.
  if (DATA.objects[i].outline) shapes[i].setAttribute("transform", `rotate(${-p[2] * 180 / Math.PI})`);
}
// Arc length along a move, a turn counting as the distance its farthest point travels.
function lengths(path, reach) {
  const acc = [0];
  for (let k = 1; k < path.length; k++) {
    const slide = Math.hypot(path[k][0] - path[k - 1][0], path[k][1] - path[k - 1][1]);
    acc.push(acc[k - 1] + slide + Math.abs(path[k][2] - path[k - 1][2]) * reach);
  }
  return acc;
}
function along(path, acc, s) {
  for (let k = 1; k < path.length; k++) {
    if (s <= acc[k] || k === path.length - 1) {
      const seg = acc[k] - acc[k - 1];
      const t = seg > 0 ? Math.min(1, Math.max(0, (s - acc[k - 1]) / seg)) : 1;
      const a = path[k - 1], b = path[k];
      return [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])];
    }
  }
  return path[path.length - 1];
}
function drawTrails(upto, current) {
  trails.replaceChildren();
  DATA.moves.forEach((m, k) => {
    if (k > upto) return;
    const pl = document.createElementNS(NS, "polyline");
    pl.setAttribute("points", m.path.map(p => p.join(",")).join(" "));
    pl.setAttribute("fill", "none");
    pl.setAttribute("stroke", DATA.objects[m.object].colour);
    pl.setAttribute("stroke-width", k === current ? 3 : 1.5);
    pl.setAttribute("stroke-opacity", k === current ? 0.95 : 0.3);
    if (!m.to_goal) pl.setAttribute("stroke-dasharray", "6,4");
    trails.appendChild(pl);
  });
}
let step = 0;          // moves completed
let progress = 0;      // arc length travelled in the current move
let playing = false;
let last = null;
function describe() {
  const n = DATA.moves.length;
  if (DATA.status !== "solved") {
    const why = DATA.reason ? `: ${DATA.reason}` : "";
    const marked = DATA.objects.some(o => o.culprit) ? " (red rings: the objects that make it impossible)" : "";
    info.textContent = `${DATA.planner}: ${DATA.status}, no moves to show${why}${marked}`;
    return;
  }
  if (step >= n) { info.textContent = `done: ${n} moves (${DATA.planner})`; return; }
  const m = DATA.moves[step];
  info.textContent = `move ${step + 1} of ${n}: object ${m.object} to ${m.to_goal ? "its goal" : "a buffer"}`;
}
function show() {
  positions[step].forEach((p, i) => place(i, p));
  if (step < DATA.moves.length && progress > 0) {
    const m = DATA.moves[step];
    const ps = poses(m);
    place(m.object, along(ps, lengths(ps, DATA.objects[m.object].reach), progress));
  }
  drawTrails(Math.min(step, DATA.moves.length - 1), step < DATA.moves.length ? step : -1);
  describe();
}
function setPlaying(p) {
  playing = p && step < DATA.moves.length;
  document.getElementById("play-icon").innerHTML = playing ? PAUSE_ICON : PLAY_ICON;
  document.getElementById("play-word").textContent = playing ? "pause" : "play";
  last = null;
  if (playing) requestAnimationFrame(tick);
}
function tick(now) {
  if (!playing) return;
  if (last !== null) {
    const m = DATA.moves[step];
    const acc = lengths(poses(m), DATA.objects[m.object].reach);
    progress += (now - last) / 1000 * 6 * r * Number(speed.value);
    if (progress >= acc[acc.length - 1]) {
      step += 1;
      progress = 0;
      if (step >= DATA.moves.length) { show(); setPlaying(false); return; }
    }
    show();
  }
  last = now;
  requestAnimationFrame(tick);
}
document.getElementById("first").onclick = () => { setPlaying(false); step = 0; progress = 0; show(); };
document.getElementById("last").onclick = () => { setPlaying(false); step = DATA.moves.length; progress = 0; show(); };
document.getElementById("next").onclick = () => { setPlaying(false); step = Math.min(DATA.moves.length, step + 1); progress = 0; show(); };
document.getElementById("back").onclick = () => { setPlaying(false); step = progress > 0 ? step : Math.max(0, step - 1); progress = 0; show(); };
playButton.onclick = () => {
  if (!playing && step >= DATA.moves.length) { step = 0; progress = 0; }
  setPlaying(!playing);
};
document.addEventListener("keydown", e => {
  const k = { " ": "play", ArrowRight: "next", ArrowLeft: "back", Home: "first", End: "last" }[e.key];
  if (k) { e.preventDefault(); document.getElementById(k).click(); }
});
show();
</script>
</body>
</html>
"##;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;
    use crate::plan::{Action, Status};

    #[test]
    fn the_page_embeds_every_move_and_needs_no_network() {
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 10, "height": 4},
                "starts": [[2, 2]], "goals": [[8, 2]]}"#,
        )
        .unwrap();
        let plan = Plan {
            status: Status::Solved,
            planner: "informed".into(),
            actions: vec![Action::sliding(
                0,
                vec![
                    Point::new(2.0, 2.0),
                    Point::new(5.0, 2.5),
                    Point::new(8.0, 2.0),
                ],
            )],
            stats: Default::default(),
        };
        let html = viewer_html(&inst, &plan);
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(!html.contains("__"), "a placeholder was left");
        assert!(!html.contains("<script src") && !html.contains("<link"));
        let data = html.split("const DATA = ").nth(1).unwrap();
        let data = data.split(";\n").next().unwrap();
        let v: serde_json::Value = serde_json::from_str(data).unwrap();
        assert_eq!(v["moves"].as_array().unwrap().len(), 1);
        assert_eq!(v["moves"][0]["path"].as_array().unwrap().len(), 3);
        assert_eq!(v["moves"][0]["to_goal"], true);
    }

    #[test]
    fn outlines_are_drawn_and_turns_carried() {
        // A 2 x 1 box that turns a quarter at its start, and a disc of radius
        // 0.5: the box drawn as its outline, the disc to its own radius.
        let inst = Instance::from_json(
            r#"{"workspace": {"width": 10, "height": 4},
                "shapes": [{"rectangle": [2, 1]}, {"disc": 0.5}],
                "starts": [[2, 2, 0], [8, 2]], "goals": [[2, 2, 1.5707963267948966], [8, 3]]}"#,
        )
        .unwrap();
        let turn = Action {
            object: 0,
            path: vec![Point::new(2.0, 2.0), Point::new(2.0, 2.0)],
            angles: vec![0.0, std::f64::consts::FRAC_PI_2],
        };
        let plan = Plan {
            status: Status::Solved,
            planner: "lazy".into(),
            actions: vec![
                turn,
                Action::sliding(1, vec![Point::new(8.0, 2.0), Point::new(8.0, 3.0)]),
            ],
            stats: Default::default(),
        };
        crate::plan::check(&inst, &plan).unwrap();
        let html = viewer_html(&inst, &plan);
        let data = html.split("const DATA = ").nth(1).unwrap();
        let v: serde_json::Value = serde_json::from_str(data.split(";\n").next().unwrap()).unwrap();
        let f = Frame::new(&inst);
        assert_eq!(v["objects"][0]["outline"].as_array().unwrap().len(), 4);
        assert!(v["objects"][1]["outline"].is_null());
        let r = v["objects"][1]["radius"].as_f64().unwrap();
        assert!((r - round2(f.len(0.5))).abs() < 1e-9, "{r}");
        assert_eq!(v["moves"][0]["angles"][1], std::f64::consts::FRAC_PI_2);
        // The picture draws the box's start and goal as outlines, the disc's
        // as circles.
        let svg = crate::render::render(&inst, &Default::default());
        for class in ["starts", "goals"] {
            let layer = svg.split(&format!("class=\"{class}\"")).nth(1).unwrap();
            let layer = layer.split("</g>").next().unwrap();
            assert_eq!(layer.matches("<polygon").count(), 1, "{layer}");
            assert_eq!(layer.matches("<circle").count(), 1, "{layer}");
        }
    }
}
