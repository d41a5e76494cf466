//! The robustness grid on a small grid: its cells are paired (the same road seeds), its nominal
//! cell is `compare`'s figure to the bit, a perturbation changes the plant it names and only
//! that, results do not depend on the thread count, and bad input is refused by name.
use hisrl_envs::env::{make, Env};
use hisrl_envs::policy::{initial_layers, InitScheme, PolicyFile};
use hisrl_envs::roads::Iso8608Class;
use hisrl_study::compare::{compare, CompareSpec};
use hisrl_study::factory::ControllerName;
use hisrl_study::grid::{grid, perturbations_named, GridCell, GridReport, GridSpec};
use hisrl_study::held_out::HeldOutRoads;

const ID: &str = "HisClassic-Active-v0";

/// Two roads, class C and D at 15 m/s, and the perturbations `which`.
fn small(id: &str, controllers: &str, which: &str) -> GridSpec {
    let mut spec = GridSpec::full(
        Some(id.into()),
        ControllerName::parse_list(controllers).unwrap(),
        2,
    )
    .unwrap();
    spec.speeds = vec![15.0];
    spec.classes = vec![Iso8608Class::C, Iso8608Class::D];
    spec.perturbations = perturbations_named(which).unwrap();
    spec
}

/// The grid of `spec`, or its error message.
fn run(spec: &GridSpec) -> Result<GridReport, String> {
    grid(spec, &|_, _| {}).map_err(|e| e.to_string())
}

fn acc_w(cell: &GridCell, label: &str) -> f64 {
    cell.controllers[label]["rms_acc_w"].mean
}

#[test]
fn a_small_grid_has_paired_cells_and_perturbations_change_only_what_they_name() {
    let r = run(&small(
        ID,
        "uncontrolled,skyhook,untrained",
        "payload,noise",
    ))
    .unwrap();
    // C and D at 15 m/s (C is the nominal), then the two perturbations
    assert_eq!(r.cells.len(), 4);
    assert_eq!(r.order, ["uncontrolled", "skyhook", "untrained"]);
    for c in &r.cells {
        assert_eq!(c.seeds, r.seeds, "every cell runs the same roads");
        for l in ["skyhook", "untrained"] {
            for m in ["rms_acc_w", "rms_travel_l", "rms_travel_r", "rms_tyre_dyn"] {
                assert!(c.change_vs_uncontrolled[l].contains_key(m), "{l} {m}");
            }
        }
    }
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["cells"].as_array().unwrap().len(), 4);
    assert_eq!(json["perturbations"][0]["perturbation"]["added_mass"], 75.0);

    let nominal = r.cell(Iso8608Class::C, 15.0).unwrap();
    let payload = r.perturbed("payload +2 passengers").unwrap();
    let noise = r.perturbed("sensor noise").unwrap();
    assert!(payload
        .changed
        .iter()
        .any(|c| c.starts_with("vehicle.body_mass")));
    // a heavier body: the plant changed, so the uncontrolled car itself rides otherwise
    let (a, b) = (
        acc_w(nominal, "uncontrolled"),
        acc_w(payload, "uncontrolled"),
    );
    assert!((b / a - 1.0).abs() > 0.01, "{a} vs {b}");
    // sensor noise leaves the plant alone, but the controllers see it: the network all of
    // it, skyhook the roll rate through the gyro's band limit
    assert_eq!(
        acc_w(noise, "uncontrolled").to_bits(),
        acc_w(nominal, "uncontrolled").to_bits()
    );
    for l in ["skyhook", "untrained"] {
        assert_ne!(acc_w(noise, l), acc_w(nominal, l), "{l}");
    }
}

#[test]
fn the_nominal_cell_is_compares_figure_and_the_thread_count_changes_nothing() {
    let mut spec = small(ID, "uncontrolled,lqr", "lag-20ms");
    spec.classes = vec![Iso8608Class::C];
    spec.threads = Some(1);
    let one = run(&spec).unwrap();
    spec.threads = Some(2);
    let two = run(&spec).unwrap();
    assert_eq!(
        serde_json::to_string(&one).unwrap(),
        serde_json::to_string(&two).unwrap()
    );
    let c = compare(&CompareSpec {
        env: Some(ID.into()),
        set: Vec::new(),
        allow_env_mismatch: false,
        controllers: ControllerName::parse_list("uncontrolled,lqr").unwrap(),
        roads: HeldOutRoads::test(2).unwrap(),
        scenarios: false,
        record: false,
        pareto: false,
        ideal: false,
    })
    .unwrap();
    let nominal = one.cell(Iso8608Class::C, 15.0).unwrap();
    assert_eq!(
        nominal.change_vs_uncontrolled["lqr (oracle)"],
        c.change_vs_uncontrolled["lqr (oracle)"]
    );
    // the lag reaches the actuator: the same LQR does worse through it
    let lag = one.perturbed("lag 20 ms").unwrap();
    assert!(
        lag.change_vs_uncontrolled["lqr (oracle)"]["rms_acc_w"].mean
            > nominal.change_vs_uncontrolled["lqr (oracle)"]["rms_acc_w"].mean
    );
}

