//! Which joints of a compiled model the controller drives, and how its torque reaches each: the
//! chain's joints (every joint, or `plant.joints` base to tip), each joint's own actuators made a
//! torque motor or switched off, the torque limits the model gives and where each comes from; and
//! every reason a model cannot be driven, all at once.

use std::collections::HashMap;

use super::arm_info::{DriveKind, LimitSource, TorqueLimit};
use crate::mujoco::{ActuatorInfo, EqualityKind, JointKind, Model, Transmission};

/// How the controller's torque reaches one joint of the chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Drive {
    /// Through the control of this actuator, a unit torque motor on the joint.
    Actuator(usize),
    /// Through `qfrc_applied`, clamped by the plant at the joint's limit.
    Applied,
}

/// One joint of the chain.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DrivenJoint {
    /// MuJoCo's joint id.
    pub id: usize,
    /// Its name.
    pub name: String,
    /// Its qpos address.
    pub qpos: usize,
    /// Its dof address.
    pub dof: usize,
    /// How the torque reaches it.
    pub drive: Drive,
    /// What that is, as `summary.json` says it.
    pub kind: DriveKind,
    /// The model's actuators on it, switched off or made the torque motor.
    pub actuators: Vec<String>,
    /// The torque the model lets it apply.
    pub limit: TorqueLimit,
    /// The joint's one actuator if it is a position servo, with its gear: the model as
    /// published tracks a reference through it (control = gear × position).
    pub servo: Option<(usize, f64)>,
}

/// The chain the controller drives, base to tip.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DrivenChain {
    /// Its joints.
    pub joints: Vec<DrivenJoint>,
    /// The joint driving each body (`None`: welded to its parent, or moved by a joint outside
    /// the chain, which the nominal model holds at its reference pose).
    pub joint_of_body: Vec<Option<usize>>,
    /// The actuators to switch off (those on chain joints not made the torque motor).
    pub switch_off: Vec<usize>,
    /// The actuators to make unit torque motors, with their clamp.
    pub make_motor: Vec<(usize, Option<[f64; 2]>)>,
}

impl DrivenChain {
    /// Edits `model` so that the controller alone drives the chain: each joint's one actuator
    /// made a unit torque motor (a model's own unit motor is left as it is), every other
    /// actuator on a chain joint switched off.
    pub(super) fn apply(&self, model: &mut Model) {
        for &(a, range) in &self.make_motor {
            model.make_unit_motor(a, range);
        }
        for &a in &self.switch_off {
            model.switch_off_actuator(a);
        }
    }
}

/// One reason a model's chain cannot be driven.
pub(super) type Problem = String;

/// The names and the tree of a model, for the checks and their messages.
struct Tree {
    names: Vec<String>,
    kinds: Vec<JointKind>,
    bodies: Vec<usize>,
    body_names: Vec<String>,
    parents: Vec<usize>,
    /// The way out, said after each problem.
    hint: &'static str,
}

impl Tree {
    fn joint(&self, j: usize) -> String {
        format!("joint '{}' (MuJoCo joint {j})", self.names[j])
    }

    fn body(&self, b: usize) -> String {
        format!("body '{}' (MuJoCo body {b})", self.body_names[b])
    }

    /// `b` and every body above it, up to the world.
    fn ancestors(&self, b: usize) -> Vec<usize> {
        let mut up = vec![b];
        let mut at = b;
        while at != 0 {
            at = self.parents[at];
            up.push(at);
        }
        up
    }
}

/// The chain of `model` the controller drives: the joints named in `selection` (base to tip), or
/// every joint. `efforts` are the URDF `<limit effort>` of joints by name (MuJoCo drops them).
///
/// # Errors
/// Every problem found, each naming the body, joint, tendon, equality or actuator by name with
/// MuJoCo's id, and the way out.
pub(crate) fn drive_chain(
    model: &Model,
    selection: Option<&[String]>,
    efforts: &HashMap<String, f64>,
) -> Result<DrivenChain, Vec<Problem>> {
    let tree = Tree {
        names: model.joint_names(),
        kinds: model.joint_kinds(),
        bodies: model.joint_bodies(),
        body_names: model.body_names(),
        parents: model.body_parents(),
        hint: if selection.is_some() {
            "list the chain's joints, base to tip, in plant.joints"
        } else {
            "choose the chain with plant.joints"
        },
    };
    let mut problems = Vec::new();
    let chain = select(&tree, selection, &mut problems);
    let joint_of_body = check_path(model, &tree, &chain, &mut problems);
    // Bodies the chain moves: at or below the first chain joint's body.
    let moved: Vec<bool> = (0..tree.parents.len())
        .map(|b| {
            chain
                .first()
                .is_some_and(|&j0| tree.ancestors(b).contains(&tree.bodies[j0]))
        })
        .collect();
    check_couplings(model, &tree, &chain, &moved, &mut problems);
    let driven = drives(model, &tree, &chain, efforts, &mut problems);
    if !problems.is_empty() {
        return Err(problems);
    }
    Ok(DrivenChain {
        joint_of_body,
        ..driven
    })
}

