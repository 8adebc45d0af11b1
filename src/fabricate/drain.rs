//! Escape holes (DESIGN.md §10): a union that encloses a sealed cavity (the shell style's inside,
//! a boundary component facing inward) traps resin or powder. Where the profile forbids that,
//! cylinders are drilled from the outer skin into every cavity, through face tiles and clear of
//! the frame, at the print's lowest and highest points, and subtracted from the bodies they cross
//! and from the union, whose original IDs still name each triangle's body.

use crate::fabricate::bodies::{
    Body, FabricateError, Fabrication, PrintSurface, Role, frame_reach, without_debris,
};
use crate::fabricate::manifold::Manifold;
use crate::fabricate::profile::{Profile, Style};
use crate::mesh::{TriMesh, UnionFind};
use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeMap, HashMap, HashSet};
use std::f64::consts::{PI, TAU};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// A sealed cavity of the union: a boundary component whose outward normal points into a hollow
/// (negative signed volume).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cavity {
    /// The hollow's volume, mm³.
    pub volume: f64,
    /// Genus of its wall.
    pub genus: i64,
    /// The escape holes into it (indices into [`Drainage::holes`]).
    pub holes: Vec<usize>,
}

/// An escape hole along the surface's normal through one face tile: a cylinder countersunk from
/// both sides, narrowest where it crosses the surface.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Hole {
    /// Where its axis crosses the surface, mm, in print coordinates.
    pub position: [f64; 3],
    /// Its axis, a unit vector pointing out of the print.
    pub axis: [f64; 3],
    /// Its narrowest diameter, mm, at the surface: the tessellated solid's flats lie this far
    /// apart, so the hole is at least this wide all through.
    pub diameter: f64,
    /// Its diameter where the countersinks meet the tiles' layers and beyond, mm.
    pub rim_diameter: f64,
    /// Length of the cylinder, mm.
    pub length: f64,
    /// The map face whose tile it passes through.
    pub face: u32,
    /// The cavity it opens (index into [`Drainage::cavities`]).
    pub cavity: usize,
}

/// What became of a print's sealed cavities.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DrainAction {
    /// No sealed cavity, or the profile's process prints them as they are.
    #[default]
    Kept,
    /// Escape holes drilled into every cavity.
    Drilled,
    /// Too few places for escape holes: the cavities stay sealed, and the checks fail.
    NoRoom,
    /// Printed in the solid style instead, which has no cavity.
    Solid,
}

impl fmt::Display for DrainAction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            DrainAction::Kept => "kept",
            DrainAction::Drilled => "drilled",
            DrainAction::NoRoom => "no_room",
            DrainAction::Solid => "solid",
        })
    }
}

/// A drain action name that is none of `kept`, `drilled`, `no_room`, `solid`.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("unknown drain action `{0}`: expected kept, drilled, no_room or solid")]
pub struct UnknownDrainAction(pub String);

impl FromStr for DrainAction {
    type Err = UnknownDrainAction;
    fn from_str(s: &str) -> Result<DrainAction, UnknownDrainAction> {
        match s {
            "kept" => Ok(DrainAction::Kept),
            "drilled" => Ok(DrainAction::Drilled),
            "no_room" => Ok(DrainAction::NoRoom),
            "solid" => Ok(DrainAction::Solid),
            other => Err(UnknownDrainAction(other.to_string())),
        }
    }
}

/// The sealed cavities of a print and the escape holes into them.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Drainage {
    /// What was done about them.
    pub action: DrainAction,
    /// The sealed cavities of the union as the profile's style first built it.
    pub cavities: Vec<Cavity>,
    /// The escape holes drilled.
    pub holes: Vec<Hole>,
    /// The style first built, when the solid policy replaced it.
    pub replaced_style: Option<Style>,
}

/// One sealed cavity of a mesh: its triangles and wall.
#[derive(Clone, Debug)]
pub struct CavityShape {
    /// The triangles of its wall (indices into the mesh).
    pub triangles: Vec<usize>,
    /// The hollow's volume, mm³ (positive).
    pub volume: f64,
    /// Genus of its wall.
    pub genus: i64,
}

/// The components of a closed mesh with their signed volume and genus, in component order.
fn components_of(mesh: &TriMesh) -> Vec<(Vec<usize>, f64, i64)> {
    mesh.components()
        .into_iter()
        .map(|tris| {
            let volume: f64 = tris.iter().map(|&t| mesh.signed_volume(t)).sum();
            let keep: HashSet<usize> = tris.iter().copied().collect();
            let genus = mesh.submesh(|t| keep.contains(&t)).check().components[0]
                .genus
                .unwrap_or(-1);
            (tris, volume, genus)
        })
        .collect()
}

