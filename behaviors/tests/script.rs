//! The scripting language against BehaviorTree.CPP's own tests.
//!
//! Each `bt_cpp_*` test mirrors one case of BT.CPP 4.x's
//! `tests/script_parser_test.cpp` (the `ParserTest` suite, BT.CPP's parser
//! tests) or the script part of a case in `gtest_enums.cpp` and
//! `gtest_preconditions.cpp`; the name says which. Where BT.CPP runs a whole
//! tree, only the script evaluations are mirrored here; the XML and node
//! parts belong to the engine's tests. Then: the no-allocation guarantee, and
//! property tests (no panic on any input; arithmetic and logic agree with a
//! small reference evaluator).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::collections::HashMap;

use handsight_behaviors::tree::script::{Script, ScriptEnv, ScriptError};
use handsight_behaviors::tree::value::Value;
use proptest::prelude::*;

// ---------------------------------------------------------------------------
// A blackboard for the tests, following the rules in `ScriptEnv`'s docs.

#[derive(Default)]
struct Env {
    vars: HashMap<String, Value>,
    enums: HashMap<String, i64>,
}

impl ScriptEnv for Env {
    fn get(&self, name: &str) -> Option<Value> {
        self.vars.get(name).cloned()
    }

    fn set(&mut self, name: &str, value: Value, create: bool) -> Result<(), String> {
        match self.vars.get_mut(name) {
            Some(slot) => *slot = value,
            None if create => {
                self.vars.insert(name.to_string(), value);
            }
            None => return Err(format!("no entry [{name}]")),
        }
        Ok(())
    }

    fn enum_value(&self, name: &str) -> Option<i64> {
        self.enums.get(name).copied()
    }
}

impl Env {
    fn with_enums(enums: &[(&str, i64)]) -> Self {
        Env {
            enums: enums.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
            ..Env::default()
        }
    }

    fn run(&mut self, source: &str) -> Result<Value, ScriptError> {
        Script::parse(source)?.eval(self)
    }

    /// Runs a script that must succeed.
    fn ok(&mut self, source: &str) -> Value {
        self.run(source)
            .unwrap_or_else(|e| panic!("{source:?} failed: {e}"))
    }

    fn var(&self, name: &str) -> &Value {
        self.vars.get(name).unwrap_or_else(|| panic!("no {name}"))
    }
}

/// BT.CPP's `cast<double>()` of a numeric result.
fn real(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{v:?} is not a number"))
}

/// BT.CPP's `cast<int>()`: a real must be whole.
fn int(v: &Value) -> i64 {
    let x = real(v);
    assert_eq!(x.fract(), 0.0, "{v:?} is not whole");
    x as i64
}

fn text(v: &Value) -> &str {
    match v {
        Value::Str(s) => s,
        v => panic!("{v:?} is not a string"),
    }
}

fn valid(source: &str) -> bool {
    Script::parse(source).is_ok()
}

// ---------------------------------------------------------------------------
// BT.CPP tests/script_parser_test.cpp

/// ParserTest.AnyTypes: literals of every kind evaluate to their value.
#[test]
#[allow(clippy::approx_constant)] // BT.CPP's test uses the literal 3.14
fn bt_cpp_parser_test_any_types() {
    let mut env = Env::default();
    assert_eq!(env.ok("628"), Value::Int(628));
    assert_eq!(int(&env.ok("-628")), -628);
    assert_eq!(env.ok("0x100"), Value::Int(256));
    assert_eq!(env.ok("0X100"), Value::Int(256));
    assert_eq!(real(&env.ok("3.14")), 3.14);
    assert_eq!(real(&env.ok("-3.14")), -3.14);
    assert_eq!(real(&env.ok("3.14e2")), 314.0);
    assert_eq!(real(&env.ok("3.14e-2")), 0.0314);
    assert_eq!(real(&env.ok("3e2")), 300.0);
    assert_eq!(real(&env.ok("3e-2")), 0.03);
    assert_eq!(text(&env.ok("'hello world '")), "hello world ");
    assert_eq!(int(&env.ok("true")), 1);
    assert_eq!(int(&env.ok("false")), 0);
}

/// ParserTest.AnyTypes_Failing: malformed numbers do not parse; a name
/// parses and fails only when it runs.
#[test]
fn bt_cpp_parser_test_any_types_failing() {
    for bad in ["0X100g", "0X100.", "3foo", "65.", "65.43foo"] {
        assert!(!valid(bad), "{bad} should not parse");
    }
    let foo = Script::parse("foo").expect("a name parses");
    let err = foo.eval(&mut Env::default()).unwrap_err();
    assert!(err.message.contains("not found"), "{err}");
}

