//! Daylight: the sun's place at a time of day, the clear sky's colour in any direction
//! (Preetham, Shirley and Smits 1999: Perez's luminance distribution with the zenith's
//! luminance and chromaticity fitted to turbidity and the sun's height), the sunlight that
//! gets through the air, and the sky's light on the ground.
//!
//! The same sky colours the sky pass, the fog (aerial perspective: distant ground fades into
//! the sky behind it, warm towards the sun and blue away from it) and the ambient light, so
//! all three move together with the sun. The model holds for a sun above the horizon; below
//! it the sky dims through twilight to night.

use glam::Vec3;

/// Latitude of the explorer's sun path, degrees north.
pub const LATITUDE: f32 = 45.0;

/// The sun's declination, degrees: a day in early May or early August (sunrise near 05:20,
/// noon 64° high at [`LATITUDE`]).
pub const DECLINATION: f32 = 16.0;

/// How bright the sky shows: sky luminance (kcd/m²) times this is the tone curve's input.
const EXPOSURE: f32 = 0.11;

/// The sun's azimuth (degrees clockwise from north) and elevation (degrees) at `hours` local
/// solar time (12.0 is noon), at [`LATITUDE`] on a day of [`DECLINATION`].
#[must_use]
pub fn sun_at(hours: f32) -> (f32, f32) {
    let (lat, dec) = (LATITUDE.to_radians(), DECLINATION.to_radians());
    let h = ((hours - 12.0) * 15.0).to_radians();
    let elevation = (lat.sin() * dec.sin() + lat.cos() * dec.cos() * h.cos()).asin();
    let azimuth = (-h.sin()).atan2(dec.tan() * lat.cos() - lat.sin() * h.cos());
    (
        azimuth.to_degrees().rem_euclid(360.0),
        elevation.to_degrees(),
    )
}

/// Parses `HH:MM` (00:00 to 24:00) into hours.
///
/// # Errors
/// A message saying what is wrong with `s`.
pub fn parse_time(s: &str) -> Result<f32, String> {
    let bad = || format!("`{s}` is not a time of day HH:MM (00:00 to 24:00)");
    let (h, m) = s.split_once(':').ok_or_else(bad)?;
    let (h, m): (u32, u32) = (h.parse().map_err(|_| bad())?, m.parse().map_err(|_| bad())?);
    if m >= 60 || h > 24 || (h == 24 && m > 0) {
        return Err(bad());
    }
    Ok(h as f32 + m as f32 / 60.0)
}

/// One frame's daylight, for the shaders and the CPU alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Daylight {
    /// Perez's coefficients A to E, each for (Y, x, y).
    perez: [[f32; 3]; 5],
    /// The zenith's (Y, x, y), Y already divided by Perez's function at the zenith.
    zenith: [f32; 3],
    /// How much of the sky's daytime brightness is left (twilight: 1 by day, 0 at night).
    day: f32,
    /// The sun's direction.
    sun: Vec3,
    /// The sunlight's colour and strength on the ground (linear RGB).
    pub sun_colour: [f32; 3],
    /// The sky's light on ground facing up and on ground facing the horizon (linear RGB).
    pub ambient: ([f32; 3], [f32; 3]),
}

/// Perez's distribution at a view `cos_theta` (from the zenith) and angle `gamma` from the sun.
fn perez(k: &[[f32; 3]; 5], c: usize, cos_theta: f32, gamma: f32) -> f32 {
    let [a, b, cc, d, e] = [k[0][c], k[1][c], k[2][c], k[3][c], k[4][c]];
    (1.0 + a * (b / cos_theta.max(0.02)).exp())
        * (1.0 + cc * (d * gamma).exp() + e * gamma.cos().powi(2))
}

/// CIE xyY to linear sRGB.
fn xyy_to_rgb(big_y: f32, x: f32, y: f32) -> Vec3 {
    let y = y.max(1e-4);
    let (cx, cz) = (x / y * big_y, (1.0 - x - y) / y * big_y);
    Vec3::new(
        3.2406 * cx - 1.5372 * big_y - 0.4986 * cz,
        -0.9689 * cx + 1.8758 * big_y + 0.0415 * cz,
        0.0557 * cx - 0.2040 * big_y + 1.0570 * cz,
    )
    .max(Vec3::ZERO)
}

