//! The numeric flags of every command, given hostile values: huge, tiny,
//! negative, not finite, not numbers at all, and random ones. Whatever the
//! value, the command exits 0, 1 or 2, never panics, and leaves no output file
//! when it refuses the input (exit 2).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Values every numeric flag is given.
const NASTY: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "0.5",
    "1e20",
    "1e308",
    "1e309",
    "-1e309",
    "inf",
    "-inf",
    "NaN",
    "5e-324",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "340282366920938463463374607431768211456",
    "",
    " 3",
    "0x10",
    "1_000",
    "2/1",
    "1,2",
];

/// Random values: whole numbers of every size and doubles of every exponent.
fn random_values(count: usize) -> Vec<String> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..count)
        .map(|k| match k % 3 {
            0 => rng.random::<i64>().to_string(),
            1 => f64::from_bits(rng.random::<u64>()).to_string(),
            _ => (rng.random_range(-3i64..40)).to_string(),
        })
        .collect()
}

struct Case {
    /// The command line before the flag, with `{out}` for the output file.
    args: Vec<String>,
    flag: &'static str,
}

fn case(args: &[&str], flag: &'static str) -> Case {
    Case {
        args: args.iter().map(|s| s.to_string()).collect(),
        flag,
    }
}

fn run(args: &[String], out: &Path) -> std::process::Output {
    let args: Vec<String> = args
        .iter()
        .map(|a| a.replace("{out}", out.to_str().unwrap()))
        .collect();
    Command::new(env!("CARGO_BIN_EXE_rearrange"))
        .args(&args)
        .output()
        .unwrap()
}

#[test]
fn hostile_numbers_in_every_numeric_flag_never_crash() {
    let dir = std::env::temp_dir().join(format!("rearrange-flags-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ring = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/ring5.json");
    let ring = ring.to_str().unwrap();
    let small_bench = [
        "bench",
        "sweep",
        "--objects",
        "3",
        "--densities",
        "0.1",
        "--instances",
        "1",
        "--planners",
        "dfs-dp",
        "--time-limit",
        "5",
        "--out",
        "{out}",
    ];
    let generate = [
        "generate",
        "--objects",
        "3",
        "--density",
        "0.1",
        "-o",
        "{out}",
    ];
    let generate_shapes = [
        "generate",
        "--objects",
        "3",
        "--density",
        "0.1",
        "--shapes",
        "rect:2x1,disc:1",
        "-o",
        "{out}",
    ];
    let solve = ["solve", ring, "--time-limit", "5", "-o", "{out}"];
    let cases = vec![
        case(&generate, "--objects"),
        case(&generate, "--density"),
        case(&generate, "--seed"),
        case(&generate, "--workspace-width"),
        case(&generate, "--shapes"),
        case(&generate_shapes, "--workspace-width"),
        case(&generate_shapes, "--mix"),
        case(&solve, "--time-limit"),
        case(&solve, "--max-nodes"),
        case(&solve, "--seed"),
        case(&["demo", "--out", "{out}"], "--seed"),
        case(&small_bench, "--time-limit"),
        case(&small_bench, "--threads"),
        case(&small_bench, "--objects"),
        case(&small_bench, "--densities"),
        case(&small_bench, "--instances"),
        case(&small_bench, "--max-nodes"),
        case(&small_bench, "--shard"),
    ];
    let values: Vec<String> = NASTY
        .iter()
        .map(|s| s.to_string())
        .chain(random_values(12))
        .collect();
    let mut runs = 0;
    for c in &cases {
        for v in &values {
            // The demo is slow to run to the end: only what it refuses.
            if c.args[0] == "demo" && v.parse::<u64>().is_ok() {
                continue;
            }
            runs += 1;
            let out = dir.join(format!("out-{runs}"));
            let mut args = c.args.clone();
            args.push(c.flag.to_string());
            args.push(v.clone());
            let got = run(&args, &out);
            let stderr = String::from_utf8_lossy(&got.stderr);
            let code = got.status.code();
            assert!(
                matches!(code, Some(0..=2)) && !stderr.contains("panicked"),
                "{args:?}: exit {code:?}\n{stderr}"
            );
            if code == Some(2) {
                assert!(!out.exists(), "{args:?}: output left behind after exit 2");
                assert!(stderr.starts_with("error:"), "{args:?}: {stderr}");
            }
        }
    }
    assert!(runs > 300, "{runs}");
    let _ = std::fs::remove_dir_all(&dir);
}
