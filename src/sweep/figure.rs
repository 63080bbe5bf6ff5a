//! The sweep's figure: the final RMS error against the first value column.

use std::path::Path;

use serde_json::Value;

use super::record::{cell, CaseRecord, Merged};
use crate::report::plots::{self, Figure, Legend, Panel, Series};

/// The sweep's figure: the final RMS error (log scale) against the first value column, one curve
/// per combination of the other columns' values (per value of the second when there are two).
/// A numeric first column is a numeric axis; any other is categorical, in the order its values
/// first appear. Cases without a final error (diverged, failed) or without a value of the first
/// column (explicit cases that keep the base's) are left out and counted in the title.
pub fn figure(m: &Merged) -> Figure {
    let x_key = m.columns.first().cloned();
    fn value_of<'r>(x_key: Option<&String>, r: &'r CaseRecord) -> Option<&'r Value> {
        x_key.and_then(|k| r.values.get(k))
    }
    let x_of = |r| value_of(x_key.as_ref(), r);
    let numeric = m.rows.iter().all(|r| x_of(r).is_none_or(Value::is_number))
        && m.rows.iter().any(|r| x_of(r).is_some());
    let mut ticks: Vec<String> = Vec::new();
    let mut x_position = |r: &CaseRecord| -> f64 {
        match (x_key.as_ref(), value_of(x_key.as_ref(), r)) {
            (None, _) => r.id as f64,
            (Some(_), Some(v)) if numeric => v.as_f64().unwrap_or(f64::NAN),
            (Some(_), _) => {
                let v = value_of(x_key.as_ref(), r);
                let name = cell(v);
                let name = if name.is_empty() {
                    "(base)".into()
                } else {
                    short(&name)
                };
                match ticks.iter().position(|t| *t == name) {
                    Some(i) => i as f64,
                    None => {
                        ticks.push(name);
                        (ticks.len() - 1) as f64
                    }
                }
            }
        }
    };
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let (mut no_error, mut no_x) = (0, 0);
    for r in &m.rows {
        if x_key.is_some() && x_of(r).is_none() {
            no_x += 1; // an explicit case that keeps the base's value
            continue;
        }
        let Some(y) = r.final_rms_error else {
            no_error += 1;
            continue;
        };
        let x = x_position(r);
        let label: Vec<String> = m
            .columns
            .iter()
            .skip(1)
            .filter_map(|c| {
                r.values
                    .get(c)
                    .map(|v| format!("{c} = {}", short(&cell(Some(v)))))
            })
            .collect();
        let label = label.join(", ");
        match curves.iter_mut().find(|(l, _)| *l == label) {
            Some((_, points)) => points.push((x, y)),
            None => curves.push((label, vec![(x, y)])),
        }
    }
    for (_, points) in &mut curves {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let palette = plots::palette();
    let series = curves
        .into_iter()
        .enumerate()
        .map(|(n, (label, points))| Series {
            label,
            color: palette[n % palette.len()],
            points,
            markers: true,
            width: 2,
        })
        .collect();
    let mut title = format!("Sweep of {} cases: final RMS error", m.cases);
    if no_error > 0 {
        title.push_str(&format!("; {no_error} without one (diverged or failed)"));
    }
    if no_x > 0 {
        title.push_str(&format!("; {no_x} without a value of the x axis"));
    }
    Figure {
        name: "sweep".into(),
        title,
        x_label: x_key.unwrap_or_else(|| "case id".into()),
        x_ticks: if numeric { Vec::new() } else { ticks },
        panels: vec![Panel {
            caption: String::new(),
            y_label: "final RMS error [rad] (log scale)".into(),
            log_y: true,
            legend: Legend::UpperRight,
            series,
        }],
    }
}

/// A value for a tick or legend: a path by its file name.
fn short(s: &str) -> String {
    if s.contains('/') {
        Path::new(s)
            .file_name()
            .map_or_else(|| s.to_string(), |n| n.to_string_lossy().into_owned())
    } else {
        s.to_string()
    }
}
