//! What can be identified of a chain: its 13 parameters per joint (ten inertial, armature,
//! viscous and Coulomb friction), the regressor of all of them, and the base parameters, the
//! combinations that the torques of any motion determine.
//!
//! The base parameters are found from the structure alone, before any data: the regressor at
//! [`STRUCTURE_STATES`] random states is reduced column by column, base link first and in each
//! link in the order of [`PARAMETER_NAMES`]; a column that lies (to [`STRUCTURE_TOLERANCE`])
//! in the span of those kept before it is dependent. The kept columns' parameters stand for
//! the base parameters: β = π_kept + K π_dependent, with K from the least-squares fit of the
//! dependent columns on the kept ones (exact, since the dependency is structural). Going from
//! the base outwards regroups a link's unidentifiable parameters onto the links before it, as
//! the symbolic rules of Khalil and Dombre (2002, §12.5) do.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};

use crate::dynamics::{RigidBodyModel, LINK_PARAMETERS, LINK_PARAMETER_NAMES};

/// Parameters per joint.
pub const PER_JOINT: usize = LINK_PARAMETERS + 3;

/// The names of a joint's parameters, in order: the link's ten inertial ones, then armature,
/// viscous damping and Coulomb friction.
pub const PARAMETER_NAMES: [&str; PER_JOINT] = [
    LINK_PARAMETER_NAMES[0],
    LINK_PARAMETER_NAMES[1],
    LINK_PARAMETER_NAMES[2],
    LINK_PARAMETER_NAMES[3],
    LINK_PARAMETER_NAMES[4],
    LINK_PARAMETER_NAMES[5],
    LINK_PARAMETER_NAMES[6],
    LINK_PARAMETER_NAMES[7],
    LINK_PARAMETER_NAMES[8],
    LINK_PARAMETER_NAMES[9],
    "armature",
    "damping",
    "friction",
];

/// The units of a hinge joint's parameters, in order.
pub const PARAMETER_UNITS: [&str; PER_JOINT] = [
    "kg",
    "kg·m",
    "kg·m",
    "kg·m",
    "kg·m²",
    "kg·m²",
    "kg·m²",
    "kg·m²",
    "kg·m²",
    "kg·m²",
    "kg·m²",
    "N·m·s/rad",
    "N·m",
];

/// Random states the structure is found from: several times the largest number of parameters
/// of a 7-joint arm (91) divided by its 7 equations per state.
pub const STRUCTURE_STATES: usize = 60;

/// A column whose part outside the span of the kept columns is below this fraction of its
/// norm is dependent: structural dependencies are exact (round-off ~1e-14), while the
/// weakest independent column of the shipped arms keeps more than 1e-4 of its norm.
pub const STRUCTURE_TOLERANCE: f64 = 1e-9;

/// The full regressor of one instant into `out` (n × 13n), with `inertial` (n × 10n) as
/// workspace: joint l's parameters are columns 13l..13l+13. Friction's column is sign(q̇), 0 at
/// rest.
pub fn regressor_row(
    model: &mut RigidBodyModel,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
    inertial: &mut DMatrix<f64>,
    out: &mut DMatrix<f64>,
) {
    let n = q.len();
    model.regressor_into(q, qd, qdd, inertial);
    out.fill(0.0);
    for l in 0..n {
        for p in 0..LINK_PARAMETERS {
            for i in 0..n {
                out[(i, PER_JOINT * l + p)] = inertial[(i, LINK_PARAMETERS * l + p)];
            }
        }
        let base = PER_JOINT * l + LINK_PARAMETERS;
        out[(l, base)] = qdd[l];
        out[(l, base + 1)] = qd[l];
        out[(l, base + 2)] = if qd[l] > 0.0 {
            1.0
        } else if qd[l] < 0.0 {
            -1.0
        } else {
            0.0
        };
    }
}

/// The full parameter vector of a model (13n): its inertial parameters, armature and damping,
/// and `friction` per joint.
pub fn full_parameters(model: &RigidBodyModel, friction: &[f64]) -> DVector<f64> {
    let inertial = model.inertial_parameters();
    let frames = model.link_frames();
    let n = frames.len();
    DVector::from_fn(PER_JOINT * n, |k, _| {
        let (l, p) = (k / PER_JOINT, k % PER_JOINT);
        match p {
            p if p < LINK_PARAMETERS => inertial[LINK_PARAMETERS * l + p],
            10 => frames[l].joint.armature,
            11 => frames[l].joint.damping,
            _ => friction[l],
        }
    })
}

