//! Registration of BT.CPP's built-in node types, with their ports.

use std::sync::Arc;

use super::controls::{
    Fallback, IfThenElse, Parallel, ParallelAll, ReactiveFallback, ReactiveSequence, Sequence,
    SequenceWithMemory, Switch, WhileDoElse,
};
use super::decorators::{
    Delay, ForceFailure, ForceSuccess, Inverter, KeepRunningUntilFailure, Repeat,
    RetryUntilSuccessful, RunOnce, Timeout,
};
use super::leaves::{
    AlwaysFailure, AlwaysSuccess, ScriptCondition, ScriptNode, SetBlackboard, Sleep, Stateful,
};
use super::node::{Behavior, NodeKind};
use super::ports::PortSpec;
use super::registry::{Arity, BuildCtx, NodeManifest, Registry};
use super::script::Script;
use super::value::Value;

/// A node type with no ports: its ID, its description and how to make one.
type PlainNode = (&'static str, &'static str, fn() -> Box<dyn Behavior>);

fn manifest(id: &str, kind: NodeKind, ports: Vec<PortSpec>, description: &str) -> NodeManifest {
    NodeManifest::new(id, kind, ports, description)
}

fn boxed<B: Behavior + 'static>(b: B) -> Result<Box<dyn Behavior>, String> {
    Ok(Box::new(b))
}

/// Parses the `code` port of a script node when the tree loads, so that a
/// syntax error is reported with the tree's file and line.
fn parse_code(ctx: &BuildCtx<'_>) -> Result<Script, String> {
    let code = ctx.port_text("code").unwrap_or("");
    Script::parse(code).map_err(|e| format!("{SCRIPT_ERROR}{}\u{0}{}", e.offset, e.message))
}

/// Marks a builder error as a script syntax error at a byte offset of the
/// `code` attribute, so the loader can point at the exact column.
pub(crate) const SCRIPT_ERROR: &str = "\u{1}script:";

