//! The free-fly camera: position, yaw and pitch, and the matrices they make.

use glam::{Mat4, Vec3};

/// A camera at `position` (metres) looking along yaw (radians, 0 = towards -Z, north; positive
/// turns towards +X, east) and pitch (radians, positive looks up, clamped short of vertical).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// World position in metres.
    pub position: glam::DVec3,
    /// Heading in radians.
    pub yaw: f32,
    /// Elevation angle in radians, within ±89°.
    pub pitch: f32,
    /// Vertical field of view in radians.
    pub fov_y: f32,
}

/// Pitch stays this far from straight up or down, so the view never flips.
pub const MAX_PITCH: f32 = 89.0 * std::f32::consts::PI / 180.0;

impl Camera {
    /// A camera at `position` with `yaw` and `pitch` in degrees and a 60° field of view.
    #[must_use]
    pub fn new(position: [f64; 3], yaw_degrees: f32, pitch_degrees: f32) -> Self {
        Self {
            position: glam::DVec3::from_array(position),
            yaw: yaw_degrees.to_radians(),
            pitch: pitch_degrees.to_radians().clamp(-MAX_PITCH, MAX_PITCH),
            fov_y: 60f32.to_radians(),
        }
    }

    /// Unit view direction.
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(sy * cp, sp, -cy * cp)
    }

    /// Unit direction to the camera's right, level with the ground.
    #[must_use]
    pub fn right(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        Vec3::new(cy, 0.0, sy)
    }

    /// Turns by mouse motion in radians, clamping the pitch.
    pub fn turn(&mut self, dyaw: f32, dpitch: f32) {
        self.yaw = (self.yaw + dyaw).rem_euclid(std::f32::consts::TAU);
        self.pitch = (self.pitch + dpitch).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// View-projection for an image of `aspect` (width / height), with the world shifted so
    /// that `origin` is at 0: rendering relative to a nearby origin keeps f32 precise far from
    /// the world's origin. Reversed-Z is not used; the far plane is `far` metres.
    #[must_use]
    pub fn view_proj(&self, origin: glam::DVec3, aspect: f32, far: f32) -> Mat4 {
        let eye = (self.position - origin).as_vec3();
        let view = Mat4::look_to_rh(eye, self.forward(), Vec3::Y);
        let proj = Mat4::perspective_rh(self.fov_y, aspect.max(1e-3), 0.5, far);
        proj * view
    }
}

/// The six planes of a view-projection's frustum, each `(normal, d)` with inside `n·p + d >= 0`.
#[derive(Debug, Clone, Copy)]
pub struct Frustum {
    planes: [glam::Vec4; 6],
}

impl Frustum {
    /// The frustum of `m` (clip = m * world, depth in [0, 1]).
    #[must_use]
    pub fn from_matrix(m: Mat4) -> Self {
        let r = [m.row(0), m.row(1), m.row(2), m.row(3)];
        let planes = [
            r[3] + r[0],
            r[3] - r[0],
            r[3] + r[1],
            r[3] - r[1],
            r[2],
            r[3] - r[2],
        ]
        .map(|p| p / p.truncate().length());
        Self { planes }
    }

    /// Whether the box from `lo` to `hi` is at least partly inside.
    #[must_use]
    pub fn intersects(&self, lo: Vec3, hi: Vec3) -> bool {
        self.planes.iter().all(|p| {
            let n = p.truncate();
            // The box corner farthest along the plane's normal.
            let far = Vec3::new(
                if n.x >= 0.0 { hi.x } else { lo.x },
                if n.y >= 0.0 { hi.y } else { lo.y },
                if n.z >= 0.0 { hi.z } else { lo.z },
            );
            n.dot(far) + p.w >= 0.0
        })
    }
}

/// The nearest point to `(x0, z0)` well inside biome `b` of `world`: its weight at least 0.98
/// there and 200 m away in the four directions, searched on rings 32 m apart out to 20 km
/// (where explorers start a walk in a biome).
#[must_use]
pub fn find_biome(world: &landform::World, b: usize, (x0, z0): (f64, f64)) -> Option<(f64, f64)> {
    let step = 32.0;
    for ring in 0..=625i32 {
        let r = f64::from(ring) * step;
        let points = (ring * 8).max(1);
        for k in 0..points {
            let a = f64::from(k) / f64::from(points) * std::f64::consts::TAU;
            let (x, z) = (x0 + r * a.cos(), z0 + r * a.sin());
            let inside = |x: f64, z: f64| world.sample(x, z).weights[b] >= 0.98;
            if inside(x, z)
                && [(200.0, 0.0), (-200.0, 0.0), (0.0, 200.0), (0.0, -200.0)]
                    .iter()
                    .all(|(dx, dz)| inside(x + dx, z + dz))
            {
                return Some((x, z));
            }
        }
    }
    None
}

/// Something a walk should not start inside: a plant's base `(x, z)` and how far it reaches
/// across the ground from there, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Where it stands, metres.
    pub x: f64,
    /// Where it stands, metres.
    pub z: f64,
    /// How far it reaches from there, metres.
    pub reach: f64,
}

/// Metres a walk's start keeps beyond the reach of every plant: a trunk or a crown closer than
/// this fills much of the view at eye height.
pub const START_CLEARANCE: f64 = 4.0;

