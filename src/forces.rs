//! `handsight forces PROBLEM.json`: solve one grasp force allocation and
//! print the outcome as one JSON object.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use handsight_control::{AllocationOutcome, ControlConfig, ForceAllocator, GraspProblem};

/// Arguments of `handsight forces`.
#[derive(Args)]
pub struct ForcesArgs {
    /// The problem as JSON (schema in the README, examples in configs/forces/).
    problem: PathBuf,
    /// Control parameters; the solver settings come from its
    /// `[force_allocation]` section.
    #[arg(long, default_value = "configs/control.toml")]
    config: PathBuf,
}

/// Solves the problem and prints the allocation. Exit status 0 when
/// solved, 2 when infeasible or in numerical trouble (both still printed),
/// 1 when the input is bad.
pub fn run(args: ForcesArgs) -> ExitCode {
    match solve(&args) {
        Ok((json, solved)) => {
            println!("{json}");
            if solved {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(2)
            }
        }
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn solve(args: &ForcesArgs) -> anyhow::Result<(String, bool)> {
    let config = if args.config.exists() {
        let text = std::fs::read_to_string(&args.config)
            .with_context(|| format!("reading {}", args.config.display()))?;
        ControlConfig::from_toml(&text).with_context(|| format!("in {}", args.config.display()))?
    } else {
        ControlConfig::default()
    };
    let text = std::fs::read_to_string(&args.problem)
        .with_context(|| format!("reading {}", args.problem.display()))?;
    let problem: GraspProblem =
        serde_json::from_str(&text).with_context(|| format!("in {}", args.problem.display()))?;
    let allocation = ForceAllocator::solve_once(&problem, &config.force_allocation)
        .with_context(|| format!("in {}", args.problem.display()))?;
    let solved = matches!(allocation.outcome, AllocationOutcome::Solved(_));
    Ok((serde_json::to_string(&allocation)?, solved))
}