/// The chain's joint ids in order: `selection` by name, or every joint.
fn select(tree: &Tree, selection: Option<&[String]>, problems: &mut Vec<Problem>) -> Vec<usize> {
    let names = &tree.names;
    let chain: Vec<usize> = match selection {
        None => (0..names.len()).collect(),
        Some(wanted) => {
            let mut ids = Vec::new();
            for (k, w) in wanted.iter().enumerate() {
                match names.iter().position(|n| n == w) {
                    Some(j) if ids.contains(&j) => {
                        problems.push(format!("plant.joints[{k}]: '{w}' is named twice"))
                    }
                    Some(j) => ids.push(j),
                    None => problems.push(format!(
                        "plant.joints[{k}]: the model has no joint '{w}' (its joints: {})",
                        list_names(names)
                    )),
                }
            }
            ids
        }
    };
    if chain.is_empty() && problems.is_empty() {
        problems.push("the model has no joint: expected a chain of hinge and slide joints".into());
    }
    chain
}

/// The chain's joints are hinges and slides, at ref = 0, one per body, each below the one
/// before, with no other joint above the tip; returns the joint driving each body.
fn check_path(
    model: &Model,
    tree: &Tree,
    chain: &[usize],
    problems: &mut Vec<Problem>,
) -> Vec<Option<usize>> {
    let qpos0 = model.qpos0();
    let qpos_adr = model.joint_qpos_addresses();
    for &j in chain {
        let kind = match tree.kinds[j] {
            JointKind::Free => "free",
            JointKind::Ball => "ball",
            _ => {
                let r = qpos0.get(qpos_adr[j]).copied().unwrap_or(0.0);
                if r != 0.0 {
                    problems.push(format!(
                        "{} has ref = {}: expected 0 (q is measured from the pose in the file)",
                        tree.joint(j),
                        crate::format::number(r)
                    ));
                }
                continue;
            }
        };
        problems.push(format!(
            "{kind} {}: only hinge and slide joints are driven; {}",
            tree.joint(j),
            tree.hint
        ));
    }
    let mut joint_of_body: Vec<Option<usize>> = vec![None; tree.parents.len()];
    for (k, &j) in chain.iter().enumerate() {
        let b = tree.bodies[j];
        if let Some(other) = joint_of_body[b] {
            problems.push(format!(
                "{} carries {} and {}: expected at most one driven joint per body",
                tree.body(b),
                tree.joint(other),
                tree.joint(j)
            ));
            continue;
        }
        joint_of_body[b] = Some(j);
        let Some(&previous) = k.checked_sub(1).and_then(|p| chain.get(p)) else {
            continue;
        };
        if !tree.ancestors(b)[1..].contains(&tree.bodies[previous]) {
            problems.push(format!(
                "{} on {} does not move with {} on {}: the joints branch; {}",
                tree.joint(j),
                tree.body(b),
                tree.joint(previous),
                tree.body(tree.bodies[previous]),
                tree.hint
            ));
        }
    }
    // A joint outside the chain above its tip moves the chain.
    if let Some(&tip) = chain.last() {
        let above = tree.ancestors(tree.bodies[tip]);
        for j in (0..tree.names.len()).filter(|j| !chain.contains(j)) {
            if above.contains(&tree.bodies[j]) {
                problems.push(format!(
                    "{} ({}) moves the chain but is not in it: include it in plant.joints, or \
                     remove it from the model",
                    tree.joint(j),
                    format!("{:?}", tree.kinds[j]).to_lowercase()
                ));
            }
        }
    }
    joint_of_body
}

