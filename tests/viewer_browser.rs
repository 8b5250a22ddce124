//! The HTML viewer in a real browser: headless Chromium opens `viewer.html`,
//! a driver script appended to the page clicks through the plan as a user
//! would (next, then back, first and last), reads every disc's position from
//! the page after each click, and collects every error the page reports. The
//! test compares those positions with the plan's.
//!
//! Needs Debian's `chromium` (`.ci/run` installs it). Without it the test says
//! so and passes, unless `REARRANGE_REQUIRE_BROWSER` is set (as in CI).
//! Run alone: `cargo test --release --test viewer_browser`.

mod common;

use rearrange::geometry::Point;
use rearrange::instance::Instance;
use rearrange::plan::{Plan, Status};
use rearrange::planners::{self, Context, Limits};
use rearrange::viewer::viewer_html;
use std::path::PathBuf;
use std::process::Command;

/// Records every error the page raises, before any of its scripts runs.
const CAPTURE: &str = r##"<script>
window.__errors = [];
window.addEventListener("error", e => window.__errors.push(String(e.message)));
const __consoleError = console.error;
console.error = (...a) => { window.__errors.push(a.join(" ")); __consoleError(...a); };
</script>"##;

/// Clicks through the plan and writes what it saw into `<pre id="test-result">`.
const DRIVER: &str = r##"<script>
(function () {
  const read = () => Array.from(document.querySelectorAll("#discs > g")).map(g => {
    const m = /translate\(([-0-9.e]+),\s*([-0-9.e]+)\)/.exec(g.getAttribute("transform") || "");
    return m ? [Number(m[1]), Number(m[2])] : null;
  });
  const click = id => document.getElementById(id).click();
  const forward = [read()];
  for (let k = 0; k < DATA.moves.length; k++) { click("next"); forward.push(read()); }
  const info = document.getElementById("info").textContent;
  click("back");
  const back = read();
  click("first");
  const first = read();
  click("last");
  const last = read();
  const pre = document.createElement("pre");
  pre.id = "test-result";
  pre.textContent = JSON.stringify({ forward, back, first, last, info, errors: window.__errors });
  document.body.appendChild(pre);
})();
</script>"##;

fn chromium() -> Option<PathBuf> {
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|name| {
            let out = Command::new("which").arg(name).output().ok()?;
            out.status
                .success()
                .then(|| PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
        })
}

/// The page after the driver ran, as Chromium's DOM dump.
fn run_in_browser(browser: &PathBuf, html: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rearrange-viewer-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let page = dir.join("viewer.html");
    let html = html
        .replacen("<head>", &format!("<head>\n{CAPTURE}"), 1)
        .replacen("</body>", &format!("{DRIVER}\n</body>"), 1);
    std::fs::write(&page, html).unwrap();
    let profile = dir.join("profile");
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=5000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

#[test]
fn the_viewer_plays_the_plan_move_by_move_in_a_real_browser() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("REARRANGE_REQUIRE_BROWSER").is_none(),
            "chromium is required here (REARRANGE_REQUIRE_BROWSER) but not installed"
        );
        eprintln!("chromium not found: the browser test is skipped (apt-get install chromium)");
        return;
    };
    let inst: Instance = common::fixture("two_rings.json");
    let ctx = Context::new(&inst, 0);
    let plan: Plan = planners::solve(
        planners::by_name("lazy").unwrap().as_ref(),
        &ctx,
        &Limits::with_time(Some(60.0)),
    );
    assert_eq!(plan.status, Status::Solved);
    let dom = run_in_browser(&browser, &viewer_html(&inst, &plan));
    let start = dom
        .find("<pre id=\"test-result\">")
        .expect("the driver ran and wrote its result");
    let body = &dom[start + "<pre id=\"test-result\">".len()..];
    let json = unescape(&body[..body.find("</pre>").unwrap()]);
    let seen: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(
        seen["errors"],
        serde_json::json!([]),
        "the page reported errors"
    );

    // Where every object should be after each prefix of the plan, in the
    // page's coordinates.
    // The page draws the workspace, padded by half a radius, into 800
    // pixels, y pointing down.
    let ring = inst.workspace.ring();
    let pad = 0.5 * inst.radius;
    let fold = |f: fn(f64, f64) -> f64, start: f64, c: fn(&Point) -> f64| {
        ring.iter().map(c).fold(start, f)
    };
    let (x0, x1) = (
        fold(f64::min, f64::MAX, |p| p.x) - pad,
        fold(f64::max, f64::MIN, |p| p.x) + pad,
    );
    let (y0, y1) = (
        fold(f64::min, f64::MAX, |p| p.y) - pad,
        fold(f64::max, f64::MIN, |p| p.y) + pad,
    );
    let scale = 800.0 / (x1 - x0).max(y1 - y0);
    let page = |p: Point| ((p.x - x0) * scale, (y1 - p.y) * scale);
    let mut at: Vec<Point> = inst.starts.clone();
    let mut expected = vec![at.clone()];
    for a in &plan.actions {
        at[a.object] = *a.path.last().unwrap();
        expected.push(at.clone());
    }
    let close = |got: &serde_json::Value, want: &[Point], what: &str| {
        let got = got.as_array().unwrap();
        assert_eq!(got.len(), want.len(), "{what}: discs on the page");
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            let (x, y) = page(*w);
            let (gx, gy) = (g[0].as_f64().unwrap(), g[1].as_f64().unwrap());
            assert!(
                (gx - x).abs() < 0.02 && (gy - y).abs() < 0.02,
                "{what}: object {i} at ({gx}, {gy}), the plan says ({x:.2}, {y:.2})"
            );
        }
    };
    let forward = seen["forward"].as_array().unwrap();
    assert_eq!(forward.len(), plan.actions.len() + 1);
    for (k, (got, want)) in forward.iter().zip(&expected).enumerate() {
        close(got, want, &format!("after {k} moves"));
    }
    let n = plan.actions.len();
    close(&seen["back"], &expected[n - 1], "after back");
    close(&seen["first"], &expected[0], "after first");
    close(&seen["last"], &expected[n], "after last");
    assert!(
        seen["info"].as_str().unwrap().starts_with("done"),
        "{}",
        seen["info"]
    );
}
