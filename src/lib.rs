//! `rearrange` plans how a robot arm rearranges labelled, uniform discs on a
//! plane: one object at a time, no object touching another while it moves, with
//! as few transfers as possible.
//!
//! It implements Wang, Gao, Nakhimovich, Yu and Bekris, *Uniform Object
//! Rearrangement: From Complete Monotone Primitives to Efficient Non-Monotone
//! Informed Search* (ICRA 2021), "the paper" throughout, with exact paths that
//! an independent checker replays.
//!
//! # Example: load, solve, check
//!
//! ```
//! use rearrange::instance::Instance;
//! use rearrange::plan::{check, Status};
//! use rearrange::planners::{self, Context, Limits};
//!
//! // Two discs of radius 1 swap places in a 10 x 6 room.
//! let inst = Instance::from_json(r#"{
//!     "radius": 1,
//!     "workspace": {"width": 10, "height": 6},
//!     "starts": [[2, 3], [8, 3]],
//!     "goals":  [[8, 3], [2, 3]]
//! }"#).unwrap();
//! // The default planner, `lazy` (see below).
//! let planner = planners::by_name(planners::default_name()).unwrap();
//! let ctx = Context::new(&inst, 0);
//! let plan = planners::solve(planner.as_ref(), &ctx, &Limits::with_time(Some(10.0)));
//! assert_eq!(plan.status, Status::Solved);
//! // Each goal is the other's start: one disc must step aside first.
//! assert_eq!(plan.actions.len(), 3);
//! check(&inst, &plan).unwrap();
//! ```
//!
//! # Where the paper lives
//!
//! - [`regions`]: the region decomposition (Alg. 1) and the region graph
//!   (Sec. IV), walks with forbidden positions, and exact polylines;
//! - [`planners`]: the planner registry, with the default planner
//!   [`planners::nonmonotone::lazy`] (beyond the paper: cluttered tables, buffer
//!   spots chosen from the free space as moves need them, then fewer actions)
//!   and every planner of the paper:
//!   - [`planners::monotone::dfs_dp`]: DFS_DP, the complete monotone solver
//!     (Sec. V, Alg. 2), with its path dictionary;
//!   - [`planners::monotone::mrs`], [`planners::monotone::fmrs`],
//!     [`planners::monotone::ip`]: the monotone baselines mRS, fmRS and the IP
//!     solver (Sec. VII-A);
//!   - [`planners::nonmonotone::informed`]: the informed non-monotone search
//!     (Sec. VI, Alg. 3) over EDFS_DP, the one-buffer extension of DFS_DP (Sec. V);
//!   - [`planners::nonmonotone::rrt`], [`planners::nonmonotone::supernode_rrt`]:
//!     RRT(mRS), RRT(fmRS), RRT(DFS_DP) and Super-Node-RRT(EDFS_DP) (Sec. VII-B);
//!   - [`planners::nonmonotone::optimal`]: the exhaustive optimal search (Sec. VII-B);
//! - [`plan`]: plans and the independent plan checker;
//! - [`instance`], [`generate`]: instances, their files and seeded generation
//!   (Sec. VII's density);
//! - [`render`]: SVG pictures of instances, regions and plans; [`viewer`]: an
//!   HTML page that plays a plan step by step;
//! - [`mod@bench`]: the experiments of Sec. VII (Fig. 4, 5, 6), rows, CSV and
//!   figures; [`demo`]: the main job on a built-in instance.
#![warn(missing_docs)]

// The unit tests share helpers with the integration tests, which name the crate.
#[cfg(test)]
extern crate self as rearrange;

pub mod bench;
pub(crate) mod bitset;
pub mod demo;
pub mod generate;
pub mod geometry;
pub mod instance;
pub mod output;
pub mod plan;
pub mod planners;
pub mod regions;
pub mod render;
pub(crate) mod search;
pub mod viewer;
