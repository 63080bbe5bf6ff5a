//! The text of `mj_ilc conditions`: the Theorem's constants and conditions, the paper's column
//! beside the computed one, and a plain summary.

use crate::analysis::conditions::{
    Assessment, Condition, ConditionsReport, Constants, Gains, NumericalDetail, Region, VmSource,
};
use crate::dynamics::JointKind;
use crate::scenario::PerJoint;

/// Significant digits in [`render_text`].
const SIGNIFICANT_DIGITS: i32 = 6;

/// Row labels and units of the constants in [`render_text`], in the order of
/// [`Constants::values`].
const CONSTANT_ROWS: [(&str, &str); 9] = [
    ("β1 = inf λmin(M)", "kg·m²"),
    ("β2 = sup λmax(M)", "kg·m²"),
    ("C_m = n² sup |c_ijk|", "kg·m²"),
    ("g_m = n sup |∂G_i/∂q_j|", "N·m/rad"),
    ("l_g = sup ‖G‖", "N·m"),
    ("l_m (Lipschitz of M)", "kg·m²/rad"),
    ("l_d = sup ‖d(t)‖", "N·m"),
    ("V_m (bound on ‖q̇‖)", "rad/s"),
    ("l_u (bound on ‖u‖)", "N·m"),
];

impl Constants {
    /// β1, β2, C_m, g_m, l_g, l_m, l_d, V_m, l_u, in that order.
    fn values(&self) -> [f64; 9] {
        [
            self.beta1, self.beta2, self.c_m, self.g_m, self.l_g, self.l_m, self.l_d, self.v_m,
            self.l_u,
        ]
    }
}

/// The report as a table with a plain summary: for the closed-form route the paper's column
/// beside the computed one; for the numerical route the computed constants along q_d(t) beside
/// those over the box (the verdict), with the regions stated. The binary's text: the report's
/// figures are [`ConditionsReport`]'s fields.
#[doc(hidden)]
pub fn render_text(report: &ConditionsReport) -> String {
    let mut out = gains_line(&report.gains);
    match (&report.paper, &report.numerical) {
        (Some(paper), _) => out.push_str(&closed_form(report, paper)),
        (None, Some(numerical)) => out.push_str(&numerical_text(report, numerical)),
        (None, None) => out.push_str(&table(&assessment_rows(
            ["quantity", "unit", "computed", ""],
            &[&report.computed],
            0,
            report,
        ))),
    }
    let g = &report.gains;
    let off = g.kp_off_sigma_kv();
    if !off.is_empty() {
        let kp: Vec<String> = off.iter().map(|&v| sig(v)).collect();
        out.push_str(&format!(
            "note: kp = {} 1/s² differs from σ·kv = {} 1/s²; the Theorem assumes kp = σ kv.\n",
            kp.join(", "),
            sig(g.sigma * g.kv)
        ));
    }
    out.push('\n');
    match (&report.paper, &report.numerical) {
        (Some(paper), _) => out.push_str(&format!(
            "With the paper's constants {}; with the computed constants {}.\n",
            summary(paper),
            summary(&report.computed)
        )),
        (None, Some(numerical)) => out.push_str(&format!(
            "Over the box {}; along q_d(t) alone, {}.\n",
            summary(&report.computed),
            summary(&numerical.along_trajectory)
        )),
        (None, None) => out.push_str(&format!(
            "With the computed constants {}.\n",
            summary(&report.computed)
        )),
    }
    out.push_str(
        "The conditions are sufficient, not necessary: where one fails the Theorem guarantees \
         nothing, which does not mean the loop diverges.\n",
    );
    out
}

fn gains_line(g: &Gains) -> String {
    format!(
        "The Theorem's sufficient conditions for the scenario's gains kv = {} 1/s, σ = {} 1/s, \
         η = {} N·m·s/rad (kp = {} 1/s²).\n\n",
        sig(g.kv),
        sig(g.sigma),
        per_joint(&g.eta),
        per_joint(&g.kp)
    )
}