pub(crate) fn register_builtins(r: &mut Registry) {
    use NodeKind::{Action, Condition, Control, Decorator};

    let controls: [PlainNode; 5] = [
        (
            "Sequence",
            "Ticks children in order until one fails",
            || Box::new(Sequence::default()),
        ),
        (
            "SequenceWithMemory",
            "A sequence that resumes at the failed child",
            || Box::new(SequenceWithMemory::default()),
        ),
        (
            "ReactiveSequence",
            "A sequence that re-ticks every child at every tick",
            || Box::new(ReactiveSequence::default()),
        ),
        (
            "Fallback",
            "Ticks children in order until one succeeds",
            || Box::new(Fallback::default()),
        ),
        (
            "ReactiveFallback",
            "A fallback that re-ticks every child at every tick",
            || Box::new(ReactiveFallback::default()),
        ),
    ];
    for (id, doc, make) in controls {
        r.register_builtin(manifest(id, Control, vec![], doc), move |_| Ok(make()));
    }

    r.register_builtin(
        manifest(
            "Parallel",
            Control,
            vec![
                PortSpec::input::<i64>(
                    "success_count",
                    "children that must succeed; negative counts from the end (-1: all)",
                )
                .default_value("-1"),
                PortSpec::input::<i64>(
                    "failure_count",
                    "children that must fail for FAILURE; negative counts from the end",
                )
                .default_value("1"),
            ],
            "Ticks all children; succeeds or fails by counting their results",
        ),
        |ctx| {
            boxed(Parallel::new(
                ctx.param("success_count")?,
                ctx.param("failure_count")?,
                ctx.children(),
            ))
        },
    );
    r.register_builtin(
        manifest(
            "ParallelAll",
            Control,
            vec![PortSpec::input::<i64>(
                "max_failures",
                "failures that make the node fail once all children finished; negative counts from the end",
            )
            .default_value("1")],
            "Runs all children to completion, then counts failures",
        ),
        |ctx| boxed(ParallelAll::new(ctx.param("max_failures")?, ctx.children())),
    );
    r.register_builtin(
        manifest(
            "IfThenElse",
            Control,
            vec![],
            "Ticks the second child if the first succeeds, else the third",
        )
        .with_arity(Arity::Range(2, 3)),
        |_| boxed(IfThenElse::default()),
    );
    r.register_builtin(
        manifest(
            "WhileDoElse",
            Control,
            vec![],
            "A reactive IfThenElse: the condition is re-checked at every tick",
        )
        .with_arity(Arity::Range(2, 3)),
        |_| boxed(WhileDoElse),
    );
    for cases in 2..=6usize {
        let mut ports =
            vec![
                PortSpec::input::<Arc<str>>("variable", "the value compared with each case")
                    .optional(),
            ];
        for i in 1..=cases {
            ports.push(
                PortSpec::input::<Arc<str>>(
                    &format!("case_{i}"),
                    &format!("the value of case {i}"),
                )
                .optional(),
            );
        }
        r.register_builtin(
            manifest(
                &format!("Switch{cases}"),
                Control,
                ports,
                "Ticks the child of the case that matches the variable, or the last (default) child",
            )
            .with_arity(Arity::Range(cases + 1, cases + 1)),
            move |_| boxed(Switch::new(cases)),
        );
    }

    let simple_decorators: [PlainNode; 4] = [
        ("Inverter", "Swaps SUCCESS and FAILURE", || {
            Box::new(Inverter)
        }),
        (
            "ForceSuccess",
            "Returns SUCCESS when the child finishes",
            || Box::new(ForceSuccess),
        ),
        (
            "ForceFailure",
            "Returns FAILURE when the child finishes",
            || Box::new(ForceFailure),
        ),
        (
            "KeepRunningUntilFailure",
            "Re-runs the child until it fails",
            || Box::new(KeepRunningUntilFailure),
        ),
    ];
    for (id, doc, make) in simple_decorators {
        r.register_builtin(manifest(id, Decorator, vec![], doc), move |_| Ok(make()));
    }
    r.register_builtin(
        manifest(
            "RetryUntilSuccessful",
            Decorator,
            vec![PortSpec::input::<i64>(
                "num_attempts",
                "attempts before returning FAILURE; -1 tries forever",
            )],
            "Ticks a failing child again, up to num_attempts times",
        ),
        |ctx| boxed(RetryUntilSuccessful::new(ctx.param("num_attempts")?)),
    );
    r.register_builtin(
        manifest(
            "Repeat",
            Decorator,
            vec![PortSpec::input::<i64>(
                "num_cycles",
                "times the child must succeed; -1 repeats forever",
            )],
            "Ticks a succeeding child again, num_cycles times",
        ),
        |ctx| boxed(Repeat::new(ctx.param("num_cycles")?)),
    );
    r.register_builtin(
        manifest(
            "Timeout",
            Decorator,
            vec![PortSpec::input::<u64>(
                "msec",
                "milliseconds after which a running child is halted (0: no limit)",
            )],
            "Halts the child and fails if it runs longer than msec",
        ),
        |ctx| boxed(Timeout::new(ctx.param("msec")?)),
    );
    r.register_builtin(
        manifest(
            "Delay",
            Decorator,
            vec![PortSpec::input::<u64>(
                "delay_msec",
                "milliseconds to wait before ticking the child",
            )],
            "Waits delay_msec, then ticks the child",
        ),
        |ctx| boxed(Delay::new(ctx.param("delay_msec")?)),
    );
    r.register_builtin(
        manifest(
            "RunOnce",
            Decorator,
            vec![PortSpec::input::<bool>(
                "then_skip",
                "after the first run: true skips, false repeats the first result",
            )
            .default_value("true")],
            "Runs the child to completion once",
        ),
        |ctx| boxed(RunOnce::new(ctx.param("then_skip")?)),
    );

    r.register_builtin(
        manifest("AlwaysSuccess", Action, vec![], "Returns SUCCESS"),
        |_| boxed(AlwaysSuccess),
    );
    r.register_builtin(
        manifest("AlwaysFailure", Action, vec![], "Returns FAILURE"),
        |_| boxed(AlwaysFailure),
    );
    r.register_builtin(
        manifest(
            "Sleep",
            Action,
            vec![PortSpec::input::<u64>("msec", "milliseconds to wait")],
            "RUNNING until msec milliseconds of tree time have passed",
        ),
        |ctx| boxed(Stateful(Sleep::new(ctx.param("msec")?))),
    );
    r.register_builtin(
        manifest(
            "SetBlackboard",
            Action,
            vec![
                PortSpec::input::<Value>("value", "the value to write: a literal or {key}"),
                PortSpec::inout::<Arc<str>>(
                    "output_key",
                    "the name of the blackboard entry to write",
                ),
            ],
            "Writes value into the entry output_key",
        ),
        |_| boxed(SetBlackboard),
    );
    r.register_builtin(
        manifest(
            "Script",
            Action,
            vec![PortSpec::input::<Arc<str>>("code", "the script to run")],
            "Runs a script and returns SUCCESS",
        ),
        |ctx| boxed(ScriptNode::new(parse_code(ctx)?)),
    );
    r.register_builtin(
        manifest(
            "ScriptCondition",
            Condition,
            vec![PortSpec::input::<Arc<str>>("code", "a boolean expression")],
            "SUCCESS when the expression is true, else FAILURE",
        ),
        |ctx| boxed(ScriptCondition::new(parse_code(ctx)?)),
    );
}
