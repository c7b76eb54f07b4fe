//! Procedural meshes of the bearing, in millimetres, the bearing axis along +z.
//!
//! Rings are lathed from their cross-section profile (r, z) with the raceway groove as a circular
//! arc of the groove radius; balls are UV spheres; the cage is two side rings joined by bars
//! between the pockets; the shaft is a cylinder with a key flat so its rotation shows.

use std::f32::consts::TAU;

use bytemuck::{Pod, Zeroable};

/// A mesh vertex. Keep in sync with `VertexInput` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position, mm.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
}

/// Triangles: vertices and indices.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle indices (counter-clockwise seen from outside).
    pub indices: Vec<u32>,
}

impl Mesh {
    fn push(&mut self, p: [f32; 3], n: [f32; 3]) -> u32 {
        self.vertices.push(Vertex {
            position: p,
            normal: n,
        });
        (self.vertices.len() - 1) as u32
    }

    /// Appends another mesh.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// Axis-aligned bounds (min, max), mm.
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v.position[k]);
                hi[k] = hi[k].max(v.position[k]);
            }
        }
        (lo, hi)
    }
}

/// A point of a lathe profile: radius, axial position (mm) and the outward 2D normal (n_r, n_z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Radius, mm.
    pub r: f32,
    /// Axial position, mm.
    pub z: f32,
    /// Normal, radial component.
    pub nr: f32,
    /// Normal, axial component.
    pub nz: f32,
}

/// Revolves profile segments about the z axis. `segments` is a list of polylines; each is
/// smooth along itself (normals interpolated), with hard edges between polylines.
pub fn lathe(segments: &[Vec<ProfilePoint>], slices: usize) -> Mesh {
    let mut m = Mesh::default();
    for seg in segments {
        if seg.len() < 2 {
            continue;
        }
        let base = m.vertices.len() as u32;
        let rows = seg.len() as u32;
        for i in 0..=slices {
            let a = TAU * i as f32 / slices as f32;
            let (s, c) = a.sin_cos();
            for p in seg {
                m.push([p.r * c, p.r * s, p.z], [p.nr * c, p.nr * s, p.nz]);
            }
        }
        for i in 0..slices as u32 {
            for k in 0..rows - 1 {
                let a = base + i * rows + k;
                let b = base + (i + 1) * rows + k;
                // Orientation: profile runs so that (slice direction × profile direction) points
                // along the normal; `fix_winding` below makes it consistent either way.
                m.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
            }
        }
    }
    fix_winding(&mut m);
    m
}

/// Flips triangles whose geometric normal disagrees with their vertex normals, so that every
/// face is counter-clockwise seen from outside (back-face culling and the section caps rely on
/// it).
fn fix_winding(m: &mut Mesh) {
    for t in m.indices.chunks_exact_mut(3) {
        let p = |i: u32| glam::Vec3::from(m.vertices[i as usize].position);
        let n = |i: u32| glam::Vec3::from(m.vertices[i as usize].normal);
        let g = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        if g.dot(n(t[0]) + n(t[1]) + n(t[2])) < 0.0 {
            t.swap(1, 2);
        }
    }
}

fn line(a: (f32, f32), b: (f32, f32), steps: usize) -> Vec<ProfilePoint> {
    let (dr, dz) = (b.0 - a.0, b.1 - a.1);
    let len = (dr * dr + dz * dz).sqrt().max(1e-9);
    // Normal: the profile is walked with the solid on the left, so the outward normal is the
    // direction rotated clockwise.
    let (nr, nz) = (dz / len, -dr / len);
    (0..=steps)
        .map(|i| {
            let t = i as f32 / steps as f32;
            ProfilePoint {
                r: a.0 + t * dr,
                z: a.1 + t * dz,
                nr,
                nz,
            }
        })
        .collect()
}

/// A circular arc about (rc, zc) of radius `radius` from angle a0 to a1 (angles in the (r, z)
/// plane from +r), normals pointing away from the centre when `convex`, towards it otherwise.
fn arc(
    rc: f32,
    zc: f32,
    radius: f32,
    a0: f32,
    a1: f32,
    steps: usize,
    convex: bool,
) -> Vec<ProfilePoint> {
    (0..=steps)
        .map(|i| {
            let a = a0 + (a1 - a0) * i as f32 / steps as f32;
            let (s, c) = a.sin_cos();
            let sign = if convex { 1.0 } else { -1.0 };
            ProfilePoint {
                r: rc + radius * c,
                z: zc + radius * s,
                nr: sign * c,
                nz: sign * s,
            }
        })
        .collect()
}

/// Dimensions of a ring, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingDims {
    /// Radius of the surface away from the balls (outside for the outer ring, bore for the
    /// inner ring).
    pub back_radius: f32,
    /// Radius of the shoulders next to the groove.
    pub land_radius: f32,
    /// Radius of the groove bottom (raceway), d/2.
    pub raceway_radius: f32,
    /// Groove (cross-section) radius r.
    pub groove_radius: f32,
    /// Ring width.
    pub width: f32,
}