/// Today's table for the paper's arm: the paper's column beside the computed one.
fn closed_form(report: &ConditionsReport, paper: &Assessment) -> String {
    let mut rows = assessment_rows(
        ["quantity", "unit", "paper (section 4)", "computed"],
        &[paper, &report.computed],
        1,
        report,
    );
    for r in rows.iter_mut().skip(1).take(CONSTANT_ROWS.len()) {
        // Where a value is an input rather than the paper's statement, say so.
        if r[0].starts_with("l_m") || r[0].starts_with("l_d") {
            r[2].push_str(" (option)");
        }
    }
    let v_m = match report.v_m_source {
        VmSource::Trajectory => "V_m = sup ‖q̇_d(t)‖ of the trajectory",
        VmSource::Given => "V_m as given",
    };
    let mut out = table(&rows);
    out.push('\n');
    out.push_str(&format!(
        "paper: the constants section 4 states (its \"l_j\" is l_g); it states neither l_m nor l_d, \
         which are options here; λmin(M(Kv − σI)) = (kv − σ)·β1 from its β1 (β2 if kv < σ).\n\
         computed: by definition from the controller's nominal model, the scenario's disturbance \
         and trajectory; spectral norm for matrices, Euclidean for vectors; {v_m}; \
         λmin(M(Kv − σI)) is the infimum over configurations.\n\
         region: every configuration, the torus [0, 2π)² (the two-link model in closed form).\n\
         ψ is as printed, with β1²; Lemma 1 would give β1⁻² (the same when β1 = 1).\n"
    ));
    out
}

/// The numerical route: the regions, then the constants along q_d(t) beside those over the box.
fn numerical_text(report: &ConditionsReport, numerical: &NumericalDetail) -> String {
    let mut out = String::new();
    if let Region::Trajectory { duration, samples } = &numerical.trajectory_region {
        out.push_str(&format!(
            "Regions (numerical route, {} joints):\n  q_d(t): the desired trajectory at {samples} \
             equally spaced times over [0, {} s], the best refined in t.\n",
            numerical.box_extremes.beta1.q.len(),
            sig(*duration)
        ));
    }
    if let Region::Box {
        joints,
        samples,
        seed,
    } = &report.region
    {
        let unit = if joints.joints.iter().all(|r| r.kind == JointKind::Hinge) {
            " rad"
        } else if joints.joints.iter().all(|r| r.kind == JointKind::Slide) {
            " m"
        } else {
            " (rad for hinges, m for slides)"
        };
        let widened = match joints.margin {
            Some(m) => format!(
                "each joint's range over q_d(t) widened by {}{unit} on both sides",
                sig(m)
            ),
            None => "as given".to_string(),
        };
        out.push_str(&format!("  box: {widened}:\n"));
        for (j, r) in joints.joints.iter().enumerate() {
            let (kind, unit) = match r.kind {
                JointKind::Hinge => ("hinge", "rad"),
                JointKind::Slide => ("slide", "m"),
            };
            let circle = if r.whole_circle {
                " (the whole circle)"
            } else {
                ""
            };
            out.push_str(&format!(
                "    joint {} ({kind}): [{}, {}] {unit}{circle}\n",
                j + 1,
                sig(r.lo),
                sig(r.hi)
            ));
        }
        let bounded = joints.joints.iter().filter(|r| !r.whole_circle).count();
        out.push_str(&format!(
            "  searched at {samples} Latin-hypercube points (seed {seed}), its {} corners and the \
             trajectory's samples; the best of each refined by compass search.\n\n",
            1u64 << bounded
        ));
    }
    let rows = assessment_rows(
        ["quantity", "unit", "along q_d(t)", "box (verdict)"],
        &[&numerical.along_trajectory, &report.computed],
        0,
        report,
    );
    out.push_str(&table(&rows));
    out.push('\n');
    let v_m = match report.v_m_source {
        VmSource::Trajectory => "V_m = sup ‖q̇_d(t)‖ of the trajectory",
        VmSource::Given => "V_m as given",
    };
    out.push_str(&format!(
        "computed: by definition from the controller's nominal model, with the derivatives of M \
         and G by five-point differences (step {}); spectral norm for matrices, Euclidean for \
         vectors; l_d and {v_m} over t in [0, T]; l_m = sup over q and unit u of ‖∂M/∂q·u‖₂ \
         (over the box, M's Lipschitz constant there; along q_d(t), its local constant at the \
         trajectory's points); λmin(M(Kv − σI)) = (kv − σ)·β1 (β2 if kv < σ) in each region.\n\
         The box is the verdict: the Theorem applies its bounds at q_k(t), near q_d(t) but not on \
         it. The paper's stated constants are for its own two-link arm, so there is no paper \
         column.\n\
         ψ is as printed, with β1²; Lemma 1 would give β1⁻² (the same when β1 = 1).\n",
        sig(numerical.difference_step)
    ));
    if let Region::Box { joints, .. } = &report.region {
        if joints.joints.iter().any(|r| r.kind == JointKind::Slide) {
            out.push_str(
                "units: for a slide joint read kg, N and m where the table has kg·m², N·m and \
                 rad.\n",
            );
        }
    }
    out
}