/// Which parameters are base parameters, and what each stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseParameters {
    /// The full parameters kept, in order: base parameter i is `kept[i]`'s with the
    /// dependent ones regrouped onto it.
    pub kept: Vec<usize>,
    /// The others.
    pub dependent: Vec<usize>,
    /// β = T π (r × 13n).
    pub map: DMatrix<f64>,
}

impl BaseParameters {
    /// The number of base parameters r.
    pub fn len(&self) -> usize {
        self.kept.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }
}

/// The greedy reduction: the columns of `w` (in order) each independent of those kept before
/// it, to `tolerance` of its own norm; a zero column is never kept.
pub fn independent_columns(w: &DMatrix<f64>, tolerance: f64) -> Vec<usize> {
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut kept = Vec::new();
    for c in 0..w.ncols() {
        let col = w.column(c).into_owned();
        let norm = col.norm();
        if norm == 0.0 || !norm.is_finite() {
            continue;
        }
        let mut rest = col.clone();
        // Twice, for the orthogonality of classical Gram–Schmidt ("twice is enough").
        for _ in 0..2 {
            for b in &basis {
                let proj = b.dot(&rest);
                rest.axpy(-proj, b, 1.0);
            }
        }
        let left = rest.norm();
        if left > tolerance * norm {
            basis.push(rest / left);
            kept.push(c);
        }
    }
    kept
}

/// The base parameters of `model`'s structure, from its regressor at random states (seeded:
/// the same every time).
pub fn base_parameters(model: &mut RigidBodyModel) -> BaseParameters {
    let n = model.link_frames().len();
    let p = PER_JOINT * n;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x1d_5eed);
    let mut w = DMatrix::zeros(STRUCTURE_STATES * n, p);
    let (mut inertial, mut row) = (DMatrix::zeros(n, LINK_PARAMETERS * n), DMatrix::zeros(n, p));
    for s in 0..STRUCTURE_STATES {
        let mut draw = |scale: f64| DVector::from_fn(n, |_, _| scale * rng.gen_range(-1.0..1.0));
        let (q, qd, qdd) = (draw(3.0), draw(2.0), draw(5.0));
        regressor_row(model, &q, &qd, &qdd, &mut inertial, &mut row);
        w.rows_mut(s * n, n).copy_from(&row);
    }
    let kept = independent_columns(&w, STRUCTURE_TOLERANCE);
    let dependent: Vec<usize> = (0..p).filter(|c| !kept.contains(c)).collect();
    let w_kept = w.select_columns(&kept);
    let w_dep = w.select_columns(&dependent);
    let mut map = DMatrix::zeros(kept.len(), p);
    for (i, &c) in kept.iter().enumerate() {
        map[(i, c)] = 1.0;
    }
    if !dependent.is_empty() && !kept.is_empty() {
        let k = w_kept
            .svd(true, true)
            .solve(&w_dep, 1e-14)
            .unwrap_or_else(|_| DMatrix::zeros(kept.len(), dependent.len()));
        for (d, &c) in dependent.iter().enumerate() {
            for i in 0..kept.len() {
                // Coefficients at round-off are not a regrouping.
                let v = k[(i, d)];
                map[(i, c)] = if v.abs() < 1e-10 { 0.0 } else { v };
            }
        }
    }
    BaseParameters {
        kept,
        dependent,
        map,
    }
}

/// A parameter's name: `<link>.<parameter>`.
pub fn parameter_name(links: &[String], k: usize) -> String {
    format!(
        "{}.{}",
        links[k / PER_JOINT],
        PARAMETER_NAMES[k % PER_JOINT]
    )
}

/// What base parameter `i` stands for, e.g. `link1.Izz + 1.96·link2.m + …`.
pub fn base_expression(base: &BaseParameters, links: &[String], i: usize) -> String {
    let mut out = parameter_name(links, base.kept[i]);
    for &c in &base.dependent {
        let v = base.map[(i, c)];
        if v == 0.0 {
            continue;
        }
        let sign = if v < 0.0 { " − " } else { " + " };
        let mag = v.abs();
        if (mag - 1.0).abs() < 1e-12 {
            out.push_str(&format!("{sign}{}", parameter_name(links, c)));
        } else {
            out.push_str(&format!(
                "{sign}{}·{}",
                six_digits(mag),
                parameter_name(links, c)
            ));
        }
    }
    out
}

/// `v` to six significant digits, in the shortest form.
fn six_digits(v: f64) -> String {
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    crate::format::number(rounded)
}