/// The outer ring: the groove faces inwards (towards the axis).
pub fn outer_ring(d: &RingDims, slices: usize) -> Mesh {
    let hw = 0.5 * d.width;
    // Groove centre of curvature: inside the raceway by the groove radius.
    let rc = d.raceway_radius - d.groove_radius;
    let dz = (d.groove_radius.powi(2) - (d.land_radius - rc).powi(2))
        .max(0.0)
        .sqrt();
    let a_edge = (dz).atan2(d.land_radius - rc);
    lathe(
        &[
            line((d.back_radius, -hw), (d.back_radius, hw), 1),
            line((d.back_radius, hw), (d.land_radius, hw), 1),
            line((d.land_radius, hw), (d.land_radius, dz), 1),
            arc(rc, 0.0, d.groove_radius, a_edge, -a_edge, 10, false),
            line((d.land_radius, -dz), (d.land_radius, -hw), 1),
            line((d.land_radius, -hw), (d.back_radius, -hw), 1),
        ],
        slices,
    )
}

/// The inner ring: the groove faces outwards.
pub fn inner_ring(d: &RingDims, slices: usize) -> Mesh {
    let hw = 0.5 * d.width;
    let rc = d.raceway_radius + d.groove_radius;
    let dz = (d.groove_radius.powi(2) - (rc - d.land_radius).powi(2))
        .max(0.0)
        .sqrt();
    let a_edge = std::f32::consts::PI - dz.atan2(rc - d.land_radius);
    lathe(
        &[
            line((d.back_radius, hw), (d.back_radius, -hw), 1),
            line((d.back_radius, -hw), (d.land_radius, -hw), 1),
            line((d.land_radius, -hw), (d.land_radius, -dz), 1),
            arc(
                rc,
                0.0,
                d.groove_radius,
                -a_edge,
                -std::f32::consts::TAU + a_edge,
                10,
                false,
            ),
            line((d.land_radius, dz), (d.land_radius, hw), 1),
            line((d.land_radius, hw), (d.back_radius, hw), 1),
        ],
        slices,
    )
}

