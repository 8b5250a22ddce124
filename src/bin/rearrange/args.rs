//! The command line's definition: commands, flags, their checks and help.

use clap::{Parser, Subcommand};
use rearrange::bench::experiments;
use rearrange::generate::Kind;
use rearrange::geometry::shape::Shape;
use rearrange::instance::{Instance, InstanceError};
use rearrange::planners::{self, options, options::OptionError};
use std::path::PathBuf;

/// The time budget of `solve` when none is given, in seconds.
pub const DEFAULT_TIME_LIMIT: f64 = 60.0;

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
    about = "Plan the rearrangement of objects on a plane (discs, ellipses, rectangles, polygons), one transfer at a time",
    after_help = "Formats of instance and plan files: docs/FORMAT.md in the repository."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// A number of seconds: finite and not negative.
fn seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("must be a number of seconds, got {s:?}"))?;
    options::time_limit(v).map_err(|e| e.to_string())
}

/// A node budget of at least one.
fn nodes(s: &str) -> Result<u64, String> {
    whole(s, options::node_budget, OptionError::NodeBudget)
}

/// A number of worker threads (0: all cores).
fn threads(s: &str) -> Result<usize, String> {
    whole(s, options::threads, OptionError::Threads)
}

/// A number of objects to generate.
fn objects(s: &str) -> Result<usize, String> {
    whole(s, options::objects, OptionError::Objects)
}

/// A number of instances per benchmark cell.
fn instances(s: &str) -> Result<usize, String> {
    whole(s, options::instances, OptionError::Instances)
}

/// A whole number, checked by `check`; text that is no whole number gets the
/// error `not_whole` makes of it.
fn whole<T>(
    s: &str,
    check: impl Fn(i128) -> Result<T, OptionError>,
    not_whole: impl Fn(String) -> OptionError,
) -> Result<T, String> {
    s.trim()
        .parse::<i128>()
        .map_err(|_| not_whole(format!("{s:?}")))
        .and_then(check)
        .map_err(|e| e.to_string())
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

/// A share of a mix: a finite number at least zero.
fn shape(s: &str) -> Result<Shape, String> {
    options::shape(s).map_err(|e| e.to_string())
}

fn share(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("must be a number, got {s:?}"))?;
    if !(v.is_finite() && v >= 0.0) {
        return Err(format!("must be a finite number at least 0, got {s}"));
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
pub struct InstanceArg {
    /// Instance JSON file (or, with --goal, a TRLB start arrangement file).
    pub instance: PathBuf,
    /// TRLB goal arrangement file: INSTANCE is then the start arrangement file.
    #[arg(long)]
    pub goal: Option<PathBuf>,
}

impl InstanceArg {
    /// Loads the instance (a TRLB pair with `--goal`).
    pub fn load(&self) -> anyhow::Result<Instance> {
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
            anyhow::anyhow!("{e}{hint}")
        })
    }
}

