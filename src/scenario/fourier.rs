//! `trajectory.fourier`: its checks (those that need no plant at validation, the lengths against
//! the plant's n at planning) and the [`FourierSeries`] it makes.

use super::error::{check, InvalidValue};
use super::per_joint;
use super::spec::{FourierSpec, TrajectorySpec};
use crate::trajectory::{FourierSeries, MAX_HARMONICS};

const KEY: &str = "trajectory.fourier";

impl FourierSpec {
    /// Every check that needs no plant: no `start` or `travel` beside it (in `trajectory`),
    /// finite numbers, lists of one length L (1 to [`MAX_HARMONICS`]) and one per offset, and
    /// the highest harmonic L·f at most the Nyquist frequency 1/(2 `dt`).
    pub(crate) fn check(&self, trajectory: &TrajectorySpec, dt: f64) -> Result<(), InvalidValue> {
        for (key, given) in [
            ("trajectory.start", &trajectory.start),
            ("trajectory.travel", &trajectory.travel),
        ] {
            if let Some(v) = given {
                return Err(InvalidValue {
                    key: key.into(),
                    value: format!("{} angle(s)", v.len()),
                    expected: format!(
                        "no {key} with {KEY} (the series is the whole q_d(t); its q_d(0) is \
                         offset − Σ_l b_l/(l ω_f))"
                    ),
                });
            }
        }
        let f = self.base_frequency;
        check(
            &format!("{KEY}.base_frequency"),
            f,
            f.is_finite() && f > 0.0,
            "a finite frequency > 0 Hz",
        )?;
        for (j, v) in self.offset.iter().enumerate() {
            check(
                &format!("{KEY}.offset[{j}]"),
                *v,
                v.is_finite(),
                "a finite angle (rad)",
            )?;
        }
        let harmonics = self.check_lists()?;
        let highest = 0.5 / (dt * harmonics as f64);
        check(
            &format!("{KEY}.base_frequency"),
            f,
            f <= highest,
            &format!(
                "at most 1/(2·dt·L) = {} Hz: the highest harmonic, L·f with L = {harmonics}, at \
                 most the Nyquist frequency 1/(2 dt) = {} Hz of dt = {} s",
                crate::format::number(highest),
                crate::format::number(0.5 / dt),
                crate::format::number(dt)
            ),
        )
    }

    /// `sine` and `cosine`: one list per offset, each of the same L harmonics (1 to
    /// [`MAX_HARMONICS`]), every coefficient finite; returns L.
    fn check_lists(&self) -> Result<usize, InvalidValue> {
        let joints = self.offset.len();
        let harmonics = self.sine.first().map_or(0, Vec::len);
        if harmonics == 0 || harmonics > MAX_HARMONICS {
            return Err(InvalidValue {
                key: format!("{KEY}.sine[0]"),
                value: format!("{harmonics} number(s)"),
                expected: format!("1 to {MAX_HARMONICS} coefficients (rad/s), one per harmonic"),
            });
        }
        for (name, lists) in [("sine", &self.sine), ("cosine", &self.cosine)] {
            if lists.len() != joints {
                return Err(InvalidValue {
                    key: format!("{KEY}.{name}"),
                    value: format!("{} list(s)", lists.len()),
                    expected: format!(
                        "{joints} lists, one per joint, as {KEY}.offset has {joints} numbers"
                    ),
                });
            }
            for (j, list) in lists.iter().enumerate() {
                let key = format!("{KEY}.{name}[{j}]");
                if list.len() != harmonics {
                    return Err(InvalidValue {
                        key,
                        value: format!("{} number(s)", list.len()),
                        expected: format!(
                            "{harmonics} coefficients (rad/s), as {KEY}.sine[0]: the same \
                             harmonics on every joint"
                        ),
                    });
                }
                for (l, v) in list.iter().enumerate() {
                    let at = format!("{key}[{l}]");
                    check(&at, *v, v.is_finite(), "a finite coefficient (rad/s)")?;
                }
            }
        }
        Ok(harmonics)
    }

