//! The `rearrange` command line: parse, validate, call the library, choose the exit code.

use anyhow::{Context as _, Result, anyhow};
use clap::{Parser, Subcommand};
use rearrange::bench::experiments::{self, BenchOptions};
use rearrange::generate::{GenerateSpec, KIND_DECISION_SECONDS, KIND_TRIES, Kind, generate_kind};
use rearrange::instance::{Instance, InstanceError};
use rearrange::output::write_atomic;
use rearrange::plan::{Plan, Status, check, check_shape};
use rearrange::planners::{self, Context, Limits, Progress};
use rearrange::regions::{RegionGraph, RegionSettings};
use rearrange::render::{RenderOptions, render};
use rearrange::viewer::viewer_html;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

#[global_allocator]
static ALLOC: rearrange::bench::memory::Counting = rearrange::bench::memory::Counting;

/// The time budget of `solve` when none is given, in seconds.
const DEFAULT_TIME_LIMIT: f64 = 60.0;

const SOLVE_HELP: &str = "\
Planners (--planner):
  lazy            (default) non-monotone; clears each object's way, buffer spots
                  from the free space; anytime: keeps the first plan, then fewer
                  actions, stops at the lower bound or when no better plan shows
  informed        non-monotone; the paper's informed search (Alg. 3), sampled buffers
  dfs-dp          monotone, complete: solved, or a proof not_monotone (Alg. 2)
  mrs, ip         monotone baselines (complete, slow); ip gives up past its budget
  fmrs            monotone baseline, fast, incomplete
  rrt-mrs, rrt-fmrs, rrt-dfs-dp, supernode-rrt
                  the paper's non-monotone baselines (random perturbations)
  optimal         fewest actions over its candidate spots (small instances)

Statuses (the plan's \"status\"):
  solved          a valid plan is attached (every plan is replayed by the checker)
  not_monotone    proved: no plan moves each object at most once
  infeasible      proved: no plan at all (the walls keep a start and its goal apart)
  exhausted       the planner's own search space ran out (no proof; see stats.reason)
  timeout         the time limit was reached

Exit status: 0 solved, 1 not solved, 2 bad input or usage.
The plan goes to stdout unless -o is given; messages go to stderr.";

#[derive(Parser)]
#[command(
    name = "rearrange",
    version,
    about = "Plan the rearrangement of uniform discs, one transfer at a time",
    after_help = "Formats of instance and plan files: docs/FORMAT.md in the repository."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// A number of seconds: finite and not negative.
fn seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("must be a number of seconds, got {s:?}"))?;
    if !v.is_finite() || v < 0.0 {
        return Err(format!(
            "must be a finite, non-negative number of seconds, got {s}"
        ));
    }
    Ok(v)
}

/// A count of at least one.
fn positive(s: &str) -> Result<u64, String> {
    match s.parse::<i128>() {
        Ok(v) if v >= 1 && v <= u64::MAX as i128 => Ok(v as u64),
        Ok(v) => Err(format!("must be a whole number of at least 1, got {v}")),
        Err(_) => Err(format!("must be a whole number of at least 1, got {s:?}")),
    }
}

/// A count (zero allowed).
fn count(s: &str) -> Result<usize, String> {
    match s.parse::<i128>() {
        Ok(v) if v >= 0 && v <= usize::MAX as i128 => Ok(v as usize),
        Ok(v) => Err(format!("must be a whole number of at least 0, got {v}")),
        Err(_) => Err(format!("must be a whole number, got {s:?}")),
    }
}

/// The paper's density, in (0, 0.9).
fn density(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("must be a number, got {s:?}"))?;
    if !(v.is_finite() && v > 0.0 && v < 0.9) {
        return Err(format!("must be a number above 0 and below 0.9, got {s}"));
    }
    Ok(v)
}

/// A finite length above zero.
fn length(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("must be a number, got {s:?}"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("must be a finite number above 0, got {s}"));
    }
    Ok(v)
}

#[derive(clap::Args)]
struct InstanceArg {
    /// Instance JSON file (or, with --goal, a TRLB start arrangement file).
    instance: PathBuf,
    /// TRLB goal arrangement file: INSTANCE is then the start arrangement file.
    #[arg(long)]
    goal: Option<PathBuf>,
}

