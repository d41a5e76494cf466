//! The step `Info` as Python: one dict per environment (numbers as Python `float`/`int`/`bool`,
//! pairs and corners as small NumPy arrays), or the batched dict of a vector env in
//! Gymnasium's layout — every key an array over environments with its `_key` mask, nested
//! dicts batched the same way — so that it equals what `gymnasium.vector.SyncVectorEnv`
//! builds from the single-env dicts. The end-of-episode summary goes under `episode_metrics`,
//! leaving `episode` to Gymnasium's `RecordEpisodeStatistics` (and SB3's `Monitor`).
use hisrl_envs::corners::PerCorner;
use hisrl_envs::env::{EpisodeSummary, Info};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The info key of the end-of-episode summary `{r, l, metrics}` (`_episode_metrics` its mask
/// in a batched info).
const EPISODE_KEY: &str = "episode_metrics";

/// The episode metrics as `(name, value)`, leaving out those a layout does not have.
fn metric_values(summary: &EpisodeSummary) -> Vec<(String, f64)> {
    let value = serde_json::to_value(&summary.metrics).unwrap_or_default();
    value
        .as_object()
        .map(|m| {
            m.iter()
                .filter_map(|(k, v)| v.as_f64().map(|x| (k.clone(), x)))
                .collect()
        })
        .unwrap_or_default()
}

/// One environment's info dict.
pub fn single<'py>(py: Python<'py>, info: &Info) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("acc_w", info.acc_w)?;
    d.set_item("roll_acc_w", info.roll_acc_w)?;
    if info.travel.len() == 4 {
        d.set_item("pitch_acc_w", info.pitch_acc_w)?;
    }
    d.set_item("travel", PyArray1::from_slice(py, &info.travel))?;
    d.set_item("tyre_load", PyArray1::from_slice(py, &info.tyre_load))?;
    d.set_item("contact", PyArray1::from_slice(py, &info.contact))?;
    d.set_item("cavitated_nodes", info.cavitated_nodes)?;
    d.set_item(
        "corner_pressure",
        PyArray1::from_slice(py, &info.corner_pressure),
    )?;
    d.set_item("force", PyArray1::from_slice(py, &info.force))?;
    d.set_item("action_clipped", info.action_clipped)?;
    if let Some(reason) = info.reason {
        d.set_item("reason", reason)?;
    }
    if let Some(summary) = &info.episode {
        let e = PyDict::new(py);
        e.set_item("r", summary.episode_return)?;
        e.set_item("l", summary.length)?;
        let m = PyDict::new(py);
        for (k, v) in metric_values(summary) {
            m.set_item(k, v)?;
        }
        e.set_item("metrics", m)?;
        d.set_item(EPISODE_KEY, e)?;
    }
    Ok(d)
}

/// `f` of each environment's info where `present`, the default (zeros, false) elsewhere.
fn column<T: Default>(infos: &[Info], present: &[bool], f: impl Fn(&Info) -> T) -> Vec<T> {
    infos
        .iter()
        .zip(present)
        .map(|(i, &p)| if p { f(i) } else { T::default() })
        .collect()
}

/// Sets `key` to `values` over environments and `_key` to `mask`.
fn put<'py, T: numpy::Element + Copy>(
    d: &Bound<'py, PyDict>,
    key: &str,
    values: Vec<T>,
    mask: &[bool],
) -> PyResult<()> {
    let py = d.py();
    d.set_item(key, PyArray1::from_vec(py, values))?;
    d.set_item(format!("_{key}"), PyArray1::from_slice(py, mask))
}

/// Sets `key` to the `[n × W]` rows (`W` the widest: an absent environment's row is zeros) and
/// `_key` to `mask`.
fn put_rows<'py, T: numpy::Element + Copy + Default, const N: usize>(
    d: &Bound<'py, PyDict>,
    key: &str,
    rows: Vec<PerCorner<T, N>>,
    mask: &[bool],
) -> PyResult<()> {
    let py = d.py();
    let width = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let rows: Vec<Vec<T>> = rows
        .iter()
        .map(|r| {
            let mut row = r.to_vec();
            row.resize(width, T::default());
            row
        })
        .collect();
    let array = PyArray2::from_vec2(py, &rows).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!("batched info `{key}`: {e}"))
    })?;
    d.set_item(key, array)?;
    d.set_item(format!("_{key}"), PyArray1::from_slice(py, mask))
}

