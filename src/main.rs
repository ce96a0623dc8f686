//! The handsight command-line program.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod dataset;
mod dataset_command;
mod eval_command;
mod forces;
mod recording;
mod replay_command;
mod sim_command;
mod sim_node_command;
mod train_command;
mod tree_command;
// `handsight run` and `handsight campaign`.
mod campaign;
mod interrupt;
mod mission_file;
mod mission_target;
mod random_scene;
mod run_command;
mod status_line;
mod summary_svg;
mod truth_source;

/// handsight: robot task-level control with behaviour trees.
#[derive(Parser)]
#[command(name = "handsight", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a tactile retrieval mission (MISSION.toml) on the simulator or
    /// a ROS 2 robot; writes report.json, recording.mcap and summary.svg.
    Run(run_command::RunArgs),
    /// Run many missions on seeded random scenes (or merge shards).
    Campaign(campaign::CampaignArgs),
    /// Behaviour trees: run, check or show a BehaviorTree.CPP v4 XML file.
    #[command(subcommand)]
    Tree(tree_command::TreeCommand),
    /// Solve one grasp force allocation (SOCP) given as JSON.
    Forces(forces::ForcesArgs),
    /// Summarise an MCAP recording: topics, counts, duration, mission outcome.
    Replay(replay_command::ReplayArgs),
    /// The simulated robot: draw a scene.
    #[command(subcommand)]
    Sim(sim_command::SimCommand),
    /// The simulator as a ROS 2 robot node (wall-clock, sensors at 100 Hz).
    SimNode(sim_node_command::SimNodeArgs),
    /// Classifier training data: simulate and record pushes and squeezes.
    #[command(subcommand)]
    Dataset(dataset_command::DatasetCommand),
    /// Train the learned classifier on a generated data set.
    #[command(subcommand)]
    Train(train_command::TrainCommand),
    /// Evaluate a trained classifier on a data set.
    #[command(subcommand)]
    Eval(eval_command::EvalCommand),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run_command::run(args),
        Command::Campaign(args) => campaign::run(args),
        Command::Tree(command) => tree_command::run(command),
        Command::Forces(args) => forces::run(args),
        Command::Replay(args) => replay_command::run(args),
        Command::Sim(command) => sim_command::run(command),
        Command::SimNode(args) => sim_node_command::run(args),
        Command::Dataset(command) => dataset_command::run(command),
        Command::Train(command) => train_command::run(command),
        Command::Eval(command) => eval_command::run(command),
    }
}
