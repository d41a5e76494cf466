//! The files of `hisrl simulate`: `trajectory.csv` and the PNG charts of one run.
use hisrl_envs::scenario::{Trajectory, TrajectoryRow};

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
            s.acc_body,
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
    let chart = |what: &str, y: &str, series: Vec<Series>| Chart {
        title: title(what),
        x_label: "time [s]".into(),
        y_label: y.into(),
        series,
        log_x: false,
        log_y: false,
    };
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
                vec![Series::solid("ẍ_s", series(&|r| r.signals.acc_body))],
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