/// ParserTest.Equations: assignments, compound assignments, arithmetic,
/// bitwise, strings, type locking, invalid assignments, comparisons, the
/// ternary, booleans and logic.
#[test]
fn bt_cpp_parser_test_equations() {
    let mut env = Env::default();
    assert_eq!(real(&env.ok("x:= 3; y:=5; x+y")), 8.0);
    assert_eq!(env.vars.len(), 2);
    assert_eq!(real(env.var("x")), 3.0);
    assert_eq!(real(env.var("y")), 5.0);

    assert_eq!(real(&env.ok("x+=1")), 4.0);
    assert_eq!(real(env.var("x")), 4.0);
    assert_eq!(real(&env.ok("x += 1")), 5.0);
    assert_eq!(real(env.var("x")), 5.0);
    assert_eq!(real(&env.ok("x-=1")), 4.0);
    assert_eq!(real(env.var("x")), 4.0);
    assert_eq!(real(&env.ok("x -= 1")), 3.0);
    assert_eq!(real(env.var("x")), 3.0);
    assert_eq!(real(&env.ok("x*=2")), 6.0);
    assert_eq!(real(env.var("x")), 6.0);
    assert_eq!(real(&env.ok("-x")), -6.0);
    assert_eq!(real(&env.ok("x/=2")), 3.0);
    assert_eq!(real(env.var("x")), 3.0);
    // x was created from an integer and stays one through compound operators.
    assert_eq!(env.var("x"), &Value::Int(3));

    assert_eq!(real(&env.ok("y")), 5.0);
    assert_eq!(real(&env.ok("y/2")), 2.5);
    assert_eq!(real(&env.ok("y*2")), 10.0);
    assert_eq!(real(&env.ok("y-x")), 2.0);

    assert_eq!(real(&env.ok("y & x")), (5 & 3) as f64);
    assert_eq!(real(&env.ok("y | x")), (5 | 3) as f64);
    assert_eq!(real(&env.ok("y ^ x")), (5 ^ 3) as f64);
    assert!(env.run("y ^ 5.1").is_err());

    // string variables
    let joined = env.ok("A:='hello'; B:=' '; C:='world'; A+B+C");
    assert_eq!(text(&joined), "hello world");
    assert_eq!(env.vars.len(), 5);
    assert_eq!(text(env.var("A")), "hello");
    assert_eq!(text(env.var("B")), " ");
    assert_eq!(text(env.var("C")), "world");

    // whitespace inside strings is kept
    let last = env.ok("A= '   right'; B= ' center '; C= 'left    '  ");
    assert!(!last.is_empty());
    assert_eq!(env.vars.len(), 5);
    assert_eq!(text(env.var("A")), "   right");
    assert_eq!(text(env.var("B")), " center ");
    assert_eq!(text(env.var("C")), "left    ");

    // can't change the type, once created
    assert!(env.run("x=A").is_err());
    assert!(env.run("x='msg'").is_err());
    assert!(env.run("A=1.0").is_err());

    // invalid assignments
    assert!(env.run(" 'hello' = 'world' ").is_err());
    assert!(env.run(" 'hello' = 2.0 ").is_err());
    assert!(env.run(" 3.0 = 2.0 ").is_err());

    let before = env.vars.len();
    assert!(env.run("new_var=69").is_err());
    assert_eq!(env.vars.len(), before, "= must not create an entry");

    // comparisons
    assert_eq!(int(&env.ok("x < y")), 1);
    assert_eq!(int(&env.ok("y > x")), 1);
    assert_eq!(int(&env.ok("y != x")), 1);
    assert_eq!(int(&env.ok("y == x")), 0);
    assert_eq!(int(&env.ok(" 'hello' == 'hello'")), 1);
    assert_eq!(int(&env.ok(" 'hello' != 'world'")), 1);
    assert_eq!(int(&env.ok(" 'hello' < 'world'")), 1);
    assert_eq!(int(&env.ok(" 'hello' > 'world'")), 0);
    assert_ne!(int(&env.ok("x > y")), 1);
    assert_ne!(int(&env.ok("y < x")), 1);
    assert_ne!(int(&env.ok("y == x")), 1);

    assert_eq!(text(&env.ok("y == x ? 'T' : 'F'")), "F");
    assert_eq!(text(&env.ok("y != x ? 'T' : 'F'")), "T");

    assert_eq!(int(&env.ok("y == x")), 0);
    assert_eq!(int(&env.ok("y == 5")), 1);
    assert_eq!(int(&env.ok("x == 3")), 1);

    assert_eq!(int(&env.ok(" true ")), 1);
    assert_eq!(text(&env.ok(" 'true' ")), "true");

    env.ok("v1:= true; v2:= false");
    assert_eq!(int(env.var("v1")), 1);
    assert_eq!(int(env.var("v2")), 0);

    assert_eq!(int(&env.ok(" v2 = true ")), 1);
    assert_eq!(int(&env.ok(" v2 = !false ")), 1);
    assert_eq!(int(&env.ok(" v2 = !v2 ")), 0);

    assert_eq!(int(&env.ok("v1 && v2")), 0);
    assert_eq!(int(&env.ok("v1 || v2")), 1);

    assert_eq!(int(&env.ok("(y == x) && (x == 3)")), 0);
    assert_eq!(int(&env.ok("(y == x) || (x == 3)")), 1);
    assert_eq!(int(&env.ok(" y == x  &&  x == 3 ")), 0);
    assert_eq!(int(&env.ok(" y == x  ||  x == 3 ")), 1);

    // a string compared with a number is read as a number
    assert_eq!(int(&env.ok(" par1:='3'; par2:=3; par1==par2")), 1);
    assert_eq!(int(&env.ok(" par1:='3'; par2:=4; par1!=par2")), 1);
}

