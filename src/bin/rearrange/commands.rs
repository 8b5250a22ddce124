//! What each command does: the library called with the parsed arguments, the
//! files written, the messages and the exit code.

use crate::args::{BenchArgs, BenchCommand, Cli, Command};
use anyhow::{Context as _, Result, anyhow};
use rearrange::bench::BenchError;
use rearrange::bench::experiments::{self, BenchOptions, Report};
use rearrange::generate::{GenerateSpec, Kind, generate_kind};
use rearrange::instance::Instance;
use rearrange::output::write_atomic;
use rearrange::plan::{Plan, Status, check, check_shape};
use rearrange::planners::{self, Context, Limits, Planner, Progress, options};
use rearrange::regions::{RegionGraph, RegionSettings};
use rearrange::render::{RenderOptions, render};
use rearrange::viewer::viewer_html;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pub fn bad(msg: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("{msg}")
}

/// Writes a file atomically: nothing is left behind if writing fails.
fn write_file(path: &Path, text: &str) -> Result<()> {
    write_atomic(path, text).with_context(|| format!("cannot write {}", path.display()))
}

fn emit(out: &Option<PathBuf>, text: &str) -> Result<()> {
    match out {
        Some(p) => write_file(p, text),
        None => {
            println!("{text}");
            Ok(())
        }
    }
}

fn status_code(ok: bool) -> ExitCode {
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// "1 buffer", "2 buffers".
fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("{n} {word}")
    } else {
        format!("{n} {word}s")
    }
}

fn read_plan(path: &Path) -> Result<Plan> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| bad(format!("cannot read {}: {e}", path.display())))?;
    Plan::from_json(&text).map_err(|e| bad(format!("{}: {e}", path.display())))
}

/// A progress line on stderr while a planner runs: elapsed time, search nodes
/// and the best plan so far. Stops (and clears the line) when dropped.
struct ProgressDisplay {
    done: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl ProgressDisplay {
    fn start(planner: &str, progress: Arc<Progress>) -> Self {
        let done = Arc::new(AtomicBool::new(false));
        let stop = done.clone();
        let planner = planner.to_string();
        let thread = std::thread::spawn(move || {
            let bar = indicatif::ProgressBar::new_spinner();
            bar.set_style(
                indicatif::ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}")
                    .expect("template"),
            );
            while !stop.load(Ordering::Relaxed) {
                let best = progress
                    .best_actions()
                    .map_or("no plan yet".to_string(), |b| {
                        format!("best plan so far {}", plural(b as usize, "action"))
                    });
                bar.set_message(format!("{planner}: {} nodes, {best}", progress.nodes()));
                bar.tick();
                std::thread::sleep(Duration::from_millis(100));
            }
            bar.finish_and_clear();
        });
        ProgressDisplay {
            done,
            thread: Some(thread),
        }
    }
}

impl Drop for ProgressDisplay {
    fn drop(&mut self) {
        self.done.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Runs one command; its exit status (errors are bad input: status 2).
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Generate {
            objects,
            density,
            seed,
            workspace_width,
            sizes,
            shapes,
            mix,
            kind,
            output,
        } => {
            if !mix.is_empty() && sizes.is_empty() && shapes.is_empty() {
                eprintln!("error: --mix gives the shares of --sizes or --shapes: give one of them");
                return Ok(ExitCode::from(2));
            }
            let (sizes, shapes) = match options::object_mix(&sizes, &shapes, &mix) {
                Ok(mixes) => mixes,
                Err(e) => {
                    eprintln!("error: --mix {e}");
                    return Ok(ExitCode::from(2));
                }
            };
            let spec = GenerateSpec {
                objects,
                density,
                seed,
                workspace_width,
                sizes,
                shapes,
            };
            generate(&spec, kind.into(), &output)
        }
        Command::Solve {
            inst,
            planner,
            time_limit,
            seed,
            max_nodes,
            stable,
            keep_improving,
            quiet,
            output,
        } => {
            let instance = inst.load()?;
            let planner = planners::by_name(&planner).map_err(bad)?;
            let limits = Limits::new(Some(time_limit), max_nodes, keep_improving);
            solve(
                &instance,
                planner.as_ref(),
                &limits,
                seed,
                stable,
                quiet,
                &output,
            )
        }
        Command::Check { inst, plan } => check_plan(&inst.load()?, &read_plan(&plan)?),
        Command::Render {
            inst,
            plan,
            regions,
            output,
        } => {
            let instance = inst.load()?;
            let plan = plan.map(|p| read_plan(&p)).transpose()?;
            render_files(&instance, plan.as_ref(), regions, &output)
        }
        Command::Demo { out, seed } => demo(out, seed),
        Command::Bench(b) => bench(b),
    }
}