/// The sealed cavities of a closed mesh: its components of negative volume.
pub fn sealed_cavities(mesh: &TriMesh) -> Vec<CavityShape> {
    components_of(mesh)
        .into_iter()
        .filter(|(_, volume, _)| *volume < 0.0)
        .map(|(triangles, volume, genus)| CavityShape {
            triangles,
            volume: -volume,
            genus,
        })
        .collect()
}

/// The generalized winding number of the triangles `tris` of `mesh` about `x`: Σ solid angle
/// / 4π (Van Oosterom and Strackee), 1 inside a closed outward surface, −1 inside a cavity's
/// wall, 0 outside.
pub fn winding_number(mesh: &TriMesh, tris: &[usize], x: DVec3) -> f64 {
    let sum: f64 = tris
        .iter()
        .map(|&t| {
            let [a, b, c] = mesh.corners(t).map(|p| p - x);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let num = a.dot(b.cross(c));
            let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
            2.0 * num.atan2(den)
        })
        .sum();
    sum / (4.0 * PI)
}

/// A closed solid of revolution about an axis, outward facing: rings (offset along the axis from
/// `centre`, radius) in increasing offset, each a polygon of `segments` flats lying `radius` from
/// the axis (its corners farther out), so the solid is at least that wide at every ring; the
/// first and last rings capped.
pub fn revolved(centre: DVec3, axis: DVec3, rings: &[(f64, f64)], segments: u32) -> TriMesh {
    let n = axis.normalize();
    let u = n.any_orthonormal_vector();
    let w = n.cross(u);
    let s = segments.max(3);
    let widen = 1.0 / (PI / s as f64).cos();
    let mut mesh = TriMesh::default();
    for &(offset, radius) in rings {
        for j in 0..s {
            let theta = TAU * j as f64 / s as f64;
            let out = (u * theta.cos() + w * theta.sin()) * (radius * widen);
            mesh.positions.push(centre + n * offset + out);
        }
    }
    let last = rings.len() as u32 - 1;
    let (bottom, top) = (mesh.positions.len() as u32, mesh.positions.len() as u32 + 1);
    mesh.positions.push(centre + n * rings[0].0);
    mesh.positions.push(centre + n * rings[last as usize].0);
    for j in 0..s {
        let k = (j + 1) % s;
        for r in 0..last {
            let (a, b) = (r * s, (r + 1) * s);
            mesh.triangles.push([a + j, a + k, b + k]);
            mesh.triangles.push([a + j, b + k, b + j]);
        }
        mesh.triangles.push([bottom, k, j]);
        mesh.triangles.push([top, last * s + j, last * s + k]);
    }
    mesh
}

/// A closed cylinder about the segment `from`–`to` whose `segments` flats lie `radius` from the
/// axis, outward facing.
pub fn cylinder(from: DVec3, to: DVec3, radius: f64, segments: u32) -> TriMesh {
    let length = (to - from).length();
    revolved(
        from,
        to - from,
        &[(0.0, radius), (length, radius)],
        segments,
    )
}

/// The solid an escape hole removes: narrowest (`radius`) where it crosses the surface, widening
/// by [`COUNTERSINK_SLOPE`] both ways to the depth `sunk`, then straight to `half_length`.
fn countersunk(hole: &Hole, sunk: f64, segments: u32) -> TriMesh {
    let (r, rim) = (hole.diameter / 2.0, hole.rim_diameter / 2.0);
    let half = hole.length / 2.0;
    let rings = [
        (-half, rim),
        (-sunk, rim),
        (0.0, r),
        (sunk, rim),
        (half, rim),
    ];
    let centre = DVec3::from_array(hole.position);
    revolved(centre, DVec3::from_array(hole.axis), &rings, segments)
}

/// Closest distance between segments pq and rs.
pub fn segment_distance(p: DVec3, q: DVec3, r: DVec3, s: DVec3) -> f64 {
    crate::clearance::segment_distance(p, q, r, s).0
}

/// Closest distance from a point to a triangle.
pub fn point_triangle_distance(x: DVec3, tri: [DVec3; 3]) -> f64 {
    (x - closest_point_on_triangle(x, tri)).length()
}

