//! The desired trajectory q_d(t) with its analytic derivatives: the paper's rest-to-rest motion,
//! or a periodic Fourier series ([`fourier`]).

use nalgebra::DVector;
use std::f64::consts::{FRAC_PI_2, PI};

pub mod fourier;

pub use fourier::{FourierError, FourierSeries, MAX_HARMONICS};

/// The desired trajectory over a horizon T, for n joints, in one of two shapes:
///
/// - rest to rest ([`Trajectory::new`]), the shape of section 4:
///   q_d,j(t) = start_j + travel_j · (s − sin(2πs)/(2π)), s = t/T, 0 ≤ t ≤ T. Each joint turns
///   by `travel_j`, starting and ending at rest. The paper's is T = 4 s, start = (−π/2, 0) rad,
///   travel = (π/2, π/2) rad (printed as ¼(2πt/4 − sin(2πt/4)));
/// - a finite Fourier series per joint ([`Trajectory::fourier`], [`FourierSeries`]), periodic
///   with the series' base frequency, run for T.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    duration: f64,
    shape: Shape,
}

/// What q_d(t) is made of.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    RestToRest {
        start: DVector<f64>,
        /// travel / (2π), the factor of (2πs − sin 2πs) in the paper's form. For the paper's π/2
        /// it is exactly 0.25 (a power-of-two ratio), so the paper's arithmetic is kept bit for
        /// bit.
        amplitude: DVector<f64>,
    },
    Fourier(FourierSeries),
}

/// Desired position, velocity and acceleration at one instant (n each).
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// q_d, rad.
    pub q: DVector<f64>,
    /// q̇_d, rad/s.
    pub qd: DVector<f64>,
    /// q̈_d, rad/s².
    pub qdd: DVector<f64>,
}

impl Reference {
    /// A reference of `n` zeros, to be filled by [`Trajectory::at_into`].
    pub fn zeros(n: usize) -> Self {
        Reference {
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
        }
    }
}

impl Trajectory {
    /// The paper's start, rad.
    pub const PAPER_START: [f64; 2] = [-FRAC_PI_2, 0.0];
    /// The paper's travel, rad.
    pub const PAPER_TRAVEL: [f64; 2] = [FRAC_PI_2, FRAC_PI_2];
    /// The paper's horizon, s.
    pub const PAPER_DURATION: f64 = 4.0;

    /// A trajectory over `duration` T (s) from `start` by `travel` (rad, one entry per joint;
    /// the lengths must agree, which the scenario checks).
    pub fn new(duration: f64, start: &[f64], travel: &[f64]) -> Self {
        assert_eq!(start.len(), travel.len(), "start and travel lengths");
        Trajectory {
            duration,
            shape: Shape::RestToRest {
                start: DVector::from_column_slice(start),
                amplitude: DVector::from_iterator(
                    travel.len(),
                    travel.iter().map(|t| t / (2.0 * PI)),
                ),
            },
        }
    }

    /// The Fourier series `series` run over `duration` T (s); its joints are the trajectory's.
    pub fn fourier(duration: f64, series: FourierSeries) -> Self {
        Trajectory {
            duration,
            shape: Shape::Fourier(series),
        }
    }

    /// The Fourier series this trajectory follows, if it is one ([`Trajectory::fourier`]).
    pub fn fourier_series(&self) -> Option<&FourierSeries> {
        match &self.shape {
            Shape::Fourier(series) => Some(series),
            Shape::RestToRest { .. } => None,
        }
    }

    /// The trajectory of section 4.
    pub fn paper() -> Self {
        Self::new(
            Self::PAPER_DURATION,
            &Self::PAPER_START,
            &Self::PAPER_TRAVEL,
        )
    }