/// The batched info of the environments where `present` is true (the others get zeros, or
/// `None` for text, and a false mask), as `SyncVectorEnv` would batch them.
pub fn batched<'py>(
    py: Python<'py>,
    infos: &[Info],
    present: &[bool],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    if !present.iter().any(|&p| p) {
        return Ok(d);
    }
    put(&d, "acc_w", column(infos, present, |i| i.acc_w), present)?;
    put(
        &d,
        "roll_acc_w",
        column(infos, present, |i| i.roll_acc_w),
        present,
    )?;
    // the full car's pitch, as its single-env dicts carry it
    if infos.iter().any(|i| i.travel.len() == 4) {
        let pitch = column(infos, present, |i| i.pitch_acc_w);
        put(&d, "pitch_acc_w", pitch, present)?;
    }
    put_rows(&d, "travel", column(infos, present, |i| i.travel), present)?;
    put_rows(
        &d,
        "tyre_load",
        column(infos, present, |i| i.tyre_load),
        present,
    )?;
    put_rows(
        &d,
        "contact",
        column(infos, present, |i| i.contact),
        present,
    )?;
    let cavitated = column(infos, present, |i| i.cavitated_nodes as i64);
    put(&d, "cavitated_nodes", cavitated, present)?;
    let corner = column(infos, present, |i| i.corner_pressure);
    put_rows(&d, "corner_pressure", corner, present)?;
    put_rows(&d, "force", column(infos, present, |i| i.force), present)?;
    let clipped = column(infos, present, |i| i.action_clipped);
    put(&d, "action_clipped", clipped, present)?;
    // text and the episode summary only where an episode ended
    let reason_mask: Vec<bool> = infos
        .iter()
        .zip(present)
        .map(|(i, &p)| p && i.reason.is_some())
        .collect();
    if reason_mask.iter().any(|&m| m) {
        let reasons: Vec<Option<&str>> = infos
            .iter()
            .zip(&reason_mask)
            .map(|(i, &m)| if m { i.reason } else { None })
            .collect();
        let numpy = py.import("numpy")?;
        let array = numpy.call_method1("array", (reasons, "object"))?;
        d.set_item("reason", array)?;
        d.set_item("_reason", PyArray1::from_slice(py, &reason_mask))?;
    }
    let ended: Vec<bool> = infos
        .iter()
        .zip(present)
        .map(|(i, &p)| p && i.episode.is_some())
        .collect();
    if ended.iter().any(|&m| m) {
        let e = PyDict::new(py);
        let summaries: Vec<Option<&EpisodeSummary>> = infos
            .iter()
            .zip(&ended)
            .map(|(i, &m)| if m { i.episode.as_ref() } else { None })
            .collect();
        let r = summaries
            .iter()
            .map(|s| s.map_or(0.0, |s| s.episode_return))
            .collect();
        put(&e, "r", r, &ended)?;
        let l: Vec<i64> = summaries
            .iter()
            .map(|s| s.map_or(0, |s| s.length as i64))
            .collect();
        put(&e, "l", l, &ended)?;
        // metric names in the order of the first summary; a metric one layout lacks is absent there
        let per_env: Vec<Vec<(String, f64)>> = summaries
            .iter()
            .map(|s| s.map(metric_values).unwrap_or_default())
            .collect();
        let m = PyDict::new(py);
        let mut names: Vec<String> = Vec::new();
        for row in &per_env {
            for (k, _) in row {
                if !names.contains(k) {
                    names.push(k.clone());
                }
            }
        }
        for name in names {
            let mut mask = vec![false; infos.len()];
            let mut values = vec![0.0; infos.len()];
            for (j, row) in per_env.iter().enumerate() {
                if let Some((_, v)) = row.iter().find(|(k, _)| *k == name) {
                    mask[j] = true;
                    values[j] = *v;
                }
            }
            put(&m, &name, values, &mask)?;
        }
        e.set_item("metrics", m)?;
        e.set_item("_metrics", PyArray1::from_slice(py, &ended))?;
        d.set_item(EPISODE_KEY, e)?;
        d.set_item(format!("_{EPISODE_KEY}"), PyArray1::from_slice(py, &ended))?;
    }
    Ok(d)
}