/// The point of a triangle nearest a point (Ericson 5.1.5).
pub fn closest_point_on_triangle(x: DVec3, [a, b, c]: [DVec3; 3]) -> DVec3 {
    let (ab, ac, ax) = (b - a, c - a, x - a);
    let (d1, d2) = (ab.dot(ax), ac.dot(ax));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bx = x - b;
    let (d3, d4) = (ab.dot(bx), ac.dot(bx));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cx = x - c;
    let (d5, d6) = (ab.dot(cx), ac.dot(cx));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * t;
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Closest distance between segment pq and a triangle: zero where the segment passes through it.
pub fn segment_triangle_distance(p: DVec3, q: DVec3, tri: [DVec3; 3]) -> f64 {
    let [a, b, c] = tri;
    let n = (b - a).cross(c - a);
    let (sp, sq) = ((p - a).dot(n), (q - a).dot(n));
    if sp * sq < 0.0 {
        let x = p + (q - p) * (sp / (sp - sq));
        let inside = [(a, b), (b, c), (c, a)]
            .iter()
            .all(|&(u, v)| (v - u).cross(x - u).dot(n) >= 0.0);
        if inside {
            return 0.0;
        }
    }
    let ends = point_triangle_distance(p, tri).min(point_triangle_distance(q, tri));
    [(a, b), (b, c), (c, a)]
        .iter()
        .map(|&(u, v)| segment_distance(p, q, u, v))
        .fold(ends, f64::min)
}

/// The sizes a hole is placed by, mm.
struct Bore {
    /// The hole's narrowest radius, at the surface.
    radius: f64,
    /// Depth from the surface at which the countersinks reach their full width: through the
    /// tiles' layers wherever the surface under the hole stays within [`FLATNESS`] of its
    /// tangent plane.
    sunk: f64,
    /// The hole's radius at the countersinks' full width.
    rim: f64,
    /// Wall left between the hole and the frame, another hole, or another sheet of the surface:
    /// the profile's thinnest printable wall.
    margin: f64,
    /// The tiles' reach from the surface, the larger of outward and inward.
    layer: f64,
    /// Half the hole's length: the countersinks, then the margin, so its flat ends clear both
    /// layers.
    half_length: f64,
    /// Least distance from an edge's centre line to the hole's axis (None: no tubes).
    tube_clear: Option<f64>,
    /// Least distance from a map vertex to the hole's axis.
    ball_clear: f64,
}

/// How far the surface under a hole's countersinks may stray from its tangent plane there, as a
/// fraction of the tiles' reach: the countersinks reach their full width half as far again
/// beyond that (for the sag between the vertices sampled), so both layers meet the sloping
/// walls, not the narrow waist or the straight ends. At the whole 0.6 mm of the resin profile,
/// a torus tube of 10 mm radius (T44-b-0 at 60 mm), faceted in 16 around, is flat enough across
/// a 3.5 mm hole (at 0.75 T44-1-0's facets, 22.5° apart, were not).
const FLATNESS: f64 = 1.0;

/// Samples along each side of a triangle where the flatness under a hole is checked: the surface
/// meshes of the space models have triangles as wide as a hole (R5.6 at 60 mm), and a hole across
/// a fold between two of them had no vertex under it (44 triangles of walls under 0.5 mm).
const FLATNESS_SAMPLES: usize = 8;

/// How much a countersink widens per unit of depth. A straight hole's wall faces along the
/// layers it cuts, and where a layer curves away, the inward ray from a sliver at the rim leaves
/// through the layer within a hair, read as a wall thinner than the limit (2 triangles of 0.01
/// mm on T44-1-0 at 60 mm); a sloping wall faces into the tile, steeper than any layer within
/// [`FLATNESS`] of a tangent plane across the hole (slope below 0.5 for the resin profile).
const COUNTERSINK_SLOPE: f64 = 0.5;

impl Bore {
    fn of(ps: &PrintSurface, profile: &Profile) -> Bore {
        let radius = profile.cavities.hole_diameter / 2.0;
        let margin = profile.limits.min_wall;
        let layer = ps.outward.max(ps.inward);
        let sunk = layer * (1.0 + 1.5 * FLATNESS);
        let rim = radius + COUNTERSINK_SLOPE * sunk;
        Bore {
            radius,
            sunk,
            rim,
            margin,
            layer,
            half_length: sunk + margin,
            tube_clear: ps
                .tube_radius
                .map(|r| r * frame_reach(ps.segments) + rim + margin),
            ball_clear: ps.ball_range()[1] + rim + margin,
        }
    }
}

/// A place a hole may go: a surface vertex inside a face, with the axis there.
#[derive(Clone, Copy, Debug)]
struct Site {
    vertex: usize,
    face: u32,
    point: DVec3,
    axis: DVec3,
}

/// The surface at print scale with what finding hole sites needs, built once.
struct Ground<'a> {
    ps: &'a PrintSurface,
    bore: Bore,
    /// Every segment of every edge polyline.
    edge_segments: Vec<(DVec3, DVec3)>,
    /// Map vertices.
    balls: Vec<DVec3>,
    /// Triangles around each vertex.
    around: Vec<Vec<u32>>,
    /// Surface vertices inside a face (not on an edge), with their face.
    inner: Vec<(usize, u32)>,
}