/// ParserTest.NotInitializedComparison: an entry that exists without a value
/// is an error for comparisons, arithmetic and compound assignment.
#[test]
fn bt_cpp_parser_test_not_initialized_comparison() {
    let mut env = Env::default();
    env.vars.insert("x".into(), Value::Empty);
    for source in ["x < 0", "x == 0", "x > 0", "x + 1", "x += 1"] {
        let err = env.run(source).unwrap_err();
        assert!(err.message.contains("not initialized"), "{source}: {err}");
    }
}

/// ParserTest.EnumsBasic: enum names evaluate to their values.
#[test]
fn bt_cpp_parser_test_enums_basic() {
    let mut env = Env::with_enums(&[("RED", 1), ("BLUE", 3), ("GREEN", 5)]);
    env.ok("A:=RED");
    env.ok("B:=RED");
    env.ok("C:=BLUE");
    assert_eq!(int(&env.ok("A==B")), 1);
    assert_eq!(int(&env.ok("A!=C")), 1);
    assert_eq!(int(&env.ok("A")), 1);
    assert_eq!(int(&env.ok("B")), 1);
    assert_eq!(int(&env.ok("C")), 3);
}

/// ParserTest.EnumsXML (the script of its `Script` node).
#[test]
fn bt_cpp_parser_test_enums_xml() {
    let mut env = Env::with_enums(&[("THE_ANSWER", 42), ("RED", 1), ("BLUE", 3), ("GREEN", 5)]);
    env.ok("A:=THE_ANSWER; color1:=RED; color2:=BLUE; color3:=GREEN");
    assert_eq!(int(env.var("A")), 42);
    assert_eq!(int(env.var("color1")), 1);
    assert_eq!(int(env.var("color2")), 3);
    assert_eq!(int(env.var("color3")), 5);
}

/// ParserTest.Enums_Issue_523 (its scripts and `_skipIf="!isLowBattery"`).
#[test]
fn bt_cpp_parser_test_enums_issue_523() {
    let mut env = Env::with_enums(&[("BATT", 1), ("CONTROLLER", 2)]);
    env.ok(" deviceA:=BATT; deviceB:=CONTROLLER; battery_level:=30 ");
    assert_eq!(int(env.var("deviceA")), 1);
    assert_eq!(int(env.var("deviceB")), 2);
    // CheckLevel writes a bool output.
    env.vars.insert("isLowBattery".into(), Value::Bool(false));
    let skip = Script::parse("!isLowBattery").unwrap();
    assert!(skip.eval_bool(&mut env).unwrap());
    env.ok(" battery_level:=20 ");
    env.vars.insert("isLowBattery".into(), Value::Bool(true));
    assert!(!skip.eval_bool(&mut env).unwrap());
}

/// ParserTest.Issue595: `_skipIf="find_enemy==0"` on a uint8 output holding 0.
#[test]
fn bt_cpp_parser_test_issue_595() {
    let mut env = Env::default();
    env.vars.insert("find_enemy".into(), Value::Int(0));
    assert!(Script::parse("find_enemy==0")
        .unwrap()
        .eval_bool(&mut env)
        .unwrap());
}

/// ParserTest.OperatorAssociativity_Issue1029: left associativity and `..`.
#[test]
fn bt_cpp_parser_test_operator_associativity_issue_1029() {
    let mut env = Env::default();
    assert_eq!(real(&env.ok("5 - 2 + 1")), 4.0);
    assert_eq!(real(&env.ok("10 - 3 - 2")), 5.0);
    assert_eq!(real(&env.ok("2 + 3 - 1")), 4.0);
    assert_eq!(real(&env.ok("12 / 3 / 2")), 2.0);
    assert_eq!(real(&env.ok("12 / 3 * 2")), 8.0);
    assert_eq!(real(&env.ok("2 + 3 * 4 - 1")), 13.0);
    assert_eq!(
        text(&env.ok("A:='hello'; B:=' world'; A .. B")),
        "hello world"
    );
    assert_eq!(text(&env.ok("A .. ' ' .. B")), "hello  world");
}

