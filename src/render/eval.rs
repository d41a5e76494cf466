//! The table `hisrl eval` prints for an [`EvalReport`].
use hisrl_envs::metrics::Metric;
use hisrl_study::compare::KEY_METRICS;
use hisrl_study::eval::EvalReport;

/// The actuator's chatter, shown after the first six key metrics: the force above 20 Hz and
/// the CAPS smoothness score of the commanded action.
const CHATTER_METRICS: [Metric; 2] = [Metric::RmsForceHf, Metric::Smoothness];

/// The markdown table: the policy, the uncontrolled suspension and the paired change, then the
/// policy's return and its score against the reward's LQ optima.
pub fn table(r: &EvalReport) -> String {
    let set = serde_json::to_value(r.roads.set)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    let mut s = format!(
        "{set} set roads, seeds {}..{}\n\n| metric | policy | uncontrolled | change [paired 95 % CI] |\n|---|---|---|---|\n",
        r.roads.first_seed, r.roads.last_seed
    );
    for k in KEY_METRICS[..6].iter().chain(&CHATTER_METRICS) {
        if let (Some(m), Some(p)) = (r.metrics.get(k), r.uncontrolled.get(k)) {
            // no change against an uncontrolled suspension that does not act (its chatter is 0)
            let change = r.change_vs_uncontrolled.get(k).map_or("–".into(), |c| {
                format!(
                    "{:+.1} % [{:+.1}, {:+.1}]",
                    100.0 * c.mean,
                    100.0 * c.ci95[0],
                    100.0 * c.ci95[1]
                )
            });
            s += &format!(
                "| `{k}` | {:.4} [{:.4}, {:.4}] | {:.4} | {change} |\n",
                m.mean, m.ci95[0], m.ci95[1], p.mean,
            );
        }
    }
    if let (Some(ret), Some(cost)) = (&r.episode_return, r.uncontrolled.get(&Metric::EpisodeCost)) {
        s += &format!(
            "| return | {:.1} [{:.1}, {:.1}] | {:.1} | |\n",
            ret.mean, ret.ci95[0], ret.ci95[1], -cost.mean
        );
    }
    for (reference, score) in &r.score {
        s += &format!(
            "| score vs `{reference}` | {:.3} [{:.3}, {:.3}] | 0 | |\n",
            score.mean, score.ci95[0], score.ci95[1]
        );
    }
    let n = |who: &str| r.early_terminations[who].values().sum::<usize>();
    s += &format!(
        "| early terminations | {}/{} | {}/{} | |\n",
        n("policy"),
        r.episodes,
        n("uncontrolled"),
        r.episodes
    );
    s
}