impl InstanceArg {
    fn load(&self) -> Result<Instance> {
        let loaded = match &self.goal {
            Some(g) => Instance::load_trlb(&self.instance, g),
            None => Instance::load(&self.instance),
        };
        loaded.map_err(|e| {
            let hint = match &e {
                InstanceError::Json(m) if self.goal.is_none() && m.contains("Object_Radius") => {
                    "\n(this looks like a TRLB arrangement file: give its goal arrangement \
                     with --goal GOAL_FILE)"
                }
                _ => "",
            };
            anyhow!("{e}{hint}")
        })
    }
}

#[derive(clap::Args)]
struct BenchArgs {
    /// The reduced version: a few minutes.
    #[arg(long)]
    quick: bool,
    /// Per-run time limit in seconds (default: the paper's).
    #[arg(long, value_parser = seconds, allow_negative_numbers = true)]
    time_limit: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0, value_parser = count, allow_negative_numbers = true)]
    threads: usize,
    /// Folder for instances, CSV, tables and figures (default: a new folder here).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Comma-separated planners (default: the experiment's).
    #[arg(long, value_delimiter = ',')]
    planners: Option<Vec<String>>,
    /// Comma-separated object counts (default: the experiment's).
    #[arg(long, value_delimiter = ',', value_parser = count, allow_negative_numbers = true)]
    objects: Option<Vec<usize>>,
    /// Comma-separated densities (default: the experiment's).
    #[arg(long, value_delimiter = ',', value_parser = density, allow_negative_numbers = true)]
    densities: Option<Vec<f64>>,
    /// Instances per cell (default: the experiment's).
    #[arg(long, value_parser = count, allow_negative_numbers = true)]
    instances: Option<usize>,
    /// Search nodes per run (default: none); with a generous time limit, results
    /// that do not depend on the machine's speed.
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    max_nodes: Option<u64>,
    /// Run only shard K of N (e.g. 3/8), for job arrays; merge the CSVs with `bench merge`.
    #[arg(long)]
    shard: Option<String>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum KindArg {
    Any,
    Monotone,
    NonMonotone,
}