/// The constant rows, the derived quantities and the conditions, one column per assessment (at
/// most two); an input rather than a computation is marked "(given)" from column `computed_from`
/// on (the paper's column states its l_u and V_m).
fn assessment_rows(
    header: [&str; 4],
    columns: &[&Assessment],
    computed_from: usize,
    report: &ConditionsReport,
) -> Vec<[String; 4]> {
    let mut rows: Vec<[String; 4]> = vec![header.map(str::to_string)];
    let mut row = |name: &str, unit: &str, values: Vec<String>| {
        let mut r: [String; 4] = [name.into(), unit.into(), String::new(), String::new()];
        for (cell, v) in r[2..].iter_mut().zip(values) {
            *cell = v;
        }
        rows.push(r);
    };
    let each = |f: &dyn Fn(&Assessment) -> f64| columns.iter().map(|a| sig(f(a))).collect();
    for (i, &(name, unit)) in CONSTANT_ROWS.iter().enumerate() {
        let mut values: Vec<String> = each(&|a| a.constants.values()[i]);
        let given = name.starts_with("l_u")
            || (name.starts_with("V_m") && report.v_m_source == VmSource::Given);
        if given {
            for v in values.iter_mut().skip(computed_from) {
                v.push_str(" (given)");
            }
        }
        row(name, unit, values);
    }
    row("ψ (as printed)", "mixed", each(&|a| a.psi));
    row("K_vM = ‖Kv‖", "1/s", each(&|a| a.k_vm));
    row("λmax(η)", "N·m·s/rad", each(&|a| a.lambda_max_eta));
    row(
        "λmin(M(Kv − σI))",
        "kg·m²/s",
        each(&|a| a.lambda_min_m_kv_sigma),
    );
    for (number, c) in columns[0].conditions.iter().enumerate() {
        row(
            &format!("condition {}: {}", c.number, c.label),
            "",
            Vec::new(),
        );
        let pick = |f: &dyn Fn(&Condition) -> String| -> Vec<String> {
            columns.iter().map(|a| f(&a.conditions[number])).collect()
        };
        row("  lhs", "", pick(&|c| sig(c.lhs)));
        row("  rhs", "", pick(&|c| sig(c.rhs)));
        row("  margin = lhs − rhs", "", pick(&|c| sig(c.margin)));
        row("  verdict", "", pick(&|c| verdict(c.holds)));
    }
    rows
}

/// "3" for one value, "diag(15, 28, 8.4)" for one per joint.
fn per_joint(v: &PerJoint) -> String {
    match v {
        PerJoint::One(x) => sig(*x),
        PerJoint::Each(xs) => {
            let xs: Vec<String> = xs.iter().map(|&x| sig(x)).collect();
            format!("diag({})", xs.join(", "))
        }
    }
}

