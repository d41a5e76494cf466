//! The files of `hisrl simulate`: `trajectory.csv`, the PNG charts and the summary in words of
//! one run, of the half car or the full car.
use hisrl_envs::metrics::Metrics;
use hisrl_envs::runner::FullCarRow;
use hisrl_envs::scenario::{Scenario, Trajectory, TrajectoryRow};

use crate::plot::{Chart, Series};

/// Writes the rows of `trajectory.csv` to `w`: one row per control step, SI units, pressures
/// in Pa absolute (one column per node of `nodes`).
pub fn write_trajectory<W: std::io::Write>(
    w: &mut csv::Writer<W>,
    traj: &Trajectory,
    nodes: &[String],
) -> Result<(), csv::Error> {
    let mut header: Vec<String> = [
        "t",
        "x_s",
        "theta",
        "x_ul",
        "x_ur",
        "x_gl",
        "x_gr",
        "acc_s",
        "acc_theta",
        "s_l",
        "s_r",
        "tyre_l",
        "tyre_r",
        "u_l",
        "u_r",
        "a_y",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(nodes.iter().map(|n| format!("p_{n}")));
    w.write_record(&header)?;
    for r in &traj.rows {
        let s = &r.signals;
        let mut rec = vec![
            r.t,
            r.heave[0],
            r.heave[1],
            r.heave[2],
            r.heave[3],
            s.road[0],
            s.road[1],
            s.acc_heave,
            s.acc_roll,
            s.travel[0],
            s.travel[1],
            s.tyre_load[0],
            s.tyre_load[1],
            s.force[0],
            s.force[1],
            s.lateral_acc,
        ];
        rec.extend(&s.pressure);
        w.write_record(rec.iter().map(|v| v.to_string()))?;
    }
    Ok(())
}

/// The PNG charts of one run: body, roll, wheels, travel, tyre loads, pressures.
pub fn charts(
    traj: &Trajectory,
    nodes: &[String],
    travel_limit: f64,
    static_load: [f64; 2],
    floor: Option<f64>,
    title: &dyn Fn(&str) -> String,
) -> Vec<(&'static str, Chart)> {
    let series = |f: &dyn Fn(&TrajectoryRow) -> f64| -> Vec<(f64, f64)> {
        traj.rows.iter().map(|r| (r.t, f(r))).collect()
    };
    let flat = |v: f64| {
        let (t0, t1) = (traj.rows[0].t, traj.rows[traj.rows.len() - 1].t);
        vec![(t0, v), (t1, v)]
    };
    let chart = |what: &str, y: &str, series: Vec<Series>| time_chart(title(what), y, series);
    let mut out = vec![
        (
            "body_heave.png",
            chart(
                "body heave",
                "body heave x_s from equilibrium [mm]",
                vec![Series::solid("x_s", series(&|r| 1e3 * r.heave[0]))],
            ),
        ),
        (
            "roll.png",
            chart(
                "body roll",
                "roll θ (+ right side up) [deg]",
                vec![Series::solid("θ", series(&|r| r.heave[1].to_degrees()))],
            ),
        ),
        (
            "body_acceleration.png",
            chart(
                "body heave acceleration",
                "ẍ_s [m/s²]",
                vec![Series::solid("ẍ_s", series(&|r| r.signals.acc_heave))],
            ),
        ),
        (
            "wheels.png",
            chart(
                "wheel heave and road input",
                "heave from equilibrium [mm]",
                vec![
                    Series::solid("left wheel x_ul", series(&|r| 1e3 * r.heave[2])),
                    Series::solid("right wheel x_ur", series(&|r| 1e3 * r.heave[3])),
                    Series::dashed("road left x_gl", series(&|r| 1e3 * r.signals.road[0])),
                    Series::dashed("road right x_gr", series(&|r| 1e3 * r.signals.road[1])),
                ],
            ),
        ),
        (
            "travel.png",
            chart(
                "suspension travel (+ = compression)",
                "strut compression [mm]",
                vec![
                    Series::solid("left s_l", series(&|r| 1e3 * r.signals.travel[0])),
                    Series::solid("right s_r", series(&|r| 1e3 * r.signals.travel[1])),
                    Series::dashed("stop (bump)", flat(1e3 * travel_limit)),
                    Series::dashed("stop (rebound)", flat(-1e3 * travel_limit)),
                ],
            ),
        ),
        (
            "tyre_loads.png",
            chart(
                "tyre loads (0 = wheel off the road)",
                "tyre load [kN]",
                vec![
                    Series::solid("left", series(&|r| 1e-3 * r.signals.tyre_load[0])),
                    Series::solid("right", series(&|r| 1e-3 * r.signals.tyre_load[1])),
                    Series::dashed("static load", flat(1e-3 * static_load[0])),
                ],
            ),
        ),
    ];
    if let Some(floor) = floor {
        let mut s: Vec<Series> = nodes
            .iter()
            .enumerate()
            .map(|(j, n)| Series::solid(n.clone(), series(&|r| 1e-5 * r.signals.pressure[j])))
            .collect();
        s.push(Series::dashed("cavitation floor", flat(1e-5 * floor)));
        out.push((
            "pressures.png",
            chart("node pressures", "absolute pressure [bar]", s),
        ));
    }
    out
}

/// A chart over time titled `title`, its y axis labelled `y`.
fn time_chart(title: String, y: &str, series: Vec<Series>) -> Chart {
    Chart {
        title,
        x_label: "time [s]".into(),
        y_label: y.into(),
        series,
        log_x: false,
        log_y: false,
    }
}

/// The full car's corners in column and legend order.
const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// Writes the full car's `trajectory.csv` to `w`: one row per control step, SI units — time,
/// body heave, roll and pitch, then per corner (fl, fr, rl, rr) wheel heave, road height,
/// strut travel, tyre load and active force, the body heave acceleration, and each node's
/// pressure [Pa absolute].
pub fn write_full_car_trajectory<W: std::io::Write>(
    w: &mut csv::Writer<W>,
    rows: &[FullCarRow],
) -> Result<(), csv::Error> {
    let mut header: Vec<String> = ["t", "z", "roll", "pitch"].map(String::from).to_vec();
    for what in ["wheel", "road", "travel", "tyre_load", "force"] {
        header.extend(CORNERS.map(|c| format!("{what}_{c}")));
    }
    header.push("acc_heave".into());
    let nodes = rows.first().map_or(0, |r| r.signals.pressure.len());
    header.extend((0..nodes).map(|j| format!("p_node{j}")));
    w.write_record(&header)?;
    for r in rows {
        let s = &r.signals;
        let mut row = vec![r.t, r.q[0], r.q[1], r.q[2]];
        row.extend(&r.q[3..7]);
        row.extend(s.road);
        row.extend(s.travel);
        row.extend(s.tyre_load);
        row.extend(s.force);
        row.push(s.acc_heave);
        row.extend(&s.pressure);
        w.write_record(row.iter().map(|v| v.to_string()))?;
    }
    Ok(())
}

/// The PNG charts of one full-car run: body heave, roll and pitch, the wheels, the travels and
/// each tyre's load over its static load `f0` [N].
pub fn full_car_charts(
    rows: &[FullCarRow],
    f0: &[f64; 4],
    title: &dyn Fn(&str) -> String,
) -> Vec<(&'static str, Chart)> {
    let series = |f: &dyn Fn(&FullCarRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.t, f(r))).collect()
    };
    let chart = |what: &str, y: &str, series: Vec<Series>| time_chart(title(what), y, series);
    let per_corner = |f: &dyn Fn(&FullCarRow, usize) -> f64| -> Vec<Series> {
        (0..4)
            .map(|i| Series::solid(CORNERS[i], series(&|r| f(r, i))))
            .collect()
    };
    vec![
        (
            "body_heave.png",
            chart(
                "body heave",
                "body heave z from equilibrium [mm]",
                vec![Series::solid("z", series(&|r| 1e3 * r.q[0]))],
            ),
        ),
        (
            "roll_pitch.png",
            chart(
                "body roll and pitch",
                "roll θ (+ right side up), pitch φ (+ nose up) [deg]",
                vec![
                    Series::solid("roll θ", series(&|r| r.q[1].to_degrees())),
                    Series::solid("pitch φ", series(&|r| r.q[2].to_degrees())),
                ],
            ),
        ),
        (
            "wheels.png",
            chart(
                "wheel heave",
                "wheel heave from equilibrium [mm]",
                per_corner(&|r, i| 1e3 * r.q[3 + i]),
            ),
        ),
        (
            "travel.png",
            chart(
                "strut travel",
                "strut compression s [mm]",
                per_corner(&|r, i| 1e3 * r.signals.travel[i]),
            ),
        ),
        (
            "tyre_load.png",
            chart(
                "tyre loads",
                "tyre load / static load [-] (0: off the road)",
                per_corner(&|r, i| r.signals.tyre_load[i] / f0[i]),
            ),
        ),
    ]
}