/// ParserTest.ValidateScriptLargeError_Issue923: a large invalid script is an
/// error, not a crash.
#[test]
fn bt_cpp_parser_test_validate_script_large_error_issue_923() {
    let mut script = String::new();
    for _ in 0..10 {
        script += "+6e66>6666.6+66\r6>6;6e62=6+6e66>66666'; en';o';o'; en'; ";
        script += "\x7fn\x7fr;6.6+66.H>6+6\u{80}6\x1e;@e66";
    }
    assert!(!valid(&script));
}

/// ParserTest.CompareWithNegativeNumber_Issue832.
#[test]
fn bt_cpp_parser_test_compare_with_negative_number_issue_832() {
    let mut env = Env::default();
    assert_eq!(int(&env.ok("A:=0; A!=-1")), 1);
    assert_eq!(int(&env.ok("A:=-1; A!=-1")), 0);
    assert_eq!(int(&env.ok("A:=0; A==-1")), 0);
    assert_eq!(int(&env.ok("A:=0; A>-1")), 1);
    assert_eq!(int(&env.ok("A:=0; A<-1")), 0);
    assert!(valid("A:=0; A!=-1"));
    assert!(valid("A:=0; A>-1"));
    // The reproducer's `_failureIf="A!=-1"` after `A:=0` holds.
    let mut env = Env::default();
    env.ok(" A:=0 ");
    assert!(Script::parse("A!=-1").unwrap().eval_bool(&mut env).unwrap());
}

/// ParserTest.NewLine: a newline between statements (`&#10;` in the XML).
#[test]
fn bt_cpp_parser_test_new_line() {
    let mut env = Env::default();
    env.ok("A:=5;\nB:=6");
    assert_eq!(int(env.var("A")), 5);
    assert_eq!(int(env.var("B")), 6);
}

/// ParserTest.TokenizerEdgeCases.
#[test]
fn bt_cpp_parser_test_tokenizer_edge_cases() {
    for bad in ["'hello", "0x", "0xG", "3e", "3e+", "", "   ", "\t\n\r"] {
        assert!(!valid(bad), "{bad:?} should not parse");
    }
    let mut env = Env::default();
    assert_eq!(text(&env.ok("A:='65'; B:='66'; A..B")), "6566");
}

/// ParserTest.ChainedComparisons.
#[test]
fn bt_cpp_parser_test_chained_comparisons() {
    let mut env = Env::default();
    assert_eq!(int(&env.ok("1 < 2 < 3")), 1);
    assert_eq!(int(&env.ok("3 > 2 > 1")), 1);
    assert_eq!(int(&env.ok("1 < 2 > 3")), 0);
    assert_eq!(int(&env.ok("5 == 5 == 5")), 1);
    assert_eq!(int(&env.ok("5 == 5 != 3")), 1);
    assert_eq!(int(&env.ok("1 <= 2 <= 3")), 1);
    assert_eq!(int(&env.ok("3 >= 2 >= 1")), 1);
}

/// ParserTest.OperatorPrecedence.
#[test]
fn bt_cpp_parser_test_operator_precedence() {
    let mut env = Env::default();
    assert_eq!(int(&env.ok("6 | 3 & 5")), 7);
    assert_eq!(int(&env.ok("true && (6 | 0)")), 1);
    assert_eq!(int(&env.ok("false || true && true")), 1);
    assert_eq!(int(&env.ok("false && true || true")), 1);
    assert_eq!(real(&env.ok("(2 + 3) * 4")), 20.0);
    assert_eq!(real(&env.ok("2 * (3 + 4)")), 14.0);
}

/// ParserTest.UnaryOperators.
#[test]
fn bt_cpp_parser_test_unary_operators() {
    let mut env = Env::default();
    assert_eq!(int(&env.ok("!true")), 0);
    assert_eq!(int(&env.ok("!false")), 1);
    assert_eq!(int(&env.ok("!!true")), 1);
    assert_eq!(int(&env.ok("~0")), !0i64);
    assert_eq!(real(&env.ok("-(3 + 2)")), -5.0);
    assert_eq!(real(&env.ok("10 + -3")), 7.0);
}

/// ParserTest.TernaryExpressions.
#[test]
fn bt_cpp_parser_test_ternary_expressions() {
    let mut env = Env::default();
    assert_eq!(int(&env.ok("true ? 1 : 2")), 1);
    assert_eq!(int(&env.ok("false ? 1 : 2")), 2);
    assert_eq!(real(&env.ok("true ? 2 + 3 : 10")), 5.0);
    assert_eq!(real(&env.ok("false ? 10 : 2 + 3")), 5.0);
    assert_eq!(text(&env.ok("3 > 2 ? 'yes' : 'no'")), "yes");
    assert_eq!(text(&env.ok("3 < 2 ? 'yes' : 'no'")), "no");
}

