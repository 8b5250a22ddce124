//! Load-then-solve on small instances: whatever the loader accepts (up to 6
//! objects), every planner must answer without panicking within its time
//! limit, and a `solved` plan must pass the checker.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rearrange::instance::Instance;
use rearrange::plan::{Status, check};
use rearrange::planners::{self, Context, Limits};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(inst) = Instance::from_json(text) else {
        return;
    };
    if inst.n() > 6 || 2 * inst.n() + inst.buffers.len() > 20 {
        return;
    }
    for name in ["lazy", "dfs-dp", "informed", "optimal", "fmrs"] {
        let p = planners::by_name(name).expect("registered");
        let ctx = Context::new(&inst, 1);
        let plan = planners::solve(p.as_ref(), &ctx, &Limits::with_time(Some(0.5)));
        if plan.status == Status::Solved {
            check(&inst, &plan).expect("a solved plan passes the checker");
        }
    }
});