/// The run's peaks, accelerations, shares and pressures in words, one line each (`hisrl
/// simulate` without `--json`): `suspension` over `scenario` in `mode_name` physics.
pub fn summary_text(m: &Metrics, suspension: &str, scenario: &Scenario, mode_name: &str) -> String {
    let mut s = format!(
        "{} over {} at {} m/s ({mode_name} physics, {} s):\n",
        suspension,
        scenario.name(),
        scenario.speed(),
        scenario.duration()
    );
    s += &format!(
        "  peak body heave  {:8.4} m     peak roll   {:8.5} rad\n",
        m.peak_body, m.peak_roll
    );
    if let Some(pitch) = m.peak_pitch {
        s += &format!("  peak pitch       {pitch:8.5} rad\n");
    }
    s += &format!(
        "  peak wheel l / r {:8.4} / {:.4} m   max travel {:.4} m\n",
        m.peak_wheel_l, m.peak_wheel_r, m.max_travel
    );
    s += &format!(
        "  peak / rms acc   {:8.3} / {:.3} m/s²\n",
        m.peak_acc, m.rms_acc
    );
    s += &format!(
        "  contact loss     {:8.3}        cavitation  {:8.3} (share of time)\n",
        m.contact_loss_frac, m.cavitation_frac
    );
    if let (Some(hi), Some(lo)) = (m.peak_pressure, m.min_pressure) {
        s += &format!("  pressure range   {:8.0} .. {:.0} Pa abs\n", lo, hi);
    }
    s
}