impl From<KindArg> for Kind {
    fn from(k: KindArg) -> Kind {
        match k {
            KindArg::Any => Kind::Any,
            KindArg::Monotone => Kind::Monotone,
            KindArg::NonMonotone => Kind::NonMonotone,
        }
    }
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Fig. 4: share of monotone, non-monotone and failed instances against density.
    Fig4(BenchArgs),
    /// Fig. 5: monotone planners, densities 0.1 and 0.2, n = 10, 20, 30.
    Fig5(BenchArgs),
    /// Fig. 6: non-monotone planners on 1- and 2-buffer instances, density 0.225.
    Fig6(BenchArgs),
    /// Beyond the paper: lazy and informed at density 0.3 with n = 30 and 50 (or as given).
    Sweep(BenchArgs),
    /// The public TRLB disc arrangements (arc-l/TRLB, folder
    /// disk_experiments/arrangements): lazy and dfs-dp per density and n.
    Trlb {
        #[command(flatten)]
        args: BenchArgs,
        /// The arrangements folder (holding D=0.2, D=0.3, ...): by default where
        /// `git clone https://github.com/arc-l/TRLB` run here puts it.
        #[arg(long, default_value = experiments::trlb::DEFAULT_DATASET)]
        dataset: PathBuf,
    },
    /// Merge the CSV files of sharded runs into one CSV, table and figure.
    Merge {
        /// The CSV files (e.g. fig5.shard*of8.csv).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Folder for the merged files (default: a new folder here).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum Command {
    /// The paper's experiments (and more), each writing instances, CSV rows, a
    /// Markdown table and an SVG figure.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Generate a seeded non-monotone instance, solve it, check the plan, write
    /// the instance, the plan, a picture and a step-by-step viewer.
    Demo {
        /// Folder for the files (default: a new folder under the current one).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Seed of the generated instance.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Generate a seeded instance in a square workspace.
    Generate {
        /// Number of objects.
        #[arg(long, value_parser = count, allow_negative_numbers = true)]
        objects: usize,
        /// The paper's density: n pi r^2 / area.
        #[arg(long, value_parser = density, allow_negative_numbers = true)]
        density: f64,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Side of the square (the radius then follows from the density); default: radius 1.
        #[arg(long, value_parser = length, allow_negative_numbers = true)]
        workspace_width: Option<f64>,
        /// The kind of instance: seeds S, S+1, ... are tried (up to 1000) until
        /// DFS_DP classifies one as asked.
        #[arg(long, value_enum, default_value_t = KindArg::Any)]
        kind: KindArg,
        /// Output file (default: stdout).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Plan a rearrangement.
    #[command(after_help = SOLVE_HELP)]
    Solve {
        #[command(flatten)]
        inst: InstanceArg,
        /// Planner name (see below).
        #[arg(long, default_value = planners::default_name())]
        planner: String,
        /// Time limit in seconds.
        #[arg(long, default_value_t = DEFAULT_TIME_LIMIT, value_parser = seconds,
              allow_negative_numbers = true)]
        time_limit: f64,
        /// Seed for planners that make random choices.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Stop with `exhausted` after this many search nodes.
        #[arg(long, value_parser = positive, allow_negative_numbers = true)]
        max_nodes: Option<u64>,
        /// Leave wall-clock figures out of the plan's stats, so that the same
        /// instance, planner and seed give byte-identical plan files.
        #[arg(long)]
        stable: bool,
        /// No progress display (shown on a terminal otherwise).
        #[arg(short, long)]
        quiet: bool,
        /// Output plan file (default: stdout).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Check a plan: exit 0 when valid, 1 when invalid (says which action, why).
    Check {
        #[command(flatten)]
        inst: InstanceArg,
        /// The plan file.
        plan: PathBuf,
    },
    /// Draw an instance (and optionally its regions and a plan) as SVG; with a
    /// plan also FILE.html, a step-by-step viewer. An invalid plan is drawn
    /// with its first bad action marked, and the exit status is 1.
    Render {
        #[command(flatten)]
        inst: InstanceArg,
        /// A plan to draw.
        #[arg(long)]
        plan: Option<PathBuf>,
        /// Colour the regions of the decomposition by interference set.
        #[arg(long)]
        regions: bool,
        /// Output SVG file.
        #[arg(short, long)]
        output: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            // Bad input, usage or I/O: exit status 2, and no partial output file.
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn bad(msg: impl std::fmt::Display) -> anyhow::Error {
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

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Generate {
            objects,
            density,
            seed,
            workspace_width,
            kind,
            output,
        } => {
            let spec = GenerateSpec {
                objects,
                density,
                seed,
                workspace_width,
            };
            let decide = |i: &Instance| {
                planners::monotone_decision(i, &Limits::with_time(Some(KIND_DECISION_SECONDS)))
            };
            let (inst, used) =
                generate_kind(&spec, kind.into(), KIND_TRIES, decide).map_err(bad)?;
            if used != seed {
                eprintln!(
                    "seed {used} gave the first {} instance",
                    Kind::from(kind).name()
                );
            }
            emit(&output, &inst.to_json())?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Solve {
            inst,
            planner,
            time_limit,
            seed,
            max_nodes,
            stable,
            quiet,
            output,
        } => {
            let instance = inst.load()?;
            let p = planners::by_name(&planner).ok_or_else(|| {
                bad(format!(
                    "unknown planner {planner:?}; known: {}",
                    planners::names().join(", ")
                ))
            })?;
            let mut limits = Limits::with_time(Some(time_limit));
            limits.max_nodes = max_nodes;
            let ctx = Context::new(&instance, seed);
            let display = (!quiet && std::io::stderr().is_terminal())
                .then(|| ProgressDisplay::start(p.name(), ctx.progress.clone()));
            let mut plan = planners::solve(p.as_ref(), &ctx, &limits);
            drop(display);
            let seconds = plan.stats.time_s.unwrap_or(0.0);
            if stable {
                plan.stats.time_s = None;
                plan.stats.first_plan_s = None;
                plan.stats.final_plan_s = None;
            }
            emit(&output, &plan.to_json())?;
            let why = plan
                .stats
                .reason
                .as_ref()
                .map(|r| format!(": {r}"))
                .unwrap_or_default();
            eprintln!(
                "{}: {} ({}, {}, {seconds:.3} s){why}",
                plan.planner,
                plan.status,
                plural(plan.actions.len(), "action"),
                plural(plan.buffers_used(), "buffer"),
            );
            Ok(status_code(plan.status == Status::Solved))
        }
        Command::Check { inst, plan } => {
            let instance = inst.load()?;
            let plan = read_plan(&plan)?;
            match check(&instance, &plan) {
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
        Command::Render {
            inst,
            plan,
            regions,
            output,
        } => {
            let instance = inst.load()?;
            let plan = plan.map(|p| read_plan(&p)).transpose()?;
            if let Some(p) = &plan {
                check_shape(&instance, p)
                    .map_err(|e| bad(format!("the plan does not fit the instance: {e}")))?;
            }
            let fault = plan.as_ref().and_then(|p| check(&instance, p).err());
            let graph = regions.then(|| RegionGraph::build(&instance, RegionSettings::default()));
            let svg = render(
                &instance,
                &RenderOptions {
                    regions: graph.as_ref(),
                    plan: plan.as_ref(),
                    bad_action: fault.as_ref().and_then(|f| f.action),
                },
            );
            let html = plan
                .as_ref()
                .map(|p| (output.with_extension("html"), viewer_html(&instance, p)));
            write_file(&output, &svg)?;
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
        Command::Demo { out, seed } => demo(out, seed),
        Command::Bench(b) => bench(b),
    }
}

fn demo(out: Option<PathBuf>, seed: u64) -> Result<ExitCode> {
    let dir = out.unwrap_or_else(|| new_dir("rearrange-demo"));
    let report = rearrange::demo::demo(&dir, seed).map_err(bad)?;
    let (instance, plan) = (&report.instance, &report.plan);
    let moving = (0..instance.n())
        .filter(|&i| instance.starts[i] != instance.goals[i])
        .count();
    println!(
        "instance: {} objects, density {:.3}, seed {}: not monotone (DFS_DP proof)",
        instance.n(),
        instance.density(),
        report.seed
    );
    println!(
        "plan:     {} by {} in {:.3} s: {} for {} objects, {} (lower bound {}); checker: {}",
        plan.status,
        plan.planner,
        plan.stats.time_s.unwrap_or(0.0),
        plural(plan.actions.len(), "action"),
        moving,
        plural(plan.buffers_used(), "buffer"),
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
    if let Some(p) = a
        .planners
        .iter()
        .flatten()
        .find(|p| planners::by_name(p).is_none())
    {
        return Err(bad(format!(
            "unknown planner {p:?}; known: {}",
            planners::names().join(", ")
        )));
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

fn bench(cmd: BenchCommand) -> Result<ExitCode> {
    let t0 = Instant::now();
    let report = match cmd {
        BenchCommand::Fig4(a) => {
            let o = bench_options("fig4", a)?;
            create(&o.out)?;
            experiments::fig4(&o)
        }
        BenchCommand::Fig5(a) => {
            let o = bench_options("fig5", a)?;
            create(&o.out)?;
            experiments::fig5(&o)
        }
        BenchCommand::Fig6(a) => {
            let o = bench_options("fig6", a)?;
            create(&o.out)?;
            experiments::fig6(&o)
        }
        BenchCommand::Sweep(a) => {
            let o = bench_options("sweep", a)?;
            create(&o.out)?;
            experiments::sweep(&o)
        }
        BenchCommand::Trlb { args, dataset } => {
            let o = bench_options("trlb", args)?;
            experiments::trlb::check_dataset(&dataset).map_err(bad)?;
            create(&o.out)?;
            experiments::trlb(&o, &dataset)
        }
        BenchCommand::Merge { files, out } => {
            let rows = experiments::merge::read_rows(&files).map_err(bad)?;
            let out = out.unwrap_or_else(|| new_dir("bench-merged"));
            create(&out)?;
            let opts = BenchOptions {
                out,
                ..Default::default()
            };
            experiments::merge::merge_rows(&opts, rows)
        }
    }
    .map_err(bad)?;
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