/// ParserTest.MultipleStatements.
#[test]
fn bt_cpp_parser_test_multiple_statements() {
    let mut env = Env::default();
    env.ok("a:=1;;; b:=2;;");
    assert_eq!(real(env.var("a")), 1.0);
    assert_eq!(real(env.var("b")), 2.0);
    assert_eq!(real(&env.ok("a:=10; b:=20; a+b")), 30.0);
}

// ---------------------------------------------------------------------------
// Script parts of other BT.CPP test files

/// gtest_enums.cpp Enums.StrintToEnum: `my_color := Red`.
#[test]
fn bt_cpp_enums_string_to_enum() {
    let mut env = Env::with_enums(&[("Red", 0), ("Blue", 1), ("Green", 2)]);
    env.ok(" my_color := Red ");
    assert_eq!(int(env.var("my_color")), 0);
}

/// gtest_enums.cpp Enums.SubtreeRemapping: `fault_status = trigger_fault_status`
/// where the entry holds an enum value and the port a string enum name.
#[test]
fn bt_cpp_enums_subtree_remapping() {
    let mut env = Env::with_enums(&[("NO_FAULT", 0), ("LOW_BATTERY", 1)]);
    env.ok(" fault_status := NO_FAULT ");
    env.vars
        .insert("trigger_fault_status".into(), Value::str("LOW_BATTERY"));
    env.ok("fault_status = trigger_fault_status");
    assert_eq!(int(env.var("fault_status")), 1);
}

/// gtest_preconditions.cpp PreconditionsDecorator.DoubleEquals: `==` on reals
/// has a tolerance.
#[test]
fn bt_cpp_preconditions_double_equals() {
    let mut env = Env::default();
    env.ok(" A:=1.1; B:=(1.0+0.1); C:= 2.0 ");
    let holds = |env: &mut Env, s: &str| Script::parse(s).unwrap().eval_bool(env).unwrap();
    assert!(holds(&mut env, "A==B"));
    assert!(!holds(&mut env, "A==C"));
    assert!(holds(&mut env, "A!=C"));
}

/// gtest_preconditions.cpp Preconditions.Remapping: `param != true` where the
/// subtree port holds the string "true".
#[test]
fn bt_cpp_preconditions_remapping() {
    let mut env = Env::default();
    let skip = Script::parse("param != true").unwrap();
    for param in [Value::Bool(true), Value::Double(1.0), Value::str("true")] {
        env.vars.insert("param".into(), param);
        assert!(!skip.eval_bool(&mut env).unwrap());
    }
}

/// gtest_preconditions.cpp Preconditions.WhileCallsOnHalt: `_onHalted="B=69"`.
#[test]
fn bt_cpp_preconditions_while_calls_on_halt() {
    let mut env = Env::default();
    env.vars.insert("B".into(), Value::Int(0));
    env.ok("B=69");
    assert_eq!(env.var("B"), &Value::Int(69));
}

// ---------------------------------------------------------------------------
// BT.CPP behaviour the engine relies on, beyond its tests (from operators.hpp)

#[test]
fn results_are_typed_as_in_bt_cpp() {
    let mut env = Env::default();
    assert_eq!(env.ok("1 + 1"), Value::Double(2.0));
    assert_eq!(env.ok("true"), Value::Double(1.0));
    assert_eq!(env.ok("3 > 2"), Value::Double(1.0));
    assert_eq!(env.ok("5 / 2"), Value::Double(2.5));
    assert!(real(&env.ok("1 / 0")).is_infinite());
    assert_eq!(text(&env.ok("'n=' .. 3")), "n=3");
    assert_eq!(text(&env.ok("'n=' .. 1.5")), "n=1.500000");
    assert_eq!(env.ok("1 .. 2"), Value::Empty);
    assert!(env.run("'a' - 'b'").is_err());
    assert!(env.run("'a' + 1").is_err());
    // && and || accept reals and the integers 0 and 1 only.
    assert!(env.run("2 && 1").is_err());
    assert_eq!(env.ok("(1 + 1) && 1"), Value::Double(1.0));
    // no short-circuit: both sides run
    env.ok("hit := 0; false && (hit := 1) == 1");
    assert_eq!(env.var("hit"), &Value::Int(1));
}