impl<'a> Ground<'a> {
    fn of(ps: &'a PrintSurface, profile: &Profile) -> Ground<'a> {
        let s = &ps.surface;
        let p = |v: u32| s.mesh.positions[v as usize];
        let edge_segments = s
            .edges
            .iter()
            .flat_map(|line| line.windows(2).map(move |w| (p(w[0]), p(w[1]))))
            .collect();
        let balls = s.vertices.iter().map(|&v| p(v)).collect();
        let mut around = vec![Vec::new(); s.mesh.positions.len()];
        for (t, tri) in s.mesh.triangles.iter().enumerate() {
            for &v in tri {
                around[v as usize].push(t as u32);
            }
        }
        let on_edges: HashSet<u32> = s.edges.iter().flatten().copied().collect();
        let inner = (0..s.mesh.positions.len())
            .filter(|&v| !on_edges.contains(&(v as u32)) && !around[v].is_empty())
            .map(|v| (v, s.face_of_triangle[around[v][0] as usize]))
            .collect();
        Ground {
            ps,
            bore: Bore::of(ps, profile),
            edge_segments,
            balls,
            around,
            inner,
        }
    }

    /// The area-weighted normal of the triangles within a hole radius of a vertex (through the
    /// mesh): the axis a hole there is drilled along.
    fn axis_at(&self, vertex: usize) -> DVec3 {
        let mesh = &self.ps.surface.mesh;
        let centre = mesh.positions[vertex];
        let (mut seen_v, mut seen_t) = (HashSet::from([vertex]), HashSet::new());
        let (mut stack, mut sum) = (vec![vertex], DVec3::ZERO);
        while let Some(w) = stack.pop() {
            for &t in &self.around[w] {
                if !seen_t.insert(t) {
                    continue;
                }
                let [a, b, c] = mesh.corners(t as usize);
                sum += (b - a).cross(c - a);
                for u in mesh.triangles[t as usize] {
                    let u = u as usize;
                    let near = (mesh.positions[u] - centre).length() <= self.bore.radius;
                    if near && seen_v.insert(u) {
                        stack.push(u);
                    }
                }
            }
        }
        sum.normalize_or_zero()
    }

    fn site(&self, vertex: usize, face: u32) -> Site {
        Site {
            vertex,
            face,
            point: self.ps.surface.mesh.positions[vertex],
            axis: self.axis_at(vertex),
        }
    }

    /// The hole's axis segment, outer end last.
    fn axis_segment(&self, site: &Site) -> (DVec3, DVec3) {
        let h = self.bore.half_length;
        (site.point - site.axis * h, site.point + site.axis * h)
    }

    /// Whether the hole's axis keeps its distance from every edge's tube and vertex's ball.
    fn clears_frame(&self, site: &Site) -> bool {
        let (from, to) = self.axis_segment(site);
        let balls = self
            .balls
            .iter()
            .all(|&b| segment_distance(from, to, b, b) >= self.bore.ball_clear);
        balls
            && self.bore.tube_clear.is_none_or(|clear| {
                self.edge_segments
                    .iter()
                    .all(|&(a, b)| segment_distance(from, to, a, b) >= clear)
            })
    }

    /// Whether the cylinder meets the surface in one patch around the site, flat enough for its
    /// ends to clear both layers, and no other sheet of the surface comes within the margin.
    fn clears_surface(&self, site: &Site) -> bool {
        let mesh = &self.ps.surface.mesh;
        let bore = &self.bore;
        let reach = bore.half_length + bore.layer + bore.margin;
        let (from, to) = (
            site.point - site.axis * reach,
            site.point + site.axis * reach,
        );
        let width = bore.rim + bore.margin;
        let (lo, hi) = (
            from.min(to) - DVec3::splat(width),
            from.max(to) + DVec3::splat(width),
        );
        let near: Vec<usize> = (0..mesh.triangles.len())
            .filter(|&t| {
                let [a, b, c] = mesh.corners(t);
                let (tlo, thi) = (a.min(b).min(c), a.max(b).max(c));
                tlo.cmple(hi).all() && thi.cmpge(lo).all()
            })
            .filter(|&t| segment_triangle_distance(from, to, mesh.corners(t)) < width)
            .collect();
        // The surface under the countersinks lies within the flatness of the tangent plane:
        // sampled across each triangle, as a coarse mesh has no vertex under the hole.
        let sag = FLATNESS * bore.layer;
        let steps = FLATNESS_SAMPLES;
        for &t in &near {
            let [a, b, c] = mesh.corners(t);
            for i in 0..=steps {
                for j in 0..=steps - i {
                    let x = a
                        + (b - a) * (i as f64 / steps as f64)
                        + (c - a) * (j as f64 / steps as f64);
                    let d = x - site.point;
                    let along = d.dot(site.axis);
                    let radial = (d - site.axis * along).length();
                    if radial < bore.rim && along.abs() > sag {
                        return false;
                    }
                }
            }
        }
        // One patch, through shared vertices, holding the site.
        let index: HashMap<usize, usize> = near.iter().enumerate().map(|(k, &t)| (t, k)).collect();
        let mut uf = UnionFind::new(near.len());
        for (k, &t) in near.iter().enumerate() {
            for v in mesh.triangles[t] {
                for &u in &self.around[v as usize] {
                    if let Some(&j) = index.get(&(u as usize)) {
                        uf.union(k, j);
                    }
                }
            }
        }
        let roots: HashSet<usize> = (0..near.len()).map(|k| uf.find(k)).collect();
        roots.len() == 1
            && self.around[site.vertex]
                .iter()
                .any(|t| index.contains_key(&(*t as usize)))
    }

    /// Whether the hole keeps a margin from the holes already placed.
    fn apart_from(&self, site: &Site, placed: &[Site]) -> bool {
        let (from, to) = self.axis_segment(site);
        placed.iter().all(|other| {
            let (a, b) = self.axis_segment(other);
            segment_distance(from, to, a, b) >= 2.0 * self.bore.rim + self.bore.margin
        })
    }
}

/// A cavity's wall in the union, and the union's outer components, to tell which cavity a hole
/// opens.
struct Walls<'a> {
    mesh: &'a TriMesh,
    cavities: &'a [CavityShape],
    all: Vec<usize>,
}