/// How far [`clear_spot`] looks from its start, metres.
pub const CLEAR_SEARCH: f64 = 48.0;

/// The nearest point to `start` where `allowed` holds and no obstacle reaches within
/// [`START_CLEARANCE`], searched on rings 1 m apart out to [`CLEAR_SEARCH`] (the start itself
/// first); `None` where there is none.
#[must_use]
pub fn clear_spot(
    (x0, z0): (f64, f64),
    obstacles: &[Obstacle],
    allowed: impl Fn(f64, f64) -> bool,
) -> Option<(f64, f64)> {
    let clear = |x: f64, z: f64| {
        obstacles.iter().all(|o| {
            let room = o.reach + START_CLEARANCE;
            (o.x - x).powi(2) + (o.z - z).powi(2) > room * room
        })
    };
    for ring in 0..=CLEAR_SEARCH as i32 {
        let r = f64::from(ring);
        // About a metre apart along the ring.
        let points = ((r * std::f64::consts::TAU).ceil() as i32).max(1);
        for k in 0..points {
            let a = f64::from(k) / f64::from(points) * std::f64::consts::TAU;
            let (x, z) = (x0 + r * a.cos(), z0 + r * a.sin());
            if clear(x, z) && allowed(x, z) {
                return Some((x, z));
            }
        }
    }
    None
}

/// The lowest eye heights over `ground` (metres) with water at `water` (the sea level, if
/// any), `eye` metres above what is underfoot: walking, the eyes stay above the water as on a
/// shore (wading out over the sea keeps them at its surface); flying, only the ground stops
/// the camera (it may look at the sea floor from under the surface).
#[must_use]
pub fn eye_floors(ground: f64, water: Option<f64>, eye: f64) -> (f64, f64) {
    let underfoot = water.map_or(ground, |w| ground.max(w));
    (underfoot + eye, ground + eye)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walking_keeps_the_eyes_above_the_water() {
        assert_eq!(eye_floors(10.0, Some(0.0), 1.8), (11.8, 11.8));
        assert_eq!(eye_floors(-20.0, Some(0.0), 1.8), (1.8, -18.2));
        assert_eq!(eye_floors(-20.0, None, 1.8), (-18.2, -18.2));
    }

    #[test]
    fn yaw_zero_looks_north_and_pitch_is_clamped() {
        let mut c = Camera::new([0.0, 10.0, 0.0], 0.0, 0.0);
        assert!((c.forward() - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
        c.turn(0.0, 10.0);
        assert!((c.pitch - MAX_PITCH).abs() < 1e-6);
        let east = Camera::new([0.0; 3], 90.0, 0.0);
        assert!((east.forward() - Vec3::X).length() < 1e-6);
    }

    /// The start itself where it is clear; else the nearest clear point, which keeps its room
    /// from every obstacle and satisfies `allowed`; none where obstacles cover the search.
    #[test]
    fn clear_spot_steps_out_of_plants_to_the_nearest_room() {
        let tree = Obstacle {
            x: 1.0,
            z: 0.0,
            reach: 3.0,
        };
        let room = tree.reach + START_CLEARANCE;
        let far = (-room - 10.0, 0.0);
        assert_eq!(clear_spot(far, &[tree], |_, _| true), Some(far));
        let (x, z) = clear_spot((0.0, 0.0), &[tree], |_, _| true).expect("room nearby");
        let d = ((x - 1.0).powi(2) + z * z).sqrt();
        assert!(
            d > room && d < room + 1.5,
            "just out of the tree's room: {d}"
        );
        // The nearest clear ground lies `room - 1` m from the start (straight away from the
        // tree); the rings are a metre apart.
        let from_start = (x * x + z * z).sqrt();
        assert!(
            from_start <= room - 1.0 + 1.0 + 1e-9,
            "the nearest: {from_start}"
        );
        // Only the east is allowed: the point found is there, and clear.
        let (x, z) = clear_spot((0.0, 0.0), &[tree], |x, _| x > 2.0).expect("room east");
        assert!(
            x > 2.0 && ((x - 1.0).powi(2) + z * z).sqrt() > room,
            "{x} {z}"
        );
        let wall: Vec<Obstacle> = (-30..=30)
            .flat_map(|i| (-30..=30).map(move |j| (i, j)))
            .map(|(i, j)| Obstacle {
                x: f64::from(i) * 2.0,
                z: f64::from(j) * 2.0,
                reach: 1.0,
            })
            .collect();
        assert_eq!(clear_spot((0.0, 0.0), &wall, |_, _| true), None);
    }

    #[test]
    fn frustum_keeps_what_is_ahead_and_drops_what_is_behind() {
        let c = Camera::new([0.0, 0.0, 0.0], 0.0, 0.0);
        let f = Frustum::from_matrix(c.view_proj(glam::DVec3::ZERO, 1.5, 1000.0));
        assert!(f.intersects(Vec3::new(-5.0, -5.0, -60.0), Vec3::new(5.0, 5.0, -50.0)));
        assert!(!f.intersects(Vec3::new(-5.0, -5.0, 50.0), Vec3::new(5.0, 5.0, 60.0)));
        assert!(!f.intersects(Vec3::new(-5.0, -5.0, -2000.0), Vec3::new(5.0, 5.0, -1900.0)));
    }
}