    /// The horizon T, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        match &self.shape {
            Shape::RestToRest { start, .. } => start.len(),
            Shape::Fourier(series) => series.dof(),
        }
    }

    /// q_d, q̇_d, q̈_d at time `t` (s), written into `out` (allocation-free; `out` has n
    /// entries, as [`Reference::zeros`] makes it).
    pub fn at_into(&self, t: f64, out: &mut Reference) {
        match &self.shape {
            Shape::RestToRest { start, amplitude } => {
                let w = 2.0 * PI / self.duration;
                let (s, c) = (w * t).sin_cos();
                for j in 0..start.len() {
                    let a = amplitude[j];
                    out.q[j] = start[j] + a * (w * t - s);
                    out.qd[j] = a * (w * (1.0 - c));
                    out.qdd[j] = a * (w * w * s);
                }
            }
            Shape::Fourier(series) => series.eval_into(
                t,
                out.q.as_mut_slice(),
                out.qd.as_mut_slice(),
                out.qdd.as_mut_slice(),
            ),
        }
    }

    /// q_d, q̇_d, q̈_d at time `t`, s.
    pub fn at(&self, t: f64) -> Reference {
        let mut r = Reference::zeros(self.dof());
        self.at_into(t, &mut r);
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The printed formula at t = 1.3 s, to rounding.
    #[test]
    fn matches_paper_formula() {
        let t: f64 = 1.3;
        let r = Trajectory::paper().at(t);
        let phase = 2.0 * PI * t / 4.0;
        assert_relative_eq!(
            r.q[0],
            -FRAC_PI_2 + 0.25 * (phase - phase.sin()),
            max_relative = 1e-15
        );
        assert_relative_eq!(r.q[1], 0.25 * (phase - phase.sin()), max_relative = 1e-15);
    }

    /// The paper's travel π/2 gives the printed amplitude ¼ exactly (so its figures keep their
    /// bits), and the general form start + travel·(s − sin(2πs)/(2π)) holds for any n to rounding.
    #[test]
    fn travel_form_matches_for_any_n() {
        let Shape::RestToRest { amplitude, .. } = Trajectory::paper().shape else {
            unreachable!("the paper's trajectory is rest to rest")
        };
        assert_eq!(amplitude[0], 0.25);
        let tr = Trajectory::new(2.0, &[0.1, -0.2, 0.3], &[0.5, -1.0, 2.0]);
        let s: f64 = 0.7 / 2.0;
        let r = tr.at(0.7);
        for (j, (start, travel)) in [(0.1, 0.5), (-0.2, -1.0), (0.3, 2.0)].iter().enumerate() {
            let want = start + travel * (s - (2.0 * PI * s).sin() / (2.0 * PI));
            assert_relative_eq!(r.q[j], want, max_relative = 1e-14);
        }
    }

    /// Rest to rest: zero velocity at both ends, and a net turn of `travel` per joint.
    #[test]
    fn rest_to_rest() {
        let p = Trajectory::new(3.0, &[0.0, 1.0, -1.0], &[0.4, FRAC_PI_2, -0.9]);
        assert!(p.at(0.0).qd.amax() < 1e-15);
        assert!(p.at(p.duration()).qd.amax() < 1e-14);
        let net = p.at(p.duration()).q - p.at(0.0).q;
        for (j, travel) in [0.4, FRAC_PI_2, -0.9].iter().enumerate() {
            assert_relative_eq!(net[j], *travel, max_relative = 1e-14);
        }
    }

    /// The analytic derivatives agree with central differences of the position. h = 1e-5 s gives a
    /// truncation error ~h²·|q'''| ≈ 2.5e-10 and rounding ~1e-16/h ≈ 1e-11; 1e-8 bounds both.
    #[test]
    fn derivatives_match_differences() {
        let p = Trajectory::paper();
        let h = 1e-5;
        for i in 0..=40 {
            let t = 0.1 * f64::from(i);
            let (a, b, r) = (p.at(t - h), p.at(t + h), p.at(t));
            assert!(((b.q - a.q) / (2.0 * h) - r.qd).amax() < 1e-8);
            assert!(((b.qd - a.qd) / (2.0 * h) - r.qdd).amax() < 1e-8);
        }
    }

    /// A Fourier trajectory evaluates to its series, and says which series it is.
    #[test]
    fn fourier_shape_is_its_series() {
        let series = FourierSeries::new(
            0.25,
            vec![0.1, 0.2],
            vec![vec![0.3, 0.1], vec![0.0, -0.2]],
            vec![vec![0.05, 0.0], vec![0.1, 0.1]],
        )
        .unwrap();
        let tr = Trajectory::fourier(4.0, series.clone());
        assert_eq!(tr.dof(), 2);
        assert_eq!(tr.fourier_series(), Some(&series));
        assert_eq!(Trajectory::paper().fourier_series(), None);
        let (mut q, mut qd, mut qdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        series.eval_into(1.7, &mut q, &mut qd, &mut qdd);
        let r = tr.at(1.7);
        assert_eq!(
            (r.q.as_slice(), r.qd.as_slice(), r.qdd.as_slice()),
            (&q[..], &qd[..], &qdd[..])
        );
    }
}