impl Walls<'_> {
    /// Whether a hole at the site runs from outside the print into cavity `c`.
    fn opens(&self, ground: &Ground, site: &Site, c: usize) -> bool {
        let (inner, outer) = ground.axis_segment(site);
        winding_number(self.mesh, &self.all, outer).abs() < 0.5
            && winding_number(self.mesh, &self.cavities[c].triangles, inner) < -0.5
    }
}

/// The holes for every cavity: the lowest and highest valid sites first (one drains, the other
/// vents), then each farthest from those placed; None when a cavity gets fewer than the
/// profile's count.
fn place_holes(ground: &Ground, walls: &Walls, profile: &Profile) -> Option<Vec<(Site, usize)>> {
    let mesh = &ground.ps.surface.mesh;
    let mut by_height = ground.inner.clone();
    by_height.sort_by(|a, b| mesh.positions[a.0].z.total_cmp(&mesh.positions[b.0].z));
    let mut placed: Vec<(Site, usize)> = Vec::new();
    for c in 0..walls.cavities.len() {
        let mut mine: Vec<Site> = Vec::new();
        for k in 0..profile.cavities.holes as usize {
            let order: Vec<(usize, u32)> = match k {
                0 => by_height.clone(),
                1 => by_height.iter().rev().copied().collect(),
                _ => farthest_first(&by_height, mesh, &mine),
            };
            let all: Vec<Site> = placed.iter().map(|(s, _)| *s).chain(mine.clone()).collect();
            let found = order.into_iter().find_map(|(v, f)| {
                let site = ground.site(v, f);
                let fits = site.axis != DVec3::ZERO
                    && ground.apart_from(&site, &all)
                    && ground.clears_frame(&site)
                    && ground.clears_surface(&site)
                    && walls.opens(ground, &site, c);
                fits.then_some(site)
            })?;
            mine.push(found);
        }
        placed.extend(mine.into_iter().map(|s| (s, c)));
    }
    Some(placed)
}

/// Sites in order of their distance from the nearest of `placed`, farthest first.
fn farthest_first(sites: &[(usize, u32)], mesh: &TriMesh, placed: &[Site]) -> Vec<(usize, u32)> {
    let gap = |v: usize| {
        placed
            .iter()
            .map(|s| (mesh.positions[v] - s.point).length())
            .fold(f64::INFINITY, f64::min)
    };
    let mut out = sites.to_vec();
    out.sort_by(|a, b| gap(b.0).total_cmp(&gap(a.0)));
    out
}

