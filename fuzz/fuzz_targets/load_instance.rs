//! The instance loader on arbitrary bytes: it must return an instance or a
//! typed error, never panic; an accepted instance must survive a save/load round trip.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rearrange::instance::Instance;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(inst) = Instance::from_json(text) {
        let again = Instance::from_json(&inst.to_json()).expect("a saved instance loads");
        assert_eq!(again.n(), inst.n());
        let _ = inst.density();
    }
});
