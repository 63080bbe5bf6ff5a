//! What `mj_ilc identify` writes: `identification.json`, `identified.xml` and the figure of
//! measured and predicted torque on the validation log.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::plots::{palette, write_figure, Figure, Legend, Panel, Series};
use super::write::write_via_temp;
use super::OutputError;
use crate::dynamics::link_inertial;
use crate::identification::{Fit, PER_JOINT};
use crate::studies::identify::{Identified, LogFits};

/// The version of `identification.json`'s layout.
pub const IDENTIFICATION_SCHEMA_VERSION: u32 = 1;

/// The name of the figure (`.png` and `.svg`).
pub const TORQUE_FIGURE: &str = "identified_torque";

#[derive(Serialize)]
struct BaseEntry<'a> {
    stands_for: &'a str,
    estimate: f64,
    std_error: f64,
    consistent: f64,
    nominal: f64,
}

#[derive(Serialize)]
struct LinkEntry<'a> {
    name: &'a str,
    joint: &'a str,
    mass: f64,
    com: [f64; 3],
    inertia_about_com: [[f64; 3]; 3],
    armature: f64,
    damping: f64,
    friction: f64,
}

#[derive(Serialize)]
struct FitEntry<'a> {
    rms_nm: &'a [f64],
    percent: &'a [f64],
    overall_percent: f64,
}

impl<'a> From<&'a Fit> for FitEntry<'a> {
    fn from(f: &'a Fit) -> Self {
        FitEntry {
            rms_nm: &f.rms,
            percent: &f.percent,
            overall_percent: f.overall_percent,
        }
    }
}

#[derive(Serialize)]
struct LogEntry<'a> {
    log: &'a str,
    validation: bool,
    instants: usize,
    identified: FitEntry<'a>,
    least_squares: FitEntry<'a>,
    nominal: FitEntry<'a>,
}

#[derive(Serialize)]
struct Document<'a> {
    schema: u32,
    nominal: &'a str,
    joints: &'a [String],
    dt: f64,
    filter_window_s: f64,
    equations: usize,
    condition_number: f64,
    joint_weights_nm: &'a [f64],
    base_parameters: Vec<BaseEntry<'a>>,
    consistent_steps: usize,
    links: Vec<LinkEntry<'a>>,
    fits: Vec<LogEntry<'a>>,
}

/// The content of `identification.json` for `id`.
pub fn identification_document(id: &Identified) -> impl Serialize + '_ {
    document(id)
}

fn document(id: &Identified) -> Document<'_> {
    let r = &id.result;
    let nominal_base = &r.base.map * &r.nominal;
    let base_parameters = (0..r.base.len())
        .map(|i| BaseEntry {
            stands_for: &r.expressions[i],
            estimate: r.estimate[i],
            std_error: r.std_error[i],
            consistent: r.consistent_base[i],
            nominal: nominal_base[i],
        })
        .collect();
    let p = &r.consistent.parameters;
    let links = (0..id.joints.len())
        .map(|l| {
            let pi = &p.as_slice()[PER_JOINT * l..PER_JOINT * (l + 1)];
            let (mass, com, i) = link_inertial(pi).unwrap_or((
                f64::NAN,
                [f64::NAN; 3],
                nalgebra::Matrix3::repeat(f64::NAN),
            ));
            LinkEntry {
                name: &id.links[l],
                joint: &id.joints[l],
                mass,
                com,
                inertia_about_com: [
                    [i[(0, 0)], i[(0, 1)], i[(0, 2)]],
                    [i[(1, 0)], i[(1, 1)], i[(1, 2)]],
                    [i[(2, 0)], i[(2, 1)], i[(2, 2)]],
                ],
                armature: pi[10],
                damping: pi[11],
                friction: pi[12],
            }
        })
        .collect();
    let fits = id
        .fits
        .iter()
        .map(|f| LogEntry {
            log: &f.log,
            validation: f.validation,
            instants: f.samples.len(),
            identified: (&f.identified).into(),
            least_squares: (&f.least_squares).into(),
            nominal: (&f.nominal).into(),
        })
        .collect();
    Document {
        schema: IDENTIFICATION_SCHEMA_VERSION,
        nominal: &id.nominal.name,
        joints: &id.joints,
        dt: id.dt,
        filter_window_s: id.window,
        equations: r.equations,
        condition_number: r.condition_number,
        joint_weights_nm: &r.joint_weights,
        base_parameters,
        consistent_steps: r.consistent.steps,
        links,
        fits,
    }
}

/// Measured torque against the identified and the nominal model's, one panel per joint, on
/// `fits`' log.
pub fn torque_figure(fits: &LogFits, joints: &[String]) -> Figure {
    let colours = palette();
    let t = &fits.samples.t;
    let curve = |label: &str, c: usize, m: &nalgebra::DMatrix<f64>, j: usize, width: u32| Series {
        label: label.to_string(),
        color: colours[c % colours.len()],
        points: t
            .iter()
            .enumerate()
            .map(|(i, ti)| (*ti, m[(j, i)]))
            .collect(),
        markers: false,
        width,
    };
    let panels = joints
        .iter()
        .enumerate()
        .map(|(j, name)| Panel {
            caption: format!(
                "{name}: identified {:.2} %, nominal {:.2} % RMS error",
                fits.identified.percent[j], fits.nominal.percent[j]
            ),
            y_label: "torque [N·m]".into(),
            log_y: false,
            legend: Legend::UpperRight,
            series: vec![
                curve("measured", 0, &fits.samples.tau, j, 4),
                curve("identified model", 1, &fits.predicted, j, 2),
                curve("nominal model", 2, &fits.nominal_predicted, j, 1),
            ],
        })
        .collect();
    Figure {
        name: TORQUE_FIGURE.into(),
        title: format!("Measured and predicted torque on {}", fits.log),
        x_label: "t [s]".into(),
        x_ticks: Vec::new(),
        panels,
    }
}

/// Writes `identified.xml`, `identification.json` and the torque figure (on the validation
/// log, or the first log without one) into `dir`; returns the paths written.
///
/// # Errors
/// A file cannot be written.
pub fn write_identification(dir: &Path, id: &Identified) -> Result<Vec<PathBuf>, OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::Folder {
        path: dir.to_path_buf(),
        source,
    })?;
    let xml = dir.join("identified.xml");
    write_via_temp(&xml, |tmp| std::fs::write(tmp, id.mjcf.as_bytes()))?;
    let json = dir.join("identification.json");
    super::write_json(&json, &document(id))?;
    let mut written = vec![xml, json];
    let shown = id
        .fits
        .iter()
        .find(|f| f.validation)
        .or_else(|| id.fits.first());
    if let Some(f) = shown {
        written.extend(write_figure(dir, &torque_figure(f, &id.joints))?);
    }
    Ok(written)
}