fn generate(spec: &GenerateSpec, kind: Kind, output: &Option<PathBuf>) -> Result<ExitCode> {
    let (inst, used) = generate_kind(spec, kind).map_err(bad)?;
    if used != spec.seed {
        eprintln!("seed {used} gave the first {} instance", kind.name());
    }
    emit(output, &inst.to_json())?;
    Ok(ExitCode::SUCCESS)
}

fn solve(
    instance: &Instance,
    planner: &dyn Planner,
    limits: &Limits,
    seed: u64,
    stable: bool,
    quiet: bool,
    output: &Option<PathBuf>,
) -> Result<ExitCode> {
    let ctx = Context::new(instance, seed);
    let display = (!quiet && std::io::stderr().is_terminal())
        .then(|| ProgressDisplay::start(planner.name(), ctx.progress.clone()));
    let mut plan = planners::solve(planner, &ctx, limits);
    drop(display);
    let seconds = plan.stats.time_s.unwrap_or(0.0);
    if stable {
        plan.stats.time_s = None;
        plan.stats.first_plan_s = None;
        plan.stats.final_plan_s = None;
    }
    emit(output, &plan.to_json())?;
    let why = plan
        .stats
        .reason
        .as_ref()
        .map(|r| format!(": {r}"))
        .unwrap_or_default();
    eprintln!(
        "{}: {} ({}, {} to a buffer, {seconds:.3} s){why}",
        plan.planner,
        plan.status,
        plural(plan.actions.len(), "action"),
        plan.buffers_used(),
    );
    Ok(status_code(plan.status == Status::Solved))
}

fn check_plan(instance: &Instance, plan: &Plan) -> Result<ExitCode> {
    match check(instance, plan) {
        Ok(()) => {
            eprintln!(
                "valid: {} plan with {}",
                plan.status,
                plural(plan.actions.len(), "action")
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            eprintln!("invalid: {e}");
            Ok(ExitCode::from(1))
        }
    }
}

fn render_files(
    instance: &Instance,
    plan: Option<&Plan>,
    regions: bool,
    output: &Path,
) -> Result<ExitCode> {
    if let Some(p) = plan {
        check_shape(instance, p)
            .map_err(|e| bad(format!("the plan does not fit the instance: {e}")))?;
    }
    let fault = plan.and_then(|p| check(instance, p).err());
    let graph = regions.then(|| RegionGraph::build(instance, RegionSettings::default()));
    let svg = render(
        instance,
        &RenderOptions {
            regions: graph.as_ref(),
            plan,
            bad_action: fault.as_ref().and_then(|f| f.action),
        },
    );
    let html = plan.map(|p| (output.with_extension("html"), viewer_html(instance, p)));
    write_file(output, &svg)?;
    eprintln!("wrote {}", output.display());
    if let Some((path, page)) = html {
        write_file(&path, &page)?;
        eprintln!("wrote {} (step-by-step viewer)", path.display());
    }
    match fault {
        Some(e) => {
            eprintln!("warning: the plan is invalid ({e}); the bad action is marked");
            Ok(ExitCode::from(1))
        }
        None => Ok(ExitCode::SUCCESS),
    }
}

fn demo(out: Option<PathBuf>, seed: u64) -> Result<ExitCode> {
    let dir = out.unwrap_or_else(|| new_dir("rearrange-demo"));
    let report = rearrange::demo::demo(&dir, seed).map_err(bad)?;
    let (instance, plan) = (&report.instance, &report.plan);
    let moving = (0..instance.n()).filter(|&i| !instance.stays(i)).count();
    println!(
        "instance: {} objects, density {:.3}, seed {}: not monotone (DFS_DP proof)",
        instance.n(),
        instance.density(),
        report.seed
    );
    println!(
        "plan:     {} by {} in {:.3} s: {} for {} objects, {} to a buffer (lower bound {}); checker: {}",
        plan.status,
        plan.planner,
        plan.stats.time_s.unwrap_or(0.0),
        plural(plan.actions.len(), "action"),
        moving,
        plan.buffers_used(),
        plan.stats
            .lower_bound
            .map_or("-".to_string(), |b| b.to_string()),
        match &report.valid {
            Ok(()) => "valid".to_string(),
            Err(e) => format!("INVALID ({e})"),
        }
    );
    println!("files:    {}", dir.display());
    for (what, p) in &report.files {
        println!("          {what}: {}", p.display());
    }
    Ok(status_code(
        plan.status == Status::Solved && report.valid.is_ok(),
    ))
}

fn new_dir(prefix: &str) -> PathBuf {
    let mut k = 1;
    loop {
        let d = PathBuf::from(format!("{prefix}-{k}"));
        if !d.exists() {
            return d;
        }
        k += 1;
    }
}

fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let err = || bad(format!("--shard must be K/N with 1 <= K <= N, got {s:?}"));
    let (k, n) = s.split_once('/').ok_or_else(err)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| err())?,
        n.trim().parse().map_err(|_| err())?,
    );
    if k == 0 || k > n {
        return Err(err());
    }
    Ok((k, n))
}