impl Daylight {
    /// The daylight of a sun towards `sun` through air of `turbidity` (2 very clear, 3 clear,
    /// 6 hazy, 10 thick haze).
    #[must_use]
    pub fn new(sun: Vec3, turbidity: f32) -> Self {
        let t = turbidity.clamp(1.7, 10.0);
        let sun = sun.normalize();
        // The model holds to the horizon: below it the sky keeps the shape of a sun just
        // above it and dims by `day`.
        let theta = sun.y.clamp(-1.0, 1.0).acos().min(88.5f32.to_radians());
        let coefficients = [
            [
                0.1787 * t - 1.4630,
                -0.0193 * t - 0.2592,
                -0.0167 * t - 0.2608,
            ],
            [
                -0.3554 * t + 0.4275,
                -0.0665 * t + 0.0008,
                -0.0950 * t + 0.0092,
            ],
            [
                -0.0227 * t + 5.3251,
                -0.0004 * t + 0.2125,
                -0.0079 * t + 0.2102,
            ],
            [
                0.1206 * t - 2.5771,
                -0.0641 * t - 0.8989,
                -0.0441 * t - 1.6537,
            ],
            [
                -0.0670 * t + 0.3703,
                -0.0033 * t + 0.0452,
                -0.0109 * t + 0.0529,
            ],
        ];
        let chi = (4.0 / 9.0 - t / 120.0) * (std::f32::consts::PI - 2.0 * theta);
        let zenith_y = ((4.0453 * t - 4.9710) * chi.tan() - 0.2155 * t + 2.4192).max(0.05);
        let th = [theta.powi(3), theta.powi(2), theta, 1.0];
        let chroma = |m: [[f32; 4]; 3]| {
            let row = |r: [f32; 4]| r.iter().zip(th).map(|(a, b)| a * b).sum::<f32>();
            t * t * row(m[0]) + t * row(m[1]) + row(m[2])
        };
        let zx = chroma([
            [0.00166, -0.00375, 0.00209, 0.0],
            [-0.02903, 0.06377, -0.03202, 0.00394],
            [0.11693, -0.21196, 0.06052, 0.25886],
        ]);
        let zy = chroma([
            [0.00275, -0.00610, 0.00317, 0.0],
            [-0.04214, 0.08970, -0.04153, 0.00516],
            [0.15346, -0.26756, 0.06670, 0.26688],
        ]);
        let zenith = [
            zenith_y / perez(&coefficients, 0, 1.0, theta),
            zx / perez(&coefficients, 1, 1.0, theta),
            zy / perez(&coefficients, 2, 1.0, theta),
        ];
        let elevation = sun.y.asin().to_degrees();
        let day = smoothstep(-6.0, 4.0, elevation);
        // Sunlight through the air: Rayleigh and aerosol optical depths at 680, 550 and
        // 440 nm (the aerosol's growing with turbidity) over the relative air mass (Kasten
        // and Young 1989), normalised to a sun overhead.
        let tau = Vec3::new(0.043, 0.098, 0.236) + Vec3::new(0.022, 0.030, 0.040) * t;
        let h = elevation.max(-2.0);
        let mass = 1.0 / ((h.max(0.0)).to_radians().sin() + 0.50572 * (h + 6.07995).powf(-1.6364));
        let through = (-tau * (mass - 1.0)).exp() * smoothstep(-1.5, 1.5, elevation);
        let sun_colour = (through * 1.05).to_array();
        let mut light = Self {
            perez: coefficients,
            zenith,
            day,
            sun,
            sun_colour,
            ambient: ([0.0; 3], [0.0; 3]),
        };
        light.ambient = light.sky_light();
        light
    }

    /// The sky's colour seen along the unit `ray` (linear RGB, tone-mapped to 0..1), without
    /// the sun's disc; below the horizon, the horizon's haze.
    #[must_use]
    pub fn sky(&self, ray: Vec3) -> [f32; 3] {
        let ray = ray.normalize();
        let cos_theta = ray.y.max(0.02);
        let gamma = ray.dot(self.sun).clamp(-1.0, 1.0).acos();
        let k = &self.perez;
        let big_y = self.zenith[0] * perez(k, 0, cos_theta, gamma);
        let x = self.zenith[1] * perez(k, 1, cos_theta, gamma);
        let y = self.zenith[2] * perez(k, 2, cos_theta, gamma);
        let rgb = xyy_to_rgb(big_y, x, y) * EXPOSURE * self.day;
        let night = Vec3::new(0.004, 0.007, 0.016);
        ((Vec3::ONE - (-rgb).exp()) + night).to_array()
    }

