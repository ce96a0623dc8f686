//! The handsight command-line program.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// handsight: robot task-level control with behaviour trees.
#[derive(Parser)]
#[command(name = "handsight", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {}
}