fn verdict(holds: bool) -> String {
    if holds { "holds" } else { "FAILS" }.to_string()
}

/// "conditions 1 and 2 hold and 3 and 4 fail", "all four conditions hold", ...
fn summary(a: &Assessment) -> String {
    let pick = |want: bool| -> Vec<String> {
        a.conditions
            .iter()
            .filter(|c| c.holds == want)
            .map(|c| c.number.to_string())
            .collect()
    };
    let (hold, fail) = (pick(true), pick(false));
    let list = |v: &[String]| match v {
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
        [] => String::new(),
    };
    match (hold.len(), fail.len()) {
        (_, 0) => "all four conditions hold".into(),
        (0, _) => "all four conditions fail".into(),
        (1, _) => format!("condition {} holds and {} fail", list(&hold), list(&fail)),
        (_, 1) => format!("conditions {} hold and {} fails", list(&hold), list(&fail)),
        _ => format!("conditions {} hold and {} fail", list(&hold), list(&fail)),
    }
}

/// Left-aligned columns separated by two spaces; widths count what a terminal shows (combining
/// marks take no column). A row with only its first cell is a heading and sets no width.
fn table(rows: &[[String; 4]]) -> String {
    let width = |s: &str| {
        s.chars()
            .filter(|c| !('\u{0300}'..='\u{036f}').contains(c))
            .count()
    };
    let is_heading = |r: &[String; 4]| r[1..].iter().all(String::is_empty);
    let widths: [usize; 4] = std::array::from_fn(|col| {
        rows.iter()
            .filter(|r| !is_heading(r))
            .map(|r| width(&r[col]))
            .max()
            .unwrap_or(0)
    });
    let mut out = String::new();
    for r in rows {
        let mut line = String::new();
        for (col, cell) in r.iter().enumerate() {
            line.push_str(cell);
            if col + 1 < r.len() {
                line.push_str(&" ".repeat(widths[col].saturating_sub(width(cell)) + 2));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// `x` to [`SIGNIFICANT_DIGITS`] significant digits, trailing zeros dropped; plain notation from
/// 1e-3 to 1e6, scientific outside.
fn sig(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".into();
    }
    let exponent = x.abs().log10().floor() as i32;
    if (-3..6).contains(&exponent) {
        let decimals = (SIGNIFICANT_DIGITS - 1 - exponent).max(0) as usize;
        trim_zeros(&format!("{x:.decimals$}"))
    } else {
        let text = format!("{x:.*e}", (SIGNIFICANT_DIGITS - 1) as usize);
        let (mantissa, exp) = text.split_once('e').unwrap_or((&text, "0"));
        format!("{}e{exp}", trim_zeros(mantissa))
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::conditions::{assess, Options};
    use crate::scenario::ValidScenario;

    #[test]
    fn significant_figures() {
        assert_eq!(sig(1.0), "1");
        assert_eq!(sig(14400.0), "14400");
        assert_eq!(sig(0.115364_1234), "0.115364");
        assert_eq!(sig(-2853.4567), "-2853.46");
        assert_eq!(sig(1.6e5), "160000");
        assert_eq!(sig(1.234567e7), "1.23457e7");
        assert_eq!(sig(-0.0), "0");
        assert_eq!(sig(2.5e-5), "2.5e-5");
    }

    #[test]
    fn summaries_read_as_sentences() {
        let a = assess(&ValidScenario::default(), &Options::default()).unwrap();
        let mut paper = a.paper.clone().unwrap();
        assert_eq!(summary(&paper), "conditions 1 and 2 hold and 3 and 4 fail");
        paper.conditions[2].holds = true;
        assert_eq!(summary(&paper), "conditions 1, 2 and 3 hold and 4 fails");
        paper.conditions[0].holds = false;
        paper.conditions[1].holds = false;
        assert_eq!(summary(&paper), "condition 3 holds and 1, 2 and 4 fail");
        assert_eq!(summary(&a.computed), "all four conditions fail");
    }
}