    /// The sky's light on ground facing up and facing the horizon: the sky averaged over the
    /// hemisphere above each, cosine-weighted (16 azimuths, 8 heights).
    fn sky_light(&self) -> ([f32; 3], [f32; 3]) {
        let mut up = Vec3::ZERO;
        let mut side = Vec3::ZERO;
        let (mut wu, mut ws) = (0.0, 0.0);
        for i in 0..16 {
            let a = (i as f32 + 0.5) / 16.0 * std::f32::consts::TAU;
            for j in 0..8 {
                let el = (j as f32 + 0.5) / 8.0 * std::f32::consts::FRAC_PI_2;
                let ray = Vec3::new(a.sin() * el.cos(), el.sin(), -a.cos() * el.cos());
                let c = Vec3::from_array(self.sky(ray));
                // Solid angle grows with cos(el); up-facing weight sin(el) too.
                up += c * el.sin() * el.cos();
                wu += el.sin() * el.cos();
                // A wall facing north (-Z) sees the rays ahead of it, and the ground below
                // (the ground's light is left out).
                let facing = (-ray.z).max(0.0);
                side += c * facing * el.cos();
                ws += facing * el.cos();
            }
        }
        ((up / wu).to_array(), (side / ws.max(1e-6)).to_array())
    }

    /// What the shaders read, as four vec4s a coefficient row (A..E), then the zenith with
    /// `day` in w.
    #[must_use]
    pub fn uniform(&self) -> [[f32; 4]; 6] {
        let mut out = [[0.0; 4]; 6];
        for (row, k) in out.iter_mut().zip(&self.perez) {
            *row = [k[0], k[1], k[2], 0.0];
        }
        out[5] = [self.zenith[0], self.zenith[1], self.zenith[2], self.day];
        out
    }
}

fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(azimuth: f32, elevation: f32) -> Vec3 {
        let (a, e) = (azimuth.to_radians(), elevation.to_radians());
        Vec3::new(a.sin() * e.cos(), e.sin(), -a.cos() * e.cos())
    }

    #[test]
    fn the_sun_rises_in_the_east_stands_south_at_noon_and_sets_in_the_west() {
        let (az, el) = sun_at(12.0);
        assert!((az - 180.0).abs() < 0.01, "{az}");
        assert!((el - (90.0 - LATITUDE + DECLINATION)).abs() < 0.01, "{el}");
        let (morning, _) = sun_at(7.0);
        let (evening, _) = sun_at(17.0);
        assert!(morning < 120.0 && evening > 240.0, "{morning} {evening}");
        assert!(sun_at(0.0).1 < -20.0 && sun_at(5.0).1 < 2.0 && sun_at(6.0).1 > 5.0);
        // Symmetric about noon.
        assert!((sun_at(9.0).1 - sun_at(15.0).1).abs() < 1e-3);
    }

    #[test]
    fn times_parse_and_bad_ones_are_named() {
        assert_eq!(parse_time("06:30"), Ok(6.5));
        assert_eq!(parse_time("24:00"), Ok(24.0));
        for bad in ["6", "25:00", "12:60", "ab:cd", "24:01", "-1:00"] {
            assert!(parse_time(bad).unwrap_err().contains(bad), "{bad}");
        }
    }

    /// A clear day's sky: blue overhead, paler at the horizon, brightest around the sun; at
    /// sunset the light is redder and dimmer than at noon; at night the sky is dark.
    #[test]
    fn the_sky_is_blue_overhead_bright_near_the_sun_and_red_at_sunset() {
        let noon = Daylight::new(dir(180.0, 50.0), 2.5);
        let zenith = noon.sky(Vec3::Y);
        assert!(zenith[2] > zenith[0] * 1.5, "blue overhead: {zenith:?}");
        let away = noon.sky(dir(0.0, 5.0));
        assert!(
            away[0] > zenith[0],
            "paler towards the horizon: {away:?} {zenith:?}"
        );
        let near_sun = noon.sky(dir(180.0, 40.0));
        let luminance = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        assert!(luminance(near_sun) > luminance(zenith) * 1.2);
        let dusk = Daylight::new(dir(270.0, 3.0), 2.5);
        let (s, d) = (noon.sun_colour, dusk.sun_colour);
        assert!(
            d[0] / d[2] > 2.0 * s[0] / s[2],
            "redder at sunset: {d:?} {s:?}"
        );
        assert!(d[1] < s[1] * 0.7, "dimmer at sunset: {d:?} {s:?}");
        let night = Daylight::new(dir(0.0, -30.0), 2.5);
        assert!(luminance(night.sky(Vec3::Y)) < 0.03 && night.sun_colour == [0.0; 3]);
        assert!(luminance(night.ambient.0) < 0.03);
        // The ambient light is the sky's: bluish by day.
        assert!(noon.ambient.0[2] > noon.ambient.0[0]);
    }
}