/// Drills escape holes into every sealed cavity of a print; without room for the profile's
/// count in some cavity, the print comes back undrilled with [`DrainAction::NoRoom`].
pub fn drill(
    f: Fabrication,
    cavities: Vec<CavityShape>,
    profile: &Profile,
) -> Result<Fabrication, FabricateError> {
    let ground = Ground::of(&f.surface, profile);
    let walls = Walls {
        mesh: &f.union.mesh,
        cavities: &cavities,
        all: (0..f.union.mesh.triangles.len()).collect(),
    };
    let placed = place_holes(&ground, &walls, profile);
    let mut report: Vec<Cavity> = cavities
        .iter()
        .map(|c| Cavity {
            volume: c.volume,
            genus: c.genus,
            holes: Vec::new(),
        })
        .collect();
    let Some(placed) = placed else {
        let mut f = f;
        f.drainage = Drainage {
            action: DrainAction::NoRoom,
            cavities: report,
            ..Drainage::default()
        };
        return Ok(f);
    };
    let length = 2.0 * ground.bore.half_length;
    let holes: Vec<Hole> = placed
        .iter()
        .enumerate()
        .map(|(k, (site, c))| {
            report[*c].holes.push(k);
            Hole {
                position: site.point.to_array(),
                axis: site.axis.to_array(),
                diameter: 2.0 * ground.bore.radius,
                rim_diameter: 2.0 * ground.bore.rim,
                length,
                face: site.face,
                cavity: *c,
            }
        })
        .collect();
    let union_genus = walls_topology(&cavities, &walls, &holes);
    let shape = Shape {
        sunk: ground.bore.sunk,
        segments: profile.tessellation.circle_segments,
    };
    let mut f = Drilled::of(f, &holes, &union_genus, shape, profile)?;
    f.drainage = Drainage {
        action: DrainAction::Drilled,
        cavities: report,
        holes,
        replaced_style: None,
    };
    Ok(f)
}

/// The union's components after drilling, as genera: each hole joins a cavity to the outer
/// component around it (the first time) or adds a handle (every further time).
fn walls_topology(cavities: &[CavityShape], walls: &Walls, holes: &[Hole]) -> Vec<i64> {
    let parts = components_of(walls.mesh);
    let cavity_part: Vec<usize> = cavities
        .iter()
        .map(|c| {
            parts
                .iter()
                .position(|(tris, _, _)| tris.first() == c.triangles.first())
                .expect("a cavity is a component of the union")
        })
        .collect();
    let mut uf = UnionFind::new(parts.len());
    let mut handles = vec![0i64; parts.len()];
    for hole in holes {
        let inner =
            DVec3::from_array(hole.position) - DVec3::from_array(hole.axis) * (hole.length / 2.0);
        // The smallest outer component around the hole's inner end holds the cavity.
        let outer = (0..parts.len())
            .filter(|&k| parts[k].1 > 0.0 && winding_number(walls.mesh, &parts[k].0, inner) > 0.5)
            .min_by(|&a, &b| parts[a].1.total_cmp(&parts[b].1))
            .unwrap_or(cavity_part[hole.cavity]);
        let (a, b) = (uf.find(outer), uf.find(cavity_part[hole.cavity]));
        if a == b {
            handles[a] += 1;
        } else {
            uf.union(a, b);
            let root = uf.find(a);
            let moved = handles[a] + handles[b];
            handles[a] = 0;
            handles[b] = 0;
            handles[root] = moved;
        }
    }
    let mut genus: BTreeMap<usize, i64> = BTreeMap::new();
    for (k, part) in parts.iter().enumerate() {
        *genus.entry(uf.find(k)).or_default() += part.2;
    }
    genus
        .into_iter()
        .map(|(root, g)| g + handles[root])
        .collect()
}

/// How the holes' solids are shaped: countersink depth and segments around.
#[derive(Clone, Copy)]
struct Shape {
    sunk: f64,
    segments: u32,
}

/// The bodies and union of a print with its holes subtracted.
struct Drilled;