/// No tendon, equality or site actuator may act on the chain.
fn check_couplings(
    model: &Model,
    tree: &Tree,
    chain: &[usize],
    moved: &[bool],
    problems: &mut Vec<Problem>,
) {
    let in_chain = |j: usize| chain.contains(&j);
    let is_moved = |b: usize| moved.get(b).copied().unwrap_or(false);
    let tendons = model.tendons();
    let touches_tendon = |t: usize| {
        tendons.get(t).is_some_and(|t| {
            t.joints.iter().any(|&j| in_chain(j)) || t.bodies.iter().any(|&b| is_moved(b))
        })
    };
    for (t, tendon) in tendons.iter().enumerate() {
        if touches_tendon(t) {
            problems.push(format!(
                "tendon '{}' (MuJoCo tendon {t}) is attached to the chain, which the controller \
                 drives by torque alone: {}, without it",
                tendon.name, tree.hint
            ));
        }
    }
    for (e, eq) in model.equalities().iter().enumerate() {
        let touches = eq.objects.iter().flatten().any(|&o| match eq.kind {
            EqualityKind::Joint => in_chain(o),
            EqualityKind::Connect | EqualityKind::Weld => is_moved(o),
            EqualityKind::Tendon => touches_tendon(o),
            EqualityKind::Distance => true,
        });
        if touches {
            problems.push(format!(
                "equality '{}' (MuJoCo equality {e}, {}) constrains the chain, which the \
                 controller drives by torque alone: {}, without it",
                eq.name,
                eq.kind.as_str(),
                tree.hint
            ));
        }
    }
    let site_bodies = model.site_bodies();
    for (a, act) in model.actuators().iter().enumerate() {
        let body = match act.transmission {
            Transmission::Site(s) | Transmission::SliderCrank(s) => site_bodies.get(s).copied(),
            Transmission::Body(b) => Some(b),
            _ => None,
        };
        if body.is_some_and(is_moved) {
            problems.push(format!(
                "actuator '{}' (MuJoCo actuator {a}) acts on a site or body the chain moves: \
                 only actuators on joints are handed to the controller; remove it",
                act.name
            ));
        }
    }
}

/// How each chain joint is driven and what limits it; the actuators to edit.
fn drives(
    model: &Model,
    tree: &Tree,
    chain: &[usize],
    efforts: &HashMap<String, f64>,
    problems: &mut Vec<Problem>,
) -> DrivenChain {
    let actuators = model.actuators();
    let joint_clamps = model.joint_actuator_force_ranges();
    let (dofs, qpos_adr) = (model.joint_dofs(), model.joint_qpos_addresses());
    let mut out = DrivenChain {
        joints: Vec::new(),
        joint_of_body: Vec::new(),
        switch_off: Vec::new(),
        make_motor: Vec::new(),
    };
    for &j in chain {
        let (on, limit) = limit_of(j, &tree.names[j], &actuators, efforts);
        let limit = with_joint_clamp(limit, joint_clamps.get(j).copied().flatten());
        if let Some([lo, hi]) = limit.range {
            if !(lo.is_finite() && hi.is_finite() && lo < 0.0 && 0.0 < hi) {
                problems.push(format!(
                    "{} can apply [{}, {}] N·m (from {}): expected lower < 0 < upper",
                    tree.joint(j),
                    crate::format::number(lo),
                    crate::format::number(hi),
                    limit.source.describe()
                ));
            }
        }
        let (drive, kind) = match on.as_slice() {
            [a] if actuators[*a].no_dynamics => {
                if is_unit_motor(&actuators[*a]) {
                    (Drive::Actuator(*a), DriveKind::Motor)
                } else {
                    out.make_motor.push((*a, limit.range));
                    (Drive::Actuator(*a), DriveKind::ActuatorMadeMotor)
                }
            }
            _ => {
                out.switch_off.extend(&on);
                (Drive::Applied, DriveKind::Applied)
            }
        };
        out.joints.push(DrivenJoint {
            id: j,
            name: tree.names[j].clone(),
            qpos: qpos_adr[j],
            dof: dofs[j],
            drive,
            kind,
            actuators: on.iter().map(|&a| actuators[a].name.clone()).collect(),
            limit,
            servo: match on.as_slice() {
                [a] if actuators[*a].no_dynamics && actuators[*a].position_servo => {
                    Some((*a, actuators[*a].gear))
                }
                _ => None,
            },
        });
    }
    out
}

/// The actuators on joint `j` (named `name`) and the torque limit they, or its URDF effort,
/// give it.
fn limit_of(
    j: usize,
    name: &str,
    actuators: &[ActuatorInfo],
    efforts: &HashMap<String, f64>,
) -> (Vec<usize>, TorqueLimit) {
    let on: Vec<usize> = (0..actuators.len())
        .filter(|&a| {
            matches!(actuators[a].transmission,
                Transmission::Joint(t) | Transmission::JointInParent(t) if t == j)
        })
        .collect();
    let limit = match on.as_slice() {
        [] => efforts.get(name).map_or(
            TorqueLimit {
                range: None,
                source: LimitSource::None,
            },
            |&e| TorqueLimit {
                range: Some([-e, e]),
                source: LimitSource::UrdfEffort,
            },
        ),
        [a] => actuator_limit(&actuators[*a]),
        several => several_limit(several.iter().map(|&a| &actuators[a])),
    };
    (on, limit)
}