#[test]
fn assignment_creates_before_the_right_side_and_keeps_types() {
    let mut env = Env::default();
    let err = env.run("n := n + 1").unwrap_err();
    assert!(err.message.contains("not initialized"), "{err}");
    assert_eq!(env.var("n"), &Value::Empty);
    env.ok("n = 2");
    assert_eq!(env.var("n"), &Value::Int(2));
    assert_eq!(env.ok("n := 4.0"), Value::Int(4));
    assert!(env.run("n := 4.5").is_err());
    assert!(env.run("n /= 8").is_err());
    env.ok("r := 1.5; r += 1");
    assert_eq!(env.var("r"), &Value::Double(2.5));
    env.ok("s := 'a'; s += 'b'");
    assert_eq!(text(env.var("s")), "ab");
    assert!(env.run("s -= 'b'").is_err());
    // a string into a number entry is read as a number
    assert_eq!(env.ok("n = '7'"), Value::Double(7.0));
    let err = env.run("missing = 1").unwrap_err();
    assert!(err.message.contains("[:=]"), "{err}");
}

#[test]
fn conditions_cast_like_bt_cpp() {
    let mut env = Env::default();
    let cond = |env: &mut Env, s: &str| Script::parse(s).unwrap().eval_bool(env);
    assert_eq!(cond(&mut env, "1"), Ok(true));
    assert_eq!(cond(&mut env, "0.5"), Ok(true));
    assert!(cond(&mut env, "2").is_err());
    assert!(cond(&mut env, "'true'").is_err());
    env.vars.insert("flag".into(), Value::Bool(true));
    assert_eq!(cond(&mut env, "flag"), Ok(true));
    // the ternary reads its condition as a number
    assert_eq!(text(&env.ok("'1' ? 'y' : 'n'")), "y");
    assert!(env.run("'yes' ? 1 : 2").is_err());
}

#[test]
fn names_and_enums() {
    let mut env = Env::with_enums(&[("RED", 1)]);
    env.vars.insert("@root_key".into(), Value::Int(9));
    assert_eq!(env.ok("@root_key + 1"), Value::Double(10.0));
    // an enum shadows an entry of the same name when read
    env.vars.insert("RED".into(), Value::Int(5));
    assert_eq!(env.ok("RED"), Value::Double(1.0));
    // `true_count` is a name, not `true` followed by `_count`
    env.ok("true_count := 2");
    assert_eq!(env.var("true_count"), &Value::Int(2));
}

#[test]
fn runtime_errors_point_at_the_operator() {
    let mut env = Env::default();
    let err = env.run("x := 1; y := x + nothing").unwrap_err();
    assert_eq!(err.offset, "x := 1; y := x + ".len());
    let err = env.run("x := 'a' * 2").unwrap_err();
    assert_eq!(err.offset, "x := 'a' ".len());
}

// ---------------------------------------------------------------------------
// No heap allocation while evaluating numbers

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

struct CountingAllocator;

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn evaluating_numbers_does_not_allocate() {
    let mut env = Env::with_enums(&[("FAST", 2)]);
    env.vars.insert("flag".into(), Value::Bool(true));
    let script = Script::parse(
        "x := 3; y := x * 2 + 1.5; x += 1; z := -y / FAST; \
         ok := flag && !(x == 4) || y >= 7.5 && ~x != 0; \
         y > 5 ? (x & 7) | 1 : z ^ 2",
    )
    .unwrap();
    let condition = Script::parse("x < 10 && y >= 2 && 1 < x <= 4").unwrap();
    script.eval(&mut env).unwrap(); // creates the entries
    let mut result = Value::Empty;
    let mut holds = false;
    let n = allocations_during(|| {
        *env.vars.get_mut("x").unwrap() = Value::Int(3);
        result = script.eval(&mut env).unwrap();
        holds = condition.eval_bool(&mut env).unwrap();
    });
    assert_eq!(n, 0, "evaluation allocated {n} times");
    assert_eq!(result, Value::Double(5.0));
    assert!(holds);
}

// ---------------------------------------------------------------------------
// Properties

const VALID_SCRIPTS: &[&str] = &[
    "x:= 3; y:=5; x+y",
    "A:='hello'; B:=' '; C:='world'; A+B+C",
    "y == x ? 'T' : 'F'",
    "v1 && v2 || !(x < y <= 7)",
    "a:=1;;; b:=2;;",
    "counter += 1; done := counter >= 10 ? true : false",
    "msg := 'count: ' .. counter .. ' of ' .. 0x10",
    "~x & 0xFF | y ^ 3",
    "@root_value := -3.5e2 * (2 - x) / 4",
];

fn populated_env() -> Env {
    let mut env = Env::with_enums(&[("RED", 1), ("BLUE", 3)]);
    for (k, v) in [
        ("x", Value::Int(3)),
        ("y", Value::Double(5.0)),
        ("v1", Value::Bool(true)),
        ("v2", Value::Double(0.0)),
        ("counter", Value::Int(0)),
        ("A", Value::str("a")),
        ("E", Value::Empty),
    ] {
        env.vars.insert(k.into(), v);
    }
    env
}

