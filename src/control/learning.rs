//! Law (17): d̂_{k+1}(t_i) = d̂_k(t_i) + η z_k(t_i), z = ė + σ e, one value per sample.

use nalgebra::Vector2;

/// The paper's learning law, on the sample grid t_i = i·dt, i = 0..=N.
#[derive(Debug, Clone)]
pub struct PaperLaw {
    eta: f64,
    sigma: f64,
    dhat: Vec<Vector2<f64>>,
    z: Vec<Vector2<f64>>,
}

impl PaperLaw {
    /// d̂ = 0 at every one of `samples` samples.
    pub fn new(eta: f64, sigma: f64, samples: usize) -> Self {
        PaperLaw {
            eta,
            sigma,
            dhat: vec![Vector2::zeros(); samples],
            z: vec![Vector2::zeros(); samples],
        }
    }

    /// d̂_k(t_i), N·m.
    pub fn estimate(&self, i: usize) -> Vector2<f64> {
        self.dhat[i]
    }

    /// Records z_k(t_i) = ė + σ e.
    pub fn record(&mut self, i: usize, e: &Vector2<f64>, ed: &Vector2<f64>) {
        self.z[i] = ed + e * self.sigma;
    }

    /// d̂ ← d̂ + η z at every sample, and forgets z.
    pub fn update(&mut self) {
        for (d, z) in self.dhat.iter_mut().zip(self.z.iter_mut()) {
            *d += *z * self.eta;
            *z = Vector2::zeros();
        }
    }

    /// d̂ at every sample, N·m.
    pub fn estimates(&self) -> &[Vector2<f64>] {
        &self.dhat
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One update adds exactly η(ė + σe) at the recorded sample and nothing elsewhere.
    #[test]
    fn update_adds_eta_z() {
        let mut law = PaperLaw::new(3.0, 120.0, 4);
        law.record(2, &Vector2::new(1e-3, -2e-3), &Vector2::new(0.5, 0.25));
        law.update();
        // 1e-15 relative: three roundings of numbers of order one.
        approx::assert_relative_eq!(
            law.estimate(2),
            Vector2::new(1.86, 0.03),
            max_relative = 1e-14
        );
        assert_eq!(law.estimate(1), Vector2::zeros());
    }
}
