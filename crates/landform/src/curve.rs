//! Remap curves: the first document's AnimationCurve, as a monotone cubic through key points.
//!
//! Between keys the curve is a cubic Hermite segment whose tangents follow Fritsch and Carlson
//! (1980): where the keys do not rise or fall, the curve does not either, so a flat run of keys
//! gives a true plateau and a steep run exaggerates peaks without overshooting. Outside the keys
//! the curve holds the end values.

/// A monotone cubic remap curve. Build one with [`Curve::new`]; the keys are validated there.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Per segment, the cubic `c0 + d * (c1 + d * (c2 + d * c3))` in `d = x - xs[i]`.
    segments: Vec<[f64; 4]>,
}

/// Why a list of keys is not a curve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CurveError {
    /// Fewer than two keys.
    #[error("a curve needs at least 2 keys, got {0}")]
    TooFewKeys(usize),
    /// A key is NaN or infinite.
    #[error("key {index} is not finite")]
    NotFinite {
        /// Index of the key.
        index: usize,
    },
    /// Key inputs must strictly increase.
    #[error(
        "key inputs must increase strictly, but key {index} ({x}) is not above the one before it"
    )]
    NotIncreasing {
        /// Index of the offending key.
        index: usize,
        /// Its input value.
        x: f64,
    },
}

impl Curve {
    /// A curve through `keys`, each `[input, output]`, inputs strictly increasing.
    ///
    /// # Errors
    /// If there are fewer than two keys, a key is not finite, or inputs do not increase.
    pub fn new(keys: &[[f64; 2]]) -> Result<Self, CurveError> {
        if keys.len() < 2 {
            return Err(CurveError::TooFewKeys(keys.len()));
        }
        for (index, k) in keys.iter().enumerate() {
            if !k[0].is_finite() || !k[1].is_finite() {
                return Err(CurveError::NotFinite { index });
            }
            if index > 0 && k[0] <= keys[index - 1][0] {
                return Err(CurveError::NotIncreasing { index, x: k[0] });
            }
        }
        let xs: Vec<f64> = keys.iter().map(|k| k[0]).collect();
        let ys: Vec<f64> = keys.iter().map(|k| k[1]).collect();
        let n = xs.len();
        let secants: Vec<f64> = (0..n - 1)
            .map(|i| (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]))
            .collect();
        let mut tangents = vec![0.0; n];
        tangents[0] = secants[0];
        tangents[n - 1] = secants[n - 2];
        for i in 1..n - 1 {
            tangents[i] = if secants[i - 1] * secants[i] <= 0.0 {
                0.0
            } else {
                (secants[i - 1] + secants[i]) / 2.0
            };
        }
        // Fritsch-Carlson: limit the tangents so each segment stays monotone.
        for i in 0..n - 1 {
            if secants[i] == 0.0 {
                tangents[i] = 0.0;
                tangents[i + 1] = 0.0;
                continue;
            }
            let a = tangents[i] / secants[i];
            let b = tangents[i + 1] / secants[i];
            let r = a * a + b * b;
            if r > 9.0 {
                let t = 3.0 / r.sqrt();
                tangents[i] = t * a * secants[i];
                tangents[i + 1] = t * b * secants[i];
            }
        }
        // The Hermite segment between keys i and i+1, expanded into powers of (x - xs[i]).
        let segments = (0..n - 1)
            .map(|i| {
                let h = xs[i + 1] - xs[i];
                let (m0, m1, s) = (tangents[i], tangents[i + 1], secants[i]);
                [
                    ys[i],
                    m0,
                    (3.0 * s - 2.0 * m0 - m1) / h,
                    (m0 + m1 - 2.0 * s) / (h * h),
                ]
            })
            .collect();
        Ok(Self { xs, ys, segments })
    }

    /// The identity on [0, 1].
    #[must_use]
    pub fn identity() -> Self {
        Self::new(&[[0.0, 0.0], [1.0, 1.0]]).expect("two increasing finite keys")
    }

    /// The curve's value at `x`; the end values outside the keys.
    #[must_use]
    pub fn eval(&self, x: f64) -> f64 {
        let n = self.xs.len();
        if x <= self.xs[0] {
            return self.ys[0];
        }
        if x >= self.xs[n - 1] {
            return self.ys[n - 1];
        }
        // Keys are few (a handful): counting the inner keys at or below x finds the segment
        // without a data-dependent branch, which a binary search or a scan would mispredict.
        let i = self.xs[1..n - 1].iter().filter(|&&k| k <= x).count();
        let d = x - self.xs[i];
        let [c0, c1, c2, c3] = self.segments[i];
        c0 + d * (c1 + d * (c2 + d * c3))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_keys_and_holds_ends() {
        let c = Curve::new(&[[0.0, 0.0], [0.4, 0.1], [1.0, 1.0]]).unwrap();
        assert_eq!(c.eval(0.0), 0.0);
        assert!((c.eval(0.4) - 0.1).abs() < 1e-12);
        assert_eq!(c.eval(1.0), 1.0);
        assert_eq!(c.eval(-3.0), 0.0);
        assert_eq!(c.eval(7.0), 1.0);
    }

    #[test]
    fn flat_keys_give_a_plateau() {
        let c = Curve::new(&[[0.0, 0.0], [0.3, 0.2], [0.7, 0.2], [1.0, 1.0]]).unwrap();
        for i in 0..=100 {
            let x = 0.3 + 0.4 * f64::from(i) / 100.0;
            assert!((c.eval(x) - 0.2).abs() < 1e-12, "plateau broken at {x}");
        }
    }

    #[test]
    fn monotone_keys_give_a_monotone_curve() {
        let c = Curve::new(&[[0.0, 0.0], [0.1, 0.8], [0.2, 0.81], [1.0, 1.0]]).unwrap();
        let mut last = f64::NEG_INFINITY;
        for i in 0..=10_000 {
            let y = c.eval(f64::from(i) / 10_000.0);
            assert!(y >= last, "curve fell at step {i}");
            last = y;
        }
    }

    #[test]
    fn bad_keys_are_refused() {
        assert_eq!(Curve::new(&[[0.0, 0.0]]), Err(CurveError::TooFewKeys(1)));
        assert_eq!(
            Curve::new(&[[0.0, 0.0], [0.0, 1.0]]),
            Err(CurveError::NotIncreasing { index: 1, x: 0.0 })
        );
        assert_eq!(
            Curve::new(&[[0.0, f64::NAN], [1.0, 1.0]]),
            Err(CurveError::NotFinite { index: 0 })
        );
    }
}