/// One edit of a script: insert, delete or replace a character.
#[derive(Debug, Clone)]
enum Edit {
    Insert(usize, char),
    Delete(usize),
    Replace(usize, char),
}

fn edit_strategy() -> impl Strategy<Value = Edit> {
    let chars = prop_oneof![
        proptest::char::range(' ', '~'),
        Just('\n'),
        Just('é'),
        Just('\0')
    ];
    prop_oneof![
        (any::<usize>(), chars.clone()).prop_map(|(i, c)| Edit::Insert(i, c)),
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), chars).prop_map(|(i, c)| Edit::Replace(i, c)),
    ]
}

fn apply(source: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = source.chars().collect();
    for edit in edits {
        let len = chars.len();
        match *edit {
            Edit::Insert(i, c) => chars.insert(i % (len + 1), c),
            Edit::Delete(i) if len > 0 => {
                chars.remove(i % len);
            }
            Edit::Replace(i, c) if len > 0 => chars[i % len] = c,
            _ => {}
        }
    }
    chars.into_iter().collect()
}

/// Parses and, when it parses, runs; must never panic.
fn exercise(source: &str) {
    if let Ok(script) = Script::parse(source) {
        assert_eq!(script.source(), source);
        let _ = script.eval(&mut Env::default());
        let _ = script.eval_bool(&mut populated_env());
    }
}

/// A generated expression over numbers and booleans, with its own evaluator.
#[derive(Debug, Clone)]
enum Gen {
    Int(i64),
    Real(f64),
    Bool(bool),
    Var(&'static str),
    Neg(Box<Gen>),
    Not(Box<Gen>),
    Bin(&'static str, Box<Gen>, Box<Gen>),
    If(Box<Gen>, Box<Gen>, Box<Gen>),
}

/// A reference value: BT.CPP keeps integer literals and variables as
/// integers, everything computed as reals.
#[derive(Debug, Clone, Copy)]
enum Num {
    I(i64),
    R(f64),
}

impl Num {
    fn real(self) -> f64 {
        match self {
            Num::I(i) => i as f64,
            Num::R(r) => r,
        }
    }
    fn truth(self) -> Option<bool> {
        match self {
            Num::I(0) => Some(false),
            Num::I(1) => Some(true),
            Num::I(_) => None,
            Num::R(r) => Some(r != 0.0),
        }
    }
    fn whole(self) -> Option<i64> {
        match self {
            Num::I(i) => Some(i),
            Num::R(r) if r.fract() == 0.0 && (-(2f64.powi(63))..2f64.powi(63)).contains(&r) => {
                Some(r as i64)
            }
            Num::R(_) => None,
        }
    }
}

const VARS: [(&str, i64); 3] = [("a", 0), ("b", 1), ("c", 7)];

/// Binding strength, for printing with as few parentheses as BT.CPP needs.
fn strength(op: &str) -> u8 {
    match op {
        "||" => 1,
        "&&" => 2,
        "==" | "!=" | "<" | "<=" | ">" | ">=" => 3,
        "|" | "^" => 4,
        "&" => 5,
        "+" | "-" => 6,
        _ => 7,
    }
}

impl Gen {
    fn strength(&self) -> u8 {
        match self {
            Gen::Bin(op, ..) => strength(op),
            Gen::If(..) => 0,
            Gen::Neg(_) | Gen::Not(_) => 8,
            _ => 9,
        }
    }

    fn render(&self) -> String {
        let wrap = |g: &Gen, min: u8| {
            if g.strength() >= min {
                g.render()
            } else {
                format!("({})", g.render())
            }
        };
        match self {
            Gen::Int(i) => i.to_string(),
            Gen::Real(r) => format!("{r:?}"),
            Gen::Bool(b) => b.to_string(),
            Gen::Var(v) => v.to_string(),
            Gen::Neg(g) => format!("-{}", wrap(g, 8)),
            Gen::Not(g) => format!("!{}", wrap(g, 8)),
            Gen::Bin(op, l, r) => {
                let s = strength(op);
                // Comparisons chain, so an operand that is itself a
                // comparison needs parentheses on either side.
                let left_min = if s == 3 { 4 } else { s };
                format!("{} {op} {}", wrap(l, left_min), wrap(r, s + 1))
            }
            Gen::If(c, t, e) => format!("{} ? {} : {}", wrap(c, 1), t.render(), wrap(e, 1)),
        }
    }

    // BT.CPP writes `a < b` as "not `a >= b`"; the reference does the same.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn eval(&self) -> Option<Num> {
        Some(match self {
            Gen::Int(i) => Num::I(*i),
            Gen::Real(r) => Num::R(*r),
            Gen::Bool(b) => Num::R(if *b { 1.0 } else { 0.0 }),
            Gen::Var(v) => Num::I(VARS.iter().find(|(n, _)| n == v)?.1),
            Gen::Neg(g) => Num::R(-g.eval()?.real()),
            Gen::Not(g) => Num::R(if g.eval()?.real() != 0.0 { 0.0 } else { 1.0 }),
            Gen::If(c, t, e) => {
                if c.eval()?.real() != 0.0 {
                    t.eval()?
                } else {
                    e.eval()?
                }
            }
            Gen::Bin(op, l, r) => {
                let (l, r) = (l.eval()?, r.eval()?);
                let (x, y) = (l.real(), r.real());
                let flag = |b: bool| Num::R(if b { 1.0 } else { 0.0 });
                let eps = f32::EPSILON as f64;
                match *op {
                    "+" => Num::R(x + y),
                    "-" => Num::R(x - y),
                    "*" => Num::R(x * y),
                    "/" => Num::R(x / y),
                    "==" => flag((x - y).abs() <= eps),
                    "!=" => flag((x - y).abs() > eps || (x - y).is_nan()),
                    "<" => flag(!(x >= y)),
                    "<=" => flag(!(x > y)),
                    ">" => flag(!(x <= y)),
                    ">=" => flag(!(x < y)),
                    // Both sides are cast before combining: no short-circuit.
                    "&&" => {
                        let (l, r) = (l.truth()?, r.truth()?);
                        flag(l && r)
                    }
                    "||" => {
                        let (l, r) = (l.truth()?, r.truth()?);
                        flag(l || r)
                    }
                    "&" => Num::R((l.whole()? & r.whole()?) as f64),
                    "|" => Num::R((l.whole()? | r.whole()?) as f64),
                    _ => Num::R((l.whole()? ^ r.whole()?) as f64),
                }
            }
        })
    }
}

fn gen_strategy() -> impl Strategy<Value = Gen> {
    let leaf = prop_oneof![
        (0i64..20).prop_map(Gen::Int),
        prop_oneof![Just(0.5), Just(2.0), Just(1.25), Just(3.0)].prop_map(Gen::Real),
        any::<bool>().prop_map(Gen::Bool),
        prop_oneof![Just("a"), Just("b"), Just("c")].prop_map(Gen::Var),
    ];
    let ops = [
        "+", "-", "*", "/", "==", "!=", "<", "<=", ">", ">=", "&&", "||", "&", "|", "^",
    ];
    leaf.prop_recursive(5, 48, 3, move |inner| {
        prop_oneof![
            inner.clone().prop_map(|g| Gen::Neg(Box::new(g))),
            inner.clone().prop_map(|g| Gen::Not(Box::new(g))),
            (
                proptest::sample::select(ops.to_vec()),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, l, r)| Gen::Bin(op, Box::new(l), Box::new(r))),
            (inner.clone(), inner.clone(), inner).prop_map(|(c, t, e)| Gen::If(
                Box::new(c),
                Box::new(t),
                Box::new(e)
            )),
        ]
    })
}

