//! `handsight tree run | check | show`: behaviour trees of built-in nodes
//! from the command line.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use handsight_behaviors::tree::{
    Blackboard, Clock, ConsolePrinter, NodeStatus, Registry, RenderOptions, SimClock, Tree,
    TreeDocument, Value, WallClock,
};

/// What `handsight tree` can do.
#[derive(Subcommand)]
pub enum TreeCommand {
    /// Tick a tree until it finishes; print its transitions and final status.
    Run(RunArgs),
    /// Report every problem in a tree file at once.
    Check {
        /// The BehaviorTree.CPP v4 XML file.
        file: PathBuf,
    },
    /// Print a tree's structure and ports.
    Show {
        /// The BehaviorTree.CPP v4 XML file.
        file: PathBuf,
        /// The `<BehaviorTree ID>` to show (default: main_tree_to_execute).
        #[arg(long)]
        tree: Option<String>,
    },
    /// Print the TreeNodesModel of every registered node type (for Groot2).
    Models,
}

/// Arguments of `handsight tree run`.
#[derive(Args)]
pub struct RunArgs {
    /// The BehaviorTree.CPP v4 XML file.
    file: PathBuf,
    /// The `<BehaviorTree ID>` to run (default: main_tree_to_execute, or the only tree).
    #[arg(long)]
    tree: Option<String>,
    /// Tick period in milliseconds.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=60_000))]
    period_ms: u64,
    /// Stop after this many ticks (the tree is halted; exit code 3).
    #[arg(long)]
    max_ticks: Option<u64>,
    /// Set a root blackboard entry before the first tick: key=value. Integers,
    /// reals and true/false are stored typed, anything else as a string.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print exactly one JSON object on stdout and no transitions.
    #[arg(long)]
    json: bool,
    /// With --json, print the transitions on stderr.
    #[arg(long)]
    trace: bool,
    /// Tick against the wall clock instead of the simulated clock.
    #[arg(long)]
    wall_clock: bool,
}

/// The built-in nodes and handsight's task nodes: every tree under
/// `configs/` checks and shows, and `models` lists them all for Groot2. The
/// task nodes only tick inside a mission (`handsight run`); ticked by `tree
/// run` they return an error naming the node.
fn registry() -> Registry {
    let mut registry = Registry::with_builtins();
    handsight_behaviors::tasks::register_task_nodes(&mut registry);
    registry
}

/// Runs a `tree` subcommand; errors go to stderr with exit code 2.
pub fn run(command: TreeCommand) -> ExitCode {
    let result = match command {
        TreeCommand::Run(args) => run_tree(&args),
        TreeCommand::Check { file } => check(&file),
        TreeCommand::Show { file, tree } => show(&file, tree.as_deref()),
        TreeCommand::Models => {
            print!("{}", registry().tree_nodes_model_xml());
            Ok(ExitCode::SUCCESS)
        }
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::from(2)
    })
}

fn run_tree(args: &RunArgs) -> anyhow::Result<ExitCode> {
    let registry = registry();
    let doc = TreeDocument::from_file(&args.file);
    let blackboard = Blackboard::new_root();
    for assignment in &args.set {
        let (key, value) = parse_assignment(assignment)?;
        blackboard
            .set(key, value)
            .map_err(|e| anyhow::anyhow!("--set {assignment}: {e}"))?;
    }
    let mut tree = registry.create_tree(&doc, args.tree.as_deref(), blackboard)?;
    if !args.json {
        tree.add_observer(ConsolePrinter::new(std::io::stdout()));
    } else if args.trace {
        tree.add_observer(ConsolePrinter::new(std::io::stderr()));
    }
    let mut clock: Box<dyn Clock> = if args.wall_clock {
        Box::new(WallClock::new())
    } else {
        Box::new(SimClock::new())
    };
    let period = Duration::from_millis(args.period_ms);
    let (status, ticks) = tree
        .tick_while_running(clock.as_mut(), period, args.max_ticks)
        .with_context(|| format!("running {}", args.file.display()))?;
    if status == NodeStatus::Running {
        tree.halt()
            .with_context(|| format!("halting {}", args.file.display()))?;
    }
    if args.json {
        let out = serde_json::json!({
            "status": status.as_str(),
            "ticks": ticks,
            "blackboard": blackboard_json(tree.blackboard()),
        });
        println!("{out}");
    } else {
        println!(
            "{}: {} after {ticks} ticks ({:.3} s of {} time)",
            tree.id(),
            status,
            clock.now().as_secs_f64(),
            if args.wall_clock { "wall" } else { "simulated" }
        );
    }
    std::io::stdout().flush().ok();
    Ok(match status {
        NodeStatus::Success => ExitCode::SUCCESS,
        NodeStatus::Failure => ExitCode::from(1),
        _ => ExitCode::from(3),
    })
}

fn parse_assignment(text: &str) -> anyhow::Result<(&str, Value)> {
    let Some((key, raw)) = text.split_once('=') else {
        bail!("--set {text}: expected key=value");
    };
    let key = key.trim();
    if key.is_empty() {
        bail!("--set {text}: the key is empty");
    }
    let value = if let Ok(i) = raw.parse::<i64>() {
        Value::Int(i)
    } else if let Ok(x) = raw.parse::<f64>() {
        if !x.is_finite() {
            bail!("--set {text}: {raw} is not a finite number");
        }
        Value::Double(x)
    } else if raw == "true" || raw == "false" {
        Value::Bool(raw == "true")
    } else {
        Value::str(raw)
    };
    Ok((key, value))
}

fn blackboard_json(bb: &Blackboard) -> serde_json::Value {
    let mut map = serde_json::Map::new();
    for key in bb.keys() {
        let value = match bb.get(&key).unwrap_or_default() {
            Value::Empty => serde_json::Value::Null,
            Value::Bool(b) => b.into(),
            Value::Int(i) => i.into(),
            Value::Double(d) => serde_json::Number::from_f64(d)
                .map(serde_json::Value::Number)
                .unwrap_or(serde_json::Value::Null),
            Value::Str(s) => s.to_string().into(),
            Value::Custom(c) => format!("<{}>", c.type_name).into(),
        };
        map.insert(key, value);
    }
    serde_json::Value::Object(map)
}

fn check(file: &Path) -> anyhow::Result<ExitCode> {
    let registry = registry();
    let doc = TreeDocument::from_file(file);
    let problems = registry.check(&doc);
    if problems.is_empty() {
        let trees: Vec<&str> = doc.tree_ids().collect();
        println!(
            "{}: ok ({} trees: {})",
            file.display(),
            trees.len(),
            trees.join(", ")
        );
        return Ok(ExitCode::SUCCESS);
    }
    for p in &problems {
        eprintln!("{p}");
    }
    eprintln!(
        "{}: {} problem{}",
        file.display(),
        problems.len(),
        if problems.len() == 1 { "" } else { "s" }
    );
    Ok(ExitCode::from(2))
}

fn show(file: &Path, tree_id: Option<&str>) -> anyhow::Result<ExitCode> {
    let registry = registry();
    let tree: Tree = registry.create_tree_from_file(file, tree_id)?;
    println!("{} ({} nodes)", tree.id(), tree.node_count());
    print!(
        "{}",
        tree.render(RenderOptions {
            statuses: false,
            ports: true,
        })
    );
    Ok(ExitCode::SUCCESS)
}
