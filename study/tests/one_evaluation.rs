//! One held-out evaluation, inside the library: `evaluate` (what `hisrl eval` calls),
//! `compare` with the spec `hisrl train` builds for its final comparison
//! (`CompareSpec::for_policy`) and `compare` with another controller list are one `compare`
//! underneath, and report the same means and intervals for the same policy on the same roads
//! wherever the policy stands among the controllers. The doors themselves are tested from the
//! outside in `tests/one_evaluation.rs` (the binary's `train`, `eval` and `compare`, and the
//! trainer's log) and `python/tests/test_one_evaluation.py` (`hisrl.evaluate`).
use std::path::{Path, PathBuf};

use hisrl_study::compare::{compare, CompareSpec};
use hisrl_study::eval::{evaluate, EvalSpec};
use hisrl_study::factory::ControllerName;
use hisrl_study::held_out::HeldOutRoads;

fn shipped() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../checkpoints/ppo-default")
}

#[test]
fn compare_eval_and_the_final_compare_agree_to_the_bit() {
    // 8 roads: enough that two bootstrap seeds give two intervals (on 3 roads the 2 000
    // resamples' order statistics coincide whatever the seed, and the test could not fail)
    let roads = HeldOutRoads::test(8).unwrap();
    let eval = evaluate(&EvalSpec {
        checkpoint: shipped(),
        env: None,
        set: Vec::new(),
        allow_env_mismatch: false,
        roads,
    })
    .unwrap();
    let mut last = CompareSpec::for_policy(shipped(), 8).unwrap();
    (last.scenarios, last.record) = (false, false);
    let final_compare = compare(&last).unwrap();
    // the policy third here, second in `eval`, last in the final comparison
    let other = compare(&CompareSpec {
        env: None,
        set: Vec::new(),
        allow_env_mismatch: false,
        controllers: vec![ControllerName::Skyhook, ControllerName::Policy(shipped())],
        roads,
        scenarios: false,
        record: false,
        pareto: false,
        ideal: false,
    })
    .unwrap();
    let label = "policy:ppo-default";
    for r in [&final_compare, &other] {
        assert_eq!(r.controllers[label], eval.metrics, "{:?}", r.order);
        assert_eq!(r.controllers["uncontrolled"], eval.uncontrolled);
        assert_eq!(r.change_vs_uncontrolled[label], eval.change_vs_uncontrolled);
    }
    // and the intervals are real intervals around the mean
    let acc = &eval.change_vs_uncontrolled["rms_acc_w"];
    assert!(acc.ci95[0] < acc.mean && acc.mean < acc.ci95[1], "{acc:?}");
}

#[test]
fn two_policies_reported_under_one_name_are_refused() {
    let a = shipped().join("policy.json");
    let latest = std::fs::read_to_string(shipped().join("latest")).unwrap();
    let b = shipped().join(latest.trim()).join("policy.json");
    let e = compare(&CompareSpec {
        env: None,
        set: Vec::new(),
        allow_env_mismatch: false,
        controllers: vec![ControllerName::Policy(a), ControllerName::Policy(b)],
        roads: HeldOutRoads::test(1).unwrap(),
        scenarios: false,
        record: false,
        pareto: false,
        ideal: false,
    })
    .unwrap_err();
    assert!(e.to_string().contains("policy:policy"), "{e}");
}
