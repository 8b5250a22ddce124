//! The Python package's own tests (pytest, `python/tests`), run from
//! `cargo test` so that one command runs every test: builds and installs the
//! package (`pip install ./python`) in a virtual environment kept under
//! `target/`, then runs pytest against it and the command line.
//!
//! Needs `python3` (3.9 or later) with `venv` and access to PyPI for maturin,
//! numpy, pytest, MuJoCo (the `sim` extra) and mypy (whose `stubtest` checks the type stubs against the
//! module). Without them the test says so and passes, unless
//! `REARRANGE_REQUIRE_PYTHON` is set (as in CI).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

/// The tests share the virtual environment and the build folder: one at a time.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

fn run(cmd: &mut Command) -> Result<(), String> {
    let out = cmd.output().map_err(|e| format!("{cmd:?}: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{cmd:?} failed:\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// The virtual environment with maturin, numpy and pytest, made once.
fn venv(repo: &Path) -> Result<PathBuf, String> {
    let dir = repo.join("target").join("python-venv");
    let python = dir.join("bin").join("python");
    if !python.exists() {
        run(Command::new("python3").args(["-m", "venv"]).arg(&dir))?;
    }
    run(pip_install(&python).args(["maturin>=1.7,<2", "numpy", "pytest", "mypy"]))?;
    Ok(dir)
}

/// The virtual environment, or `None` (the test says it skipped `what`) when
/// there is none and `REARRANGE_REQUIRE_PYTHON` is not set.
fn venv_or_skip(repo: &Path, what: &str) -> Option<PathBuf> {
    let required = std::env::var_os("REARRANGE_REQUIRE_PYTHON").is_some();
    match venv(repo) {
        Ok(env) => Some(env),
        Err(e) if !required => {
            eprintln!("no Python environment, {what} skipped: {e}");
            None
        }
        Err(e) => panic!("{e}"),
    }
}

/// `python -m pip install --quiet`, the way every install here runs.
fn pip_install(python: &Path) -> Command {
    let mut cmd = Command::new(python);
    cmd.args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ]);
    cmd
}

#[test]
fn the_python_package_passes_its_tests() {
    let _turn = one_at_a_time();
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let Some(env) = venv_or_skip(&repo, "the Python tests are") else {
        return;
    };
    let python = env.join("bin").join("python");
    // The package as a user installs it, with the simulator's extra:
    // `pip install './python[sim]'` (MuJoCo, for `rearrange.sim`).
    run(pip_install(&python)
        .arg(format!("{}[sim]", repo.join("python").display()))
        .env("CARGO_TARGET_DIR", repo.join("target").join("python-build")))
    .unwrap_or_else(|e| panic!("{e}"));
    // The stubs agree with the module (names, signatures, defaults).
    run(Command::new(&python)
        .args(["-m", "mypy.stubtest", "rearrange._rearrange", "--allowlist"])
        .arg(repo.join("python").join("stubtest-allowlist.txt"))
        .current_dir(std::env::temp_dir()))
    .unwrap_or_else(|e| panic!("the stubs disagree with the module: {e}"));
    let out = Command::new(env.join("bin").join("pytest"))
        .arg(repo.join("python").join("tests"))
        .arg("-q")
        .current_dir(&repo)
        .env("REARRANGE_BIN", env!("CARGO_BIN_EXE_rearrange"))
        .output()
        .expect("pytest runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "pytest failed:\n{text}");
    eprintln!("{}", text.lines().last().unwrap_or_default());
}

/// The `PATH` of this process without the folders that hold `cargo`: what a
/// user without Rust has.
fn path_without_cargo() -> String {
    std::env::var("PATH")
        .unwrap_or_default()
        .split(':')
        .filter(|dir| !Path::new(dir).join("cargo").exists())
        .collect::<Vec<_>>()
        .join(":")
}

#[test]
fn the_wheel_installs_and_solves_without_cargo() {
    let _turn = one_at_a_time();
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let Some(env) = venv_or_skip(&repo, "the wheel test is") else {
        return;
    };
    let wheels = repo.join("target").join("wheels");
    let _ = std::fs::remove_dir_all(&wheels);
    let maturin = |args: &[&str]| {
        run(Command::new(env.join("bin").join("maturin"))
            .args(args)
            .arg("--manifest-path")
            .arg(repo.join("python").join("Cargo.toml"))
            .arg("--out")
            .arg(&wheels)
            .env("CARGO_TARGET_DIR", repo.join("target").join("python-build")))
        .unwrap_or_else(|e| panic!("{e}"))
    };
    maturin(&["build", "--release"]);
    maturin(&["sdist"]);
    let files: Vec<String> = std::fs::read_dir(&wheels)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let wheel = files
        .iter()
        .find(|f| f.ends_with(".whl"))
        .unwrap_or_else(|| panic!("no wheel among {files:?}"));
    // One wheel for every CPython from 3.9 on, for the common Linux systems.
    assert!(
        wheel.contains("abi3") && wheel.contains("manylinux"),
        "{wheel}"
    );
    assert!(
        files.iter().any(|f| f.ends_with(".tar.gz")),
        "no sdist among {files:?}"
    );
    // A fresh environment, and no cargo anywhere on the PATH.
    let fresh = repo.join("target").join("wheel-venv");
    let _ = std::fs::remove_dir_all(&fresh);
    run(Command::new("python3").args(["-m", "venv"]).arg(&fresh)).unwrap_or_else(|e| panic!("{e}"));
    let python = fresh.join("bin").join("python");
    let path = format!("{}:{}", fresh.join("bin").display(), path_without_cargo());
    run(pip_install(&python)
        .arg(wheels.join(wheel))
        .env("PATH", &path))
    .unwrap_or_else(|e| panic!("{e}"));
    let script = "import shutil, rearrange\n\
                  assert shutil.which('cargo') is None, shutil.which('cargo')\n\
                  plan = rearrange.solve(rearrange.generate(8, 0.2, seed=1), time_limit=60)\n\
                  assert plan.status == 'solved', plan.status\n\
                  plan.check(rearrange.generate(8, 0.2, seed=1))\n\
                  print('solved with', len(plan.actions), 'actions')";
    run(Command::new(&python)
        .args(["-c", script])
        .current_dir(std::env::temp_dir())
        .env("PATH", &path))
    .unwrap_or_else(|e| panic!("{e}"));
}