    /// The series for a plant of `n` joints.
    ///
    /// # Errors
    /// `offset`, `sine` or `cosine` not n long; a series [`Self::check`] would refuse.
    pub(crate) fn series(&self, n: usize) -> Result<FourierSeries, InvalidValue> {
        per_joint::check_len(&format!("{KEY}.offset"), &self.offset, n)?;
        for (name, lists) in [("sine", &self.sine), ("cosine", &self.cosine)] {
            if lists.len() != n {
                return Err(InvalidValue {
                    key: format!("{KEY}.{name}"),
                    value: format!("{} list(s)", lists.len()),
                    expected: format!("{n} lists of coefficients, one per joint of the plant"),
                });
            }
        }
        FourierSeries::new(
            self.base_frequency,
            self.offset.clone(),
            self.sine.clone(),
            self.cosine.clone(),
        )
        .map_err(|e| InvalidValue {
            key: KEY.into(),
            value: "the series".into(),
            expected: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::{FourierSpec, Scenario, TrajectorySpec};

    /// A two-joint series of two harmonics at 0.5 Hz that starts at rest.
    fn spec() -> FourierSpec {
        FourierSpec {
            base_frequency: 0.5,
            offset: vec![-1.2, 0.8],
            sine: vec![vec![0.3, -0.3], vec![0.2, -0.2]],
            cosine: vec![vec![0.1, 0.0], vec![-0.1, 0.05]],
        }
    }

    fn scenario(change: impl FnOnce(&mut TrajectorySpec)) -> Scenario {
        let mut s = Scenario::default();
        s.trajectory.fourier = Some(spec());
        change(&mut s.trajectory);
        s
    }

    /// A change to a valid `trajectory`.
    type Change = Box<dyn FnOnce(&mut TrajectorySpec)>;

    fn fourier(t: &mut TrajectorySpec) -> &mut FourierSpec {
        t.fourier.as_mut().unwrap()
    }

    /// Each refusal names its key, and says why.
    #[test]
    fn bad_series_are_refused_by_key() {
        let cases: [(Change, &str, &str); 10] = [
            (
                Box::new(|t| t.start = Some(vec![0.0, 0.0])),
                "trajectory.start",
                "trajectory.fourier",
            ),
            (
                Box::new(|t| t.travel = Some(vec![0.0, 0.0])),
                "trajectory.travel",
                "trajectory.fourier",
            ),
            (
                Box::new(|t| fourier(t).base_frequency = 0.0),
                "trajectory.fourier.base_frequency",
                "> 0",
            ),
            (
                Box::new(|t| fourier(t).base_frequency = 300.0),
                "trajectory.fourier.base_frequency",
                "Nyquist",
            ),
            (
                Box::new(|t| fourier(t).offset[1] = f64::INFINITY),
                "trajectory.fourier.offset[1]",
                "finite",
            ),
            (
                Box::new(|t| fourier(t).sine[1][0] = f64::NAN),
                "trajectory.fourier.sine[1][0]",
                "finite",
            ),
            (
                Box::new(|t| fourier(t).cosine[0].push(1.0)),
                "trajectory.fourier.cosine[0]",
                "2 coefficients",
            ),
            (
                Box::new(|t| {
                    fourier(t).sine.pop();
                }),
                "trajectory.fourier.sine",
                "2 lists",
            ),
            (
                Box::new(|t| fourier(t).sine = vec![vec![], vec![]]),
                "trajectory.fourier.sine[0]",
                "1 to 50",
            ),
            (
                Box::new(|t| fourier(t).sine = vec![vec![0.0; 51], vec![0.0; 51]]),
                "trajectory.fourier.sine[0]",
                "1 to 50",
            ),
        ];
        for (change, key, says) in cases {
            let e = scenario(change).validate().unwrap_err();
            assert_eq!(e.key, key, "{e}");
            assert!(e.to_string().contains(says), "{e}");
        }
        scenario(|_| {}).validate().unwrap();
    }

    /// At dt = 1 ms and L = 2 the highest base frequency is 1/(2·0.001·2) = 250 Hz: accepted
    /// there, refused just above.
    #[test]
    fn the_nyquist_bound_is_inclusive() {
        scenario(|t| fourier(t).base_frequency = 250.0)
            .validate()
            .unwrap();
        let e = scenario(|t| fourier(t).base_frequency = 250.001)
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("250 Hz"), "{e}");
    }

    /// A scenario with `trajectory.fourier` reads back from its JSON as it was, and a file
    /// that omits the key has none (it is skipped when absent).
    #[test]
    fn round_trips_through_json() {
        let s = scenario(|_| {});
        let text = serde_json::to_string(&s).unwrap();
        let back: Scenario = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
        let plain = serde_json::to_value(Scenario::default()).unwrap();
        assert!(plain["trajectory"].get("fourier").is_none(), "{plain}");
    }

    /// A sweep (and anything else that names keys by dotted path) may vary the series.
    #[test]
    fn its_keys_are_scenario_keys() {
        for key in ["base_frequency", "offset", "sine", "cosine"] {
            assert!(
                crate::scenario::has_key(&format!("trajectory.fourier.{key}")),
                "{key}"
            );
        }
        assert!(!crate::scenario::has_key("trajectory.fourier.phase"));
    }

    /// Lengths against the plant's n are checked when planning, naming the key.
    #[test]
    fn lengths_are_checked_against_the_plant() {
        let s = scenario(|_| {}).validate().unwrap();
        assert_eq!(
            s.trajectory(3).unwrap_err().key,
            "trajectory.fourier.offset"
        );
        let tr = s.trajectory(2).unwrap();
        assert_eq!(tr.fourier_series().unwrap().harmonics(), 2);
        // Starts at rest: Σ_l a_jl = 0 on both joints.
        assert!(tr.at(0.0).qd.amax() < 1e-15);
    }
}