impl Drilled {
    fn of(
        mut f: Fabrication,
        holes: &[Hole],
        union_genus: &[i64],
        shape: Shape,
        profile: &Profile,
    ) -> Result<Fabrication, FabricateError> {
        let body_of_hole = tile_bodies(&f, holes)?;
        let mut all = TriMesh::default();
        let mut labels = Vec::new();
        for (hole, &body) in holes.iter().zip(&body_of_hole) {
            let mesh = countersunk(hole, shape.sunk, shape.segments);
            labels.extend(std::iter::repeat_n(body as u32, mesh.triangles.len()));
            all.append(&mesh);
        }
        let err = |what: &str| {
            let what = what.to_string();
            move |error| FabricateError::Manifold { what, error }
        };
        // Every input made here in one order (Manifold's booleans depend on its numbering);
        // only the booleans run side by side.
        let crossed: Vec<usize> = {
            let mut b = body_of_hole.clone();
            b.sort_unstable();
            b.dedup();
            b
        };
        let inputs: Vec<(usize, Manifold, Manifold)> = crossed
            .iter()
            .map(|&b| {
                let body = Manifold::from_mesh(&f.bodies[b].mesh).map_err(err("a drilled body"))?;
                let drill = Manifold::from_mesh(&all).map_err(err("the escape holes"))?;
                Ok((b, body, drill))
            })
            .collect::<Result<_, FabricateError>>()?;
        let union_labels: Vec<u32> = f.union_body_of_triangle.iter().map(|&b| b as u32).collect();
        let (union, mut ids) =
            Manifold::from_labelled_mesh(&f.union.mesh, &union_labels).map_err(err("the union"))?;
        let (drill, hole_ids) =
            Manifold::from_labelled_mesh(&all, &labels).map_err(err("the escape holes"))?;
        ids.extend(hole_ids);
        let min_piece = profile.limits.min_feature.powi(3);
        let (bodies, union) = rayon::join(
            move || {
                inputs
                    .into_par_iter()
                    .map(|(b, body, drill)| {
                        let cut = body.difference(&drill).map_err(err("a drilled body"))?;
                        let (cut, debris) =
                            without_debris(cut, min_piece).map_err(err("a drilled body"))?;
                        Ok((b, cut.to_mesh().mesh, cut.volume(), debris))
                    })
                    .collect::<Result<Vec<_>, FabricateError>>()
            },
            move || union.difference(&drill).map_err(err("the drilled union")),
        );
        for (b, mesh, volume, debris) in bodies? {
            let body = &mut f.bodies[b];
            body.mesh = mesh;
            body.manifold_volume = volume;
            body.debris.pieces += debris.pieces;
            body.debris.volume += debris.volume;
            body.expected_genus = drilled_tile_genus(body, holes, &body_of_hole, b);
        }
        let union = union?;
        let out = union.to_mesh();
        let body_of_id: HashMap<u32, u32> = ids.into_iter().collect();
        f.union_body_of_triangle = out
            .original_id
            .iter()
            .map(|id| body_of_id.get(id).map_or(0, |&b| b as usize))
            .collect();
        f.union.mesh = out.mesh;
        f.union.manifold_volume = union.volume();
        f.union.expected_genus = union_genus.to_vec();
        f.union.expected_boundaries = union_genus.len();
        f.overlap_volume = f
            .bodies
            .iter()
            .map(|b| b.manifold_volume + b.debris.volume)
            .sum::<f64>()
            - f.union.manifold_volume;
        Ok(f)
    }
}

/// For each hole, the tiles body holding its face.
fn tile_bodies(f: &Fabrication, holes: &[Hole]) -> Result<Vec<usize>, FabricateError> {
    let s = &f.surface.surface;
    holes
        .iter()
        .map(|hole| {
            let colour = (0..s.face_of_triangle.len())
                .find(|&t| s.face_of_triangle[t] == hole.face)
                .map(|t| &s.palette[s.colour_of_triangle[t] as usize]);
            f.bodies
                .iter()
                .position(|b| b.role == Role::Tiles && Some(&b.colour) == colour)
                .ok_or_else(|| {
                    FabricateError::Input(format!("no tiles body holds face {}", hole.face))
                })
        })
        .collect()
}