/// The options of a bench run, every setting checked before anything is
/// written; the output folder is created last.
fn bench_options(name: &str, a: BenchArgs) -> Result<BenchOptions> {
    for p in a.planners.iter().flatten() {
        planners::by_name(p).map_err(bad)?;
    }
    if a.time_limit == Some(0.0) {
        return Err(bad("--time-limit must be above 0 for a benchmark"));
    }
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let out = a.out.unwrap_or_else(|| new_dir(&format!("bench-{name}")));
    Ok(BenchOptions {
        quick: a.quick,
        time_limit: a.time_limit,
        threads: a.threads,
        out,
        planners: a.planners,
        objects: a.objects,
        densities: a.densities,
        instances: a.instances,
        shard,
        max_nodes: a.max_nodes,
        progress: std::io::stderr().is_terminal(),
    })
}

fn create(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))
}

/// One experiment to run with its options.
type Experiment = Box<dyn FnOnce(&BenchOptions) -> Result<Report, BenchError>>;

fn bench(cmd: BenchCommand) -> Result<ExitCode> {
    let t0 = Instant::now();
    // Every setting is checked before the output folder is made; a folder made
    // here is removed again when the experiment fails.
    let (opts, experiment): (BenchOptions, Experiment) = match cmd {
        BenchCommand::Fig4(a) => (bench_options("fig4", a)?, Box::new(experiments::fig4)),
        BenchCommand::Fig5(a) => (bench_options("fig5", a)?, Box::new(experiments::fig5)),
        BenchCommand::Fig6(a) => (bench_options("fig6", a)?, Box::new(experiments::fig6)),
        BenchCommand::Sweep(a) => (bench_options("sweep", a)?, Box::new(experiments::sweep)),
        BenchCommand::Scale(a) => (bench_options("scale", a)?, Box::new(experiments::scale)),
        BenchCommand::Sizes(a) => (bench_options("sizes", a)?, Box::new(experiments::sizes)),
        BenchCommand::Trlb { args, dataset } => {
            let opts = bench_options("trlb", args)?;
            experiments::check_dataset(&dataset).map_err(bad)?;
            (opts, Box::new(move |o| experiments::trlb(o, &dataset)))
        }
        BenchCommand::Hetetoro { args, dataset } => {
            let opts = bench_options("hetetoro", args)?;
            (opts, Box::new(move |o| experiments::hetetoro(o, &dataset)))
        }
        BenchCommand::Limits { args, dataset } => (
            bench_options("limits", args)?,
            Box::new(move |o: &BenchOptions| experiments::limits(o, dataset.as_deref())),
        ),
        BenchCommand::Merge { files, out } => {
            let rows = experiments::read_rows(&files).map_err(bad)?;
            let opts = BenchOptions {
                out: out.unwrap_or_else(|| new_dir("bench-merged")),
                ..Default::default()
            };
            (opts, Box::new(move |o| experiments::merge_rows(o, rows)))
        }
    };
    let made = !opts.out.exists();
    create(&opts.out)?;
    let report = experiment(&opts).map_err(|e| {
        if made {
            let _ = std::fs::remove_dir_all(&opts.out);
        }
        bad(e)
    })?;
    println!("{}", report.table);
    eprintln!(
        "{} in {:.1} s",
        plural(report.rows.len(), "run"),
        t0.elapsed().as_secs_f64()
    );
    for f in &report.files {
        eprintln!("wrote {}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