proptest! {
    // A fixed seed: every run (CI included) tries the same cases.
    #![proptest_config(ProptestConfig {
        cases: 512,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261223),
        ..ProptestConfig::default()
    })]

    #[test]
    fn parse_never_panics_on_any_string(source in "\\PC{0,64}") {
        exercise(&source);
    }

    #[test]
    fn parse_never_panics_on_operator_soup(source in "[-+*/=!<>&|^~?:;() .'0-9xeab@_]{0,48}") {
        exercise(&source);
    }

    #[test]
    fn parse_never_panics_on_mutated_scripts(
        index in 0..VALID_SCRIPTS.len(),
        edits in proptest::collection::vec(edit_strategy(), 1..6),
    ) {
        exercise(&apply(VALID_SCRIPTS[index], &edits));
    }

    #[test]
    fn arithmetic_and_logic_match_the_reference(expr in gen_strategy()) {
        let source = expr.render();
        let script = Script::parse(&source).map_err(|e| TestCaseError::fail(format!("{source}: {e}")))?;
        let mut env = Env::default();
        for (name, value) in VARS {
            env.vars.insert(name.into(), Value::Int(value));
        }
        let got = script.eval(&mut env);
        match (expr.eval(), got) {
            (Some(Num::I(want)), Ok(got)) => prop_assert_eq!(got, Value::Int(want), "{}", source),
            (Some(Num::R(want)), Ok(Value::Double(got))) => prop_assert!(
                want.to_bits() == got.to_bits() || (want.is_nan() && got.is_nan()),
                "{}: want {}, got {}", source, want, got
            ),
            (None, Err(_)) => {}
            (want, got) => prop_assert!(false, "{}: want {:?}, got {:?}", source, want, got),
        }
    }
}
