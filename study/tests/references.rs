//! The travel-matched references in a comparison: `h2-matched` and `lqg-matched` rows at the
//! uncontrolled travel, and the Pareto study beside it; `h2-smooth` held to the chatter cap.
use hisrl_study::compare::{compare, CompareSpec};
use hisrl_study::factory::{ControllerName, SMOOTH_CAP};
use hisrl_study::held_out::HeldOutRoads;
use hisrl_study::pareto::{pareto, CHATTER_PENALTIES, SKYHOOK_GAINS, TRAVEL_FACTORS, TYRE_FACTORS};

fn spec(env: &str, controllers: &str, episodes: usize) -> CompareSpec {
    CompareSpec {
        env: Some(env.into()),
        set: Vec::new(),
        allow_env_mismatch: false,
        controllers: ControllerName::parse_list(controllers).unwrap(),
        roads: HeldOutRoads::test(episodes).unwrap(),
        scenarios: false,
        record: false,
        pareto: true,
        ideal: false,
    }
}

#[test]
fn h2_at_matched_travel_beats_the_best_skyhook_and_its_front_the_lqr_on_the_his_and_the_passive_car(
) {
    for env in ["HisClassic-Active-v0", "Passive-Active-v0"] {
        let s = spec(env, "skyhook,lqr,h2-matched,lqg-matched", 4);
        let report = compare(&s).unwrap();
        let change = |c: &str, k: &str| report.change_vs_uncontrolled[c][k].mean;
        let front = pareto(&s, &report)
            .unwrap()
            .expect("an active env has a front");
        let skyhook = &front.fronts[TYRE_FACTORS.len()].points;
        let best_skyhook = skyhook
            .iter()
            .map(|p| p.rms_acc_w)
            .fold(f64::INFINITY, f64::min);
        for label in ["h2-matched (oracle)", "lqg-matched"] {
            assert!(
                report.order.contains(&label.to_string()),
                "{:?}",
                report.order
            );
            // travel matched on validation roads: within the matching tolerance ±10 % on the test roads
            for k in ["rms_travel_l", "rms_travel_r"] {
                let c = change(label, k);
                assert!(c.abs() <= 0.10, "{env} {label} {k}: {c}");
            }
            assert!(
                change(label, "rms_tyre_dyn") <= 0.10,
                "{env} {label} tyre load"
            );
            let mean = report.controllers[label]["rms_acc_w"].mean;
            assert!(
                mean < best_skyhook,
                "{env} {label}: {mean} vs skyhook {best_skyhook}"
            );
        }
        // the LQR, designed for its own weights, rides on more travel and tyre load: the h2
        // front beats it where it has no more of either
        let lqr = |k: &str| report.controllers["lqr (oracle)"][k].mean;
        let lqr_travel = 0.5 * (lqr("rms_travel_l") + lqr("rms_travel_r"));
        let beaten = front.fronts[..TYRE_FACTORS.len()]
            .iter()
            .flat_map(|f| &f.points)
            .any(|p| {
                p.rms_travel <= lqr_travel
                    && p.rms_tyre_dyn <= lqr("rms_tyre_dyn")
                    && p.rms_acc_w < lqr("rms_acc_w")
            });
        assert!(
            beaten,
            "{env}: no h2 point at the LQR's travel and tyre load beats it"
        );
        assert_eq!(front.fronts.len(), TYRE_FACTORS.len() + 2);
        for f in &front.fronts[..TYRE_FACTORS.len()] {
            assert_eq!(f.points.len(), TRAVEL_FACTORS.len());
            assert!(f.points.iter().all(|p| p.predicted.is_some()));
        }
        assert_eq!(skyhook.len(), SKYHOOK_GAINS.len());
        assert_eq!(front.controllers.len(), report.order.len());
        assert!(front.tuned_on.contains("validation"), "{}", front.tuned_on);
        // the front's travel falls as its travel penalty rises
        let f = &front.fronts[1].points;
        assert!(f.first().unwrap().rms_travel > f.last().unwrap().rms_travel);
        // the chatter front: the force above 20 Hz falls as its penalty rises, comfort pays
        let c = &front.fronts[TYRE_FACTORS.len() + 1].points;
        assert_eq!(c.len(), CHATTER_PENALTIES.len());
        let (soft, stiff) = (c.first().unwrap(), c.last().unwrap());
        assert!(
            stiff.rms_force_hf < 0.5 * soft.rms_force_hf,
            "{env}: {} vs {} N",
            stiff.rms_force_hf,
            soft.rms_force_hf
        );
        assert!(stiff.rms_acc_w > soft.rms_acc_w, "{env}");
    }
}

#[test]
fn a_semi_active_env_skips_the_references_and_has_no_front() {
    let s = spec("HisPaper-SemiActive-v0", "h2,lqg", 1);
    let report = compare(&s).unwrap();
    assert_eq!(report.order, ["uncontrolled"]);
    assert!(report.notes.iter().any(|n| n.contains("skipping h2")));
    assert!(pareto(&s, &report).unwrap().is_none());
}

#[test]
fn h2_smooth_holds_the_force_above_20_hz_to_the_cap_on_the_realistic_plant_at_matched_travel() {
    let mut s = spec("HisClassic-Realistic-v0", "h2-matched,h2-smooth", 3);
    s.pareto = false;
    let report = compare(&s).unwrap();
    let mean = |c: &str, k: &str| report.controllers[c][k].mean;
    let change = |c: &str, k: &str| report.change_vs_uncontrolled[c][k].mean;
    let (sharp, smooth) = ("h2-matched (oracle)", "h2-smooth (oracle)");
    // the cap is met on the design model; on the plant the tyre's footprint adds a third: 43 N
    // on these roads, 30 N with a point contact (the oracle estimates the road it feels through
    // the footprint's rational fit, `docs/evaluation.md#h2-and-lqg`), so 1.5× the cap
    assert!(
        mean(smooth, "rms_force_hf") <= 1.5 * SMOOTH_CAP,
        "{}",
        mean(smooth, "rms_force_hf")
    );
    assert!(mean(sharp, "rms_force_hf") > 3.0 * SMOOTH_CAP);
    for k in ["rms_travel_l", "rms_travel_r"] {
        assert!(
            change(smooth, k).abs() <= 0.10,
            "{k}: {}",
            change(smooth, k)
        );
    }
    // smoothness costs comfort, but the smooth design still beats the uncontrolled HIS
    assert!(change(smooth, "rms_acc_w") < 0.0);
    assert!(mean(smooth, "rms_acc_w") > mean(sharp, "rms_acc_w"));
}