/// A tiles body's genera with its drilled faces: a tile a hole passes through once is a solid
/// torus, and each further hole adds a handle.
fn drilled_tile_genus(body: &Body, holes: &[Hole], body_of_hole: &[usize], b: usize) -> Vec<i64> {
    let mut per_face: BTreeMap<u32, i64> = BTreeMap::new();
    for (hole, &owner) in holes.iter().zip(body_of_hole) {
        if owner == b {
            *per_face.entry(hole.face).or_default() += 1;
        }
    }
    let mut genus = body.expected_genus.clone();
    for (_, count) in per_face {
        if let Some(k) = genus.iter().position(|&g| g == 0) {
            genus[k] = count;
        }
    }
    genus
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cylinder_is_closed_outward_and_at_least_its_width() {
        for segments in [6, 8, 32] {
            let (from, to) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, -1.0, 5.0));
            let m = cylinder(from, to, 0.7, segments);
            let c = m.check();
            assert!(c.is_closed_manifold(), "{c:?}");
            assert_eq!(c.genera(), vec![Some(0)]);
            let round = PI * 0.49 * (to - from).length();
            assert!(c.volume > round && c.volume < 1.2 * round, "{}", c.volume);
            // Every flat lies at the radius from the axis, no nearer.
            let axis = (to - from).normalize();
            for t in 0..m.triangles.len() {
                let [a, b, c] = m.corners(t);
                let n = (b - a).cross(c - a).normalize();
                if n.dot(axis).abs() < 1e-9 {
                    let d = (a - from) - axis * (a - from).dot(axis);
                    assert!(d.dot(n) >= 0.7 - 1e-9, "{segments}: flat at {}", d.dot(n));
                }
            }
        }
    }

    #[test]
    fn a_countersunk_hole_is_closed_and_narrowest_at_the_surface() {
        let hole = Hole {
            position: [1.0, 2.0, 3.0],
            axis: [0.0, 0.6, 0.8],
            diameter: 3.5,
            rim_diameter: 4.4,
            length: 5.0,
            face: 0,
            cavity: 0,
        };
        let m = countersunk(&hole, 0.9, 32);
        let c = m.check();
        assert!(c.is_closed_manifold() && c.volume > 0.0, "{c:?}");
        assert_eq!(c.genera(), vec![Some(0)]);
        let all: Vec<usize> = (0..m.triangles.len()).collect();
        let centre = DVec3::from_array(hole.position);
        let axis = DVec3::from_array(hole.axis);
        let (u, _) = axis.any_orthonormal_pair();
        // Inside within the narrow radius at every depth, outside beyond the rim.
        for depth in [-2.4, -0.9, -0.3, 0.0, 0.3, 0.9, 2.4] {
            let inside = winding_number(&m, &all, centre + axis * depth + u * 1.74);
            assert!((inside - 1.0).abs() < 1e-9, "{depth}: {inside}");
            let outside = winding_number(&m, &all, centre + axis * depth + u * 2.3);
            assert!(outside.abs() < 1e-9, "{depth}: {outside}");
        }
    }

    #[test]
    fn winding_numbers_tell_inside_outside_and_cavity() {
        let outer = TriMesh::cuboid(DVec3::ZERO, DVec3::splat(4.0));
        let mut inner = TriMesh::cuboid(DVec3::ONE, DVec3::splat(3.0));
        for t in &mut inner.triangles {
            t.swap(1, 2);
        }
        let mut hollow = outer.clone();
        hollow.append(&inner);
        let cavities = sealed_cavities(&hollow);
        assert_eq!(cavities.len(), 1);
        assert!((cavities[0].volume - 8.0).abs() < 1e-9);
        assert_eq!(cavities[0].genus, 0);
        let wall = &cavities[0].triangles;
        let all: Vec<usize> = (0..hollow.triangles.len()).collect();
        let w = |tris: &[usize], x: DVec3| winding_number(&hollow, tris, x);
        assert!((w(wall, DVec3::splat(2.0)) + 1.0).abs() < 1e-9);
        assert!(w(&all, DVec3::splat(2.0)).abs() < 1e-9);
        assert!((w(&all, DVec3::splat(0.5)) - 1.0).abs() < 1e-9);
        assert!(w(&all, DVec3::splat(5.0)).abs() < 1e-9);
        assert!(sealed_cavities(&outer).is_empty());
    }

    #[test]
    fn distances_between_segments_points_and_triangles() {
        let (o, x, y) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        assert!((segment_distance(o, x, y + DVec3::Z, y - DVec3::Z) - 1.0).abs() < 1e-12);
        assert!((segment_distance(o, x, x * 3.0, x * 4.0) - 2.0).abs() < 1e-12);
        assert!((segment_distance(o, x, DVec3::Z * 2.0, DVec3::Z * 2.0) - 2.0).abs() < 1e-12);
        let tri = [o, x * 2.0, y * 2.0];
        assert!((point_triangle_distance(DVec3::new(0.5, 0.5, 3.0), tri) - 3.0).abs() < 1e-12);
        assert!(
            (point_triangle_distance(DVec3::new(-1.0, -1.0, 0.0), tri) - 2f64.sqrt()).abs() < 1e-12
        );
        let through =
            segment_triangle_distance(DVec3::new(0.5, 0.5, -1.0), DVec3::new(0.5, 0.5, 1.0), tri);
        assert_eq!(through, 0.0);
        let beside =
            segment_triangle_distance(DVec3::new(3.0, 3.0, -1.0), DVec3::new(3.0, 3.0, 1.0), tri);
        assert!((beside - (2.0 * 2f64.sqrt())).abs() < 1e-12, "{beside}");
    }
}