/// `limit` within a joint's `actuatorfrcrange` `clamp` (MuJoCo 3 and later), which bounds the
/// total actuator force at the joint whatever the actuators.
fn with_joint_clamp(limit: TorqueLimit, clamp: Option<[f64; 2]>) -> TorqueLimit {
    match (clamp, limit.range) {
        (None, _) => limit,
        // MuJoCo 3 and later read a URDF's <limit effort> into actuatorfrcrange: one limit.
        (Some(c), Some(r)) if limit.source == LimitSource::UrdfEffort && c == r => limit,
        (Some(c), None) => TorqueLimit {
            range: Some(c),
            source: LimitSource::Actuatorfrcrange,
        },
        (Some(c), Some(r)) => TorqueLimit {
            range: Some([r[0].max(c[0]), r[1].min(c[1])]),
            source: LimitSource::ActuatorfrcrangeAndActuator,
        },
    }
}

/// Every joint's torque range, by joint id, as [`drive_chain`] finds it.
pub(crate) fn joint_limits(model: &Model, efforts: &HashMap<String, f64>) -> Vec<Option<[f64; 2]>> {
    let actuators = model.actuators();
    let clamps = model.joint_actuator_force_ranges();
    model
        .joint_names()
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let limit = limit_of(j, name, &actuators, efforts).1;
            with_joint_clamp(limit, clamps.get(j).copied().flatten()).range
        })
        .collect()
}

/// A plain `<motor>` of gain 1 and gear 1: its control is the joint torque already.
fn is_unit_motor(a: &ActuatorInfo) -> bool {
    a.no_dynamics && a.no_bias && a.fixed_gain == Some(1.0) && a.gear == 1.0
}

/// The joint torque one actuator can apply, and from what. A motor (fixed gain, no bias) is
/// clamped at its control range times gain and at its force range, times gear; a servo (any
/// bias, or a gain that depends on the state) only at its force range times gear: its control
/// range is a position or velocity, never a torque.
pub(crate) fn actuator_limit(a: &ActuatorInfo) -> TorqueLimit {
    let motor = a.no_bias && a.fixed_gain.is_some();
    let ctrl = a
        .ctrl_range
        .filter(|_| motor)
        .map(|[lo, hi]| scaled([lo, hi], a.fixed_gain.unwrap_or(1.0)));
    let (range, source) = match (ctrl, a.force_range) {
        (None, None) => (None, LimitSource::None),
        (Some(c), None) => (Some(c), LimitSource::Ctrlrange),
        (None, Some(f)) => (Some(f), LimitSource::Forcerange),
        (Some(c), Some(f)) => (
            Some([c[0].max(f[0]), c[1].min(f[1])]),
            LimitSource::CtrlrangeAndForcerange,
        ),
    };
    TorqueLimit {
        range: range.map(|r| if a.gear == 1.0 { r } else { scaled(r, a.gear) }),
        source,
    }
}

/// Several actuators on one joint: the sum of their ranges, if every one is limited.
fn several_limit<'a>(acts: impl Iterator<Item = &'a ActuatorInfo>) -> TorqueLimit {
    let mut sum = Some([0.0, 0.0]);
    for a in acts {
        sum = match (sum, actuator_limit(a).range) {
            (Some(s), Some(r)) => Some([s[0] + r[0], s[1] + r[1]]),
            _ => None,
        };
    }
    TorqueLimit {
        range: sum,
        source: if sum.is_some() {
            LimitSource::SeveralActuators
        } else {
            LimitSource::None
        },
    }
}

/// `[lo, hi] × k`, ordered.
fn scaled([lo, hi]: [f64; 2], k: f64) -> [f64; 2] {
    let (a, b) = (lo * k, hi * k);
    [a.min(b), a.max(b)]
}

/// Up to twelve names, then how many more.
fn list_names(names: &[String]) -> String {
    let shown: Vec<String> = names.iter().take(12).map(|n| format!("'{n}'")).collect();
    match names.len().saturating_sub(12) {
        0 => shown.join(", "),
        more => format!("{}, and {more} more", shown.join(", ")),
    }
}