/// A UV sphere of radius `radius` centred at the origin.
pub fn sphere(radius: f32, stacks: usize, slices: usize) -> Mesh {
    let mut m = Mesh::default();
    for i in 0..=stacks {
        let v = std::f32::consts::PI * i as f32 / stacks as f32;
        let (sv, cv) = v.sin_cos();
        for j in 0..=slices {
            let u = TAU * j as f32 / slices as f32;
            let (su, cu) = u.sin_cos();
            let n = [sv * cu, sv * su, cv];
            m.push([radius * n[0], radius * n[1], radius * n[2]], n);
        }
    }
    let row = slices as u32 + 1;
    for i in 0..stacks as u32 {
        for j in 0..slices as u32 {
            let a = i * row + j;
            let b = a + row;
            m.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    fix_winding(&mut m);
    m
}

/// A box with half-extents `h` centred at `c`, rotated by `angle` about z.
pub fn boxed(c: [f32; 3], h: [f32; 3], angle: f32) -> Mesh {
    let rot = glam::Mat3::from_rotation_z(angle);
    let centre = glam::Vec3::from(c);
    let half = glam::Vec3::from(h);
    let mut m = Mesh::default();
    // (normal, u, v) of each face, u × v = normal.
    let faces = [
        (glam::Vec3::X, glam::Vec3::Y, glam::Vec3::Z),
        (glam::Vec3::NEG_X, glam::Vec3::Z, glam::Vec3::Y),
        (glam::Vec3::Y, glam::Vec3::Z, glam::Vec3::X),
        (glam::Vec3::NEG_Y, glam::Vec3::X, glam::Vec3::Z),
        (glam::Vec3::Z, glam::Vec3::X, glam::Vec3::Y),
        (glam::Vec3::NEG_Z, glam::Vec3::Y, glam::Vec3::X),
    ];
    for (n, u, v) in faces {
        let base = m.vertices.len() as u32;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let local = (n + a * u + b * v) * half;
            let p = centre + rot * local;
            m.push(p.to_array(), (rot * n).to_array());
        }
        m.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    fix_winding(&mut m);
    m
}

/// A crown (snap) cage for `ball_count` balls of radius `ball_radius` on a pitch radius
/// `pitch_radius`, as polymer bearings use: a ring behind the balls (towards −z) and a prong
/// between each pair of pockets, open towards the viewer of the front view. Ball 0's pocket is at
/// model angle 0 (the mesh turns with the cage angle).
pub fn cage(ball_count: usize, ball_radius: f32, pitch_radius: f32, slices: usize) -> Mesh {
    let t = 0.22 * ball_radius; // radial half-thickness
    let back = ball_radius * 1.08;
    let ring_w = 0.3 * ball_radius;
    let mut m = lathe(
        &[
            line(
                (pitch_radius + t, -back - ring_w),
                (pitch_radius + t, -back),
                1,
            ),
            line((pitch_radius + t, -back), (pitch_radius - t, -back), 1),
            line(
                (pitch_radius - t, -back),
                (pitch_radius - t, -back - ring_w),
                1,
            ),
            line(
                (pitch_radius - t, -back - ring_w),
                (pitch_radius + t, -back - ring_w),
                1,
            ),
        ],
        slices,
    );
    let spacing = TAU / ball_count as f32;
    let gap = (pitch_radius * spacing - 2.2 * ball_radius).max(0.2 * ball_radius);
    let prong_front = 0.55 * ball_radius;
    for j in 0..ball_count {
        // Model angle a maps to the world direction (sin a, −cos a) (see `scene`).
        let a = (j as f32 + 0.5) * spacing;
        let (s, c) = a.sin_cos();
        let zc = 0.5 * (prong_front - back);
        let hz = 0.5 * (prong_front + back);
        m.append(&boxed(
            [pitch_radius * s, -pitch_radius * c, zc],
            [0.5 * gap, t, hz],
            a,
        ));
    }
    m
}

/// A shaft of radius `radius` and length `length` along z, with a key flat at angle 0
/// (pointing along −y at zero shaft angle) so that its rotation is visible.
pub fn shaft(radius: f32, length: f32, slices: usize) -> Mesh {
    let hl = 0.5 * length;
    let mut m = lathe(
        &[
            line((radius, -hl), (radius, hl), 1),
            line((radius, hl), (0.0, hl), 1),
            line((0.0, -hl), (radius, -hl), 1),
        ],
        slices,
    );
    // A key: a small box along the shaft, outside the bearing's width.
    m.append(&boxed(
        [0.0, -radius, 0.75 * hl],
        [0.25 * radius, 0.18 * radius, 0.2 * hl],
        0.0,
    ));
    m
}

/// A unit quad in the xy plane, centred, facing +z: used for the trail ribbon and markers.
pub fn quad() -> Mesh {
    let mut m = Mesh::default();
    for (x, y) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
        m.push([x, y, 0.0], [0.0, 0.0, 1.0]);
    }
    m.indices.extend_from_slice(&[0, 1, 2, 0, 2, 3]);
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dims() -> RingDims {
        RingDims {
            back_radius: 20.0,
            land_radius: 14.36,
            raceway_radius: 15.13,
            groove_radius: 3.34,
            width: 12.0,
        }
    }

    /// The outer ring spans its radii and width, and its groove bottom reaches the raceway.
    #[test]
    fn outer_ring_has_its_dimensions() {
        let m = outer_ring(&dims(), 64);
        let (lo, hi) = m.bounds();
        assert!(
            (hi[0] - 20.0).abs() < 1e-3 && (lo[2] + 6.0).abs() < 1e-4 && (hi[2] - 6.0).abs() < 1e-4
        );
        // In the ring's mid-plane the innermost vertices are the groove bottom, which is the
        // raceway (15.13 mm); nothing of the ring comes nearer the axis there. (The fold used
        // to be `f32::max` from infinity: always infinite, an assertion that could not fail.)
        let min_r_at_centre = m
            .vertices
            .iter()
            .filter(|v| v.position[2].abs() < 1e-3)
            .map(|v| (v.position[0].powi(2) + v.position[1].powi(2)).sqrt())
            .fold(f32::INFINITY, f32::min);
        assert!(
            (min_r_at_centre - 15.13).abs() < 1e-3,
            "groove bottom at {min_r_at_centre}"
        );
    }

    /// Every triangle faces outwards (its winding agrees with its normals) and normals are unit.
    #[test]
    fn meshes_are_consistently_wound() {
        for m in [
            outer_ring(&dims(), 32),
            inner_ring(
                &RingDims {
                    back_radius: 8.5,
                    land_radius: 11.64,
                    raceway_radius: 10.87,
                    groove_radius: 2.48,
                    width: 12.0,
                },
                32,
            ),
            sphere(2.13, 12, 24),
            cage(10, 2.13, 13.0, 32),
            shaft(8.0, 36.0, 32),
        ] {
            for v in &m.vertices {
                let n = glam::Vec3::from(v.normal).length();
                assert!((n - 1.0).abs() < 1e-4, "normal length {n}");
            }
            for t in m.indices.chunks_exact(3) {
                let p = |i: u32| glam::Vec3::from(m.vertices[i as usize].position);
                let n = |i: u32| glam::Vec3::from(m.vertices[i as usize].normal);
                let g = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
                assert!(g.dot(n(t[0]) + n(t[1]) + n(t[2])) >= 0.0);
            }
        }
    }
}