#[test]
fn fluid_temperature_on_the_passive_car_changes_nothing_and_says_so() {
    let mut spec = small(
        "Passive-Active-v0",
        "uncontrolled,passive-car",
        "fluid-cold",
    );
    spec.classes = vec![Iso8608Class::C];
    let r = run(&spec).unwrap();
    let cold = r.perturbed("fluid -20 °C").unwrap();
    assert!(cold.changed.is_empty());
    let nominal = r.cell(Iso8608Class::C, 15.0).unwrap();
    assert_eq!(
        acc_w(cold, "uncontrolled").to_bits(),
        acc_w(nominal, "uncontrolled").to_bits()
    );
    let notes = r.notes.join("\n");
    assert!(notes.contains("no HIS fluid"), "{notes}");
    assert!(notes.contains("skipping passive-car"), "{notes}");
}

#[test]
fn bad_input_is_refused_by_name() {
    let e = |spec: &GridSpec| run(spec).unwrap_err();
    let mut spec = small(ID, "uncontrolled", "none");
    spec.speeds = vec![];
    assert!(e(&spec).contains("--speeds"));
    spec.speeds = vec![70.0];
    assert!(e(&spec).contains("--speeds"));
    spec.speeds = vec![15.0];
    spec.classes = vec![];
    assert!(e(&spec).contains("--classes"));
    spec.classes = vec![Iso8608Class::C, Iso8608Class::C];
    assert!(e(&spec).contains("--classes") && e(&spec).contains("more than once"));
    spec.classes = vec![Iso8608Class::C];
    spec.speeds = vec![15.0, 15.0];
    assert!(e(&spec).contains("--speeds") && e(&spec).contains("more than once"));
    spec.speeds = vec![15.0];
    spec.threads = Some(0);
    assert!(e(&spec).contains("--threads"));
    spec.threads = None;
    spec.env = Some("NoSuch-v0".into());
    assert!(e(&spec).contains("NoSuch-v0"));
    let p = perturbations_named("payload,warp").unwrap_err().to_string();
    assert!(
        p.contains("--perturbations") && p.contains("fluid-cold"),
        "{p}"
    );
    let g = GridSpec::full(None, vec![], 0).unwrap_err().to_string();
    assert!(g.contains("--episodes"), "{g}");
    // a policy runs on its own env: another --env is refused, naming the flag
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("passive.json");
    let env = make("Passive-Active-v0", &[]).unwrap();
    let (d, a) = (env.observation_space().dim(), env.action_space().dim());
    let mut f = PolicyFile::zeros("Passive-Active-v0", &env.config_hash(), d, a, &[]);
    f.layers = initial_layers(&[d, 8, 4], 1, InitScheme::Glorot, 0.1);
    f.observation = env.observation_names().to_vec();
    f.env = Some(env.pinned(&[]));
    f.save(&path).unwrap();
    let mut spec = small(ID, "uncontrolled", "none");
    spec.controllers.push(ControllerName::Policy(path));
    let m = e(&spec);
    assert!(
        m.contains("--env") && m.contains("Passive-Active-v0"),
        "{m}"
    );
}

#[test]
fn the_full_cars_grid_loads_both_axles_and_skips_the_half_cars_references() {
    let r = run(&small(
        "FullCar-HisClassic-Active-v0",
        "uncontrolled,skyhook,lqr,h2,passive-car",
        "payload,noise",
    ))
    .unwrap();
    // h2 and the passive car are the half car's: skipped with a note; skyhook and the full
    // car's own lqr run
    assert_eq!(r.order, ["uncontrolled", "skyhook", "lqr (oracle)"]);
    for skipped in ["h2", "passive-car"] {
        assert!(
            r.notes
                .iter()
                .any(|n| n.starts_with(&format!("skipping {skipped}"))),
            "{:?}",
            r.notes
        );
    }
    // the payload of both axles' planes: 2 × 75 kg and 2 × 9.3 kg·m² on 1150 kg, 330.5 kg·m²
    let payload = r.perturbed("payload +2 passengers").unwrap();
    assert_eq!(
        payload.changed,
        [
            "vehicle.body_mass: 1150 → 1300",
            "vehicle.roll_inertia: 330.5 → 349.1"
        ]
    );
    // no noise model on the full car: the cell is nominal, and a note says why
    let noise = r.perturbed("sensor noise").unwrap();
    assert!(noise.changed.is_empty());
    assert!(r.notes.iter().any(|n| n.contains("no sensor-noise model")));
}