#[derive(clap::Args)]
pub struct BenchArgs {
    /// The reduced version: a few minutes.
    #[arg(long)]
    pub quick: bool,
    /// Per-run time limit in seconds (default: the paper's).
    #[arg(long, value_parser = seconds, allow_negative_numbers = true)]
    pub time_limit: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0, value_parser = threads, allow_negative_numbers = true)]
    pub threads: usize,
    /// Folder for instances, CSV, tables and figures (default: a new folder here).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Comma-separated planners (default: the experiment's).
    #[arg(long, value_delimiter = ',')]
    pub planners: Option<Vec<String>>,
    /// Comma-separated object counts (default: the experiment's).
    #[arg(long, value_delimiter = ',', value_parser = objects, allow_negative_numbers = true)]
    pub objects: Option<Vec<usize>>,
    /// Comma-separated densities (default: the experiment's).
    #[arg(long, value_delimiter = ',', value_parser = density, allow_negative_numbers = true)]
    pub densities: Option<Vec<f64>>,
    /// Instances per cell (default: the experiment's).
    #[arg(long, value_parser = instances, allow_negative_numbers = true)]
    pub instances: Option<usize>,
    /// Search nodes per run (default: none); with a generous time limit, results
    /// that do not depend on the machine's speed.
    #[arg(long, value_parser = nodes, allow_negative_numbers = true)]
    pub max_nodes: Option<u64>,
    /// Run only shard K of N (e.g. 3/8), for job arrays; merge the CSVs with `bench merge`.
    #[arg(long)]
    pub shard: Option<String>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum KindArg {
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
pub enum BenchCommand {
    /// Fig. 4: share of monotone, non-monotone and failed instances against density.
    Fig4(BenchArgs),
    /// Fig. 5: monotone planners, densities 0.1 and 0.2, n = 10, 20, 30.
    Fig5(BenchArgs),
    /// Fig. 6: non-monotone planners on 1- and 2-buffer instances, density 0.225.
    Fig6(BenchArgs),
    /// Beyond the paper: lazy and informed at density 0.3 with n = 30 and 50 (or as given).
    Sweep(BenchArgs),
    /// Beyond the paper: lazy's first plan, whole run and peak memory against n
    /// (10 to 1,000 objects, density 0.3), log scales and fitted exponents.
    Scale(BenchArgs),
    /// Beyond the paper: discs of two sizes (1 : 1.5 and 1 : 2, half each) beside the
    /// same tables with discs of one size, densities 0.2 and 0.3, n = 10 to 50.
    Sizes(BenchArgs),
    /// The public TRLB disc arrangements (arc-l/TRLB, folder
    /// disk_experiments/arrangements): lazy and dfs-dp per density and n.
    Trlb {
        #[command(flatten)]
        args: BenchArgs,
        /// The arrangements folder (holding D=0.2, D=0.3, ...): by default where
        /// `git clone https://github.com/arc-l/TRLB` run here puts it.
        #[arg(long, default_value = experiments::DEFAULT_DATASET)]
        dataset: PathBuf,
    },
    /// Beyond the paper: the public HeteTORO tables of rectangles, ellipses,
    /// polyominoes and household outlines (Gao et al. 2023), planned in the
    /// plane (objects slide, and turn in place where there is room): lazy per
    /// family, density and n.
    Hetetoro {
        #[command(flatten)]
        args: BenchArgs,
        /// The folder holding the families (various_sticks, YCB0, ...) and
        /// their shapes folder.
        #[arg(long)]
        dataset: PathBuf,
    },
    /// Beyond the paper: how long solves take past their time limit, on every
    /// kind of table (thousands of discs, two sizes, proofs, and the TRLB
    /// tables of density 0.3 and 0.5 when the dataset is given); run it with
    /// --threads 1.
    Limits {
        #[command(flatten)]
        args: BenchArgs,
        /// The TRLB arrangements folder (holding D=0.3, D=0.5, ...), if any.
        #[arg(long)]
        dataset: Option<PathBuf>,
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
pub enum Command {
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
        #[arg(long, value_parser = objects, allow_negative_numbers = true)]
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
        /// Discs of several sizes: their radii, e.g. `1,1.5` (scaled together
        /// to meet the density when a workspace width is given). Default: one size.
        #[arg(long, value_delimiter = ',', value_parser = length, allow_negative_numbers = true)]
        sizes: Vec<f64>,
        /// Objects of any shape: `disc:R`, `ellipse:AxB` (semi-axes),
        /// `rect:WxH` or `polygon:X:Y/X:Y/...`, e.g.
        /// `rect:2x1,disc:1,ellipse:1.5x0.8` (taken as given, or scaled
        /// together to meet the density when a workspace width is given);
        /// each start and goal angle is drawn at random. Default: discs.
        #[arg(long, value_delimiter = ',', value_parser = shape, allow_negative_numbers = true,
              conflicts_with = "sizes")]
        shapes: Vec<Shape>,
        /// The share of the objects of each of `--sizes` or `--shapes`, e.g.
        /// `0.5,0.5` (default: equal shares); objects 0, 1, ... take them in
        /// order.
        #[arg(long, value_delimiter = ',', value_parser = share, allow_negative_numbers = true)]
        mix: Vec<f64>,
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
        /// Time limit in seconds (one too large for the clock means none).
        #[arg(long, default_value_t = DEFAULT_TIME_LIMIT, value_parser = seconds,
              allow_negative_numbers = true)]
        time_limit: f64,
        /// Seed for planners that make random choices.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Stop with `exhausted` after this many search nodes.
        #[arg(long, value_parser = nodes, allow_negative_numbers = true)]
        max_nodes: Option<u64>,
        /// Leave wall-clock figures out of the plan's stats, so that the same
        /// instance, planner and seed give byte-identical plan files (as long
        /// as the time limit is not what stopped the search).
        #[arg(long)]
        stable: bool,
        /// Keep improving the plan until the time limit (lazy): by default the
        /// solve returns once further search has stopped paying. The plan may
        /// then depend on the machine's speed.
        #[arg(long)]
        keep_improving: bool,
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
