//! 3D meshes of target surfaces (docs/design.md §6): a genus-0 or genus-1 base map doubled into an outer
//! and an inner wall, with disks cut around the chopped corners so the walls meet on their rims
//! (the tunnels).
//!
//! A tile is (flag g of the base map, wall). Its polygon is the base triangle with each chopped
//! corner replaced by a rim arc (the new side d). Every k-gon tile is meshed the same way in every
//! geometry — k quads around its centre, each an n×n grid — and every mesh vertex is named by a key
//! that the tiles sharing it compute alike, so the assembled mesh is watertight by construction and
//! the same graph can later be laid out in the hyperbolic plane.

pub mod charts;
pub mod wheel;

use crate::embed::Embedding;
use crate::group::Group;
use crate::target::{Chops, Shape, TargetError, TargetSurface};
use charts::FlagCharts;
use glam::DVec3;
use std::collections::HashMap;

/// Corner kinds of the base triangle: M (face centre), N (vertex), O (edge midpoint).
pub const CORNER_GENERATORS: [[u8; 2]; 3] = [[0, 1], [1, 2], [2, 0]];

/// The base surface a doubled mesh is built on: each flag's triangle M, N, O in coordinates
/// where the flag's tile is meshed, and how such points go to space. An embedded sphere or
/// torus has one set of coordinates for all flags; a space model (a recursive target) has a
/// chart per flag ([`charts`]).
pub trait BaseGeometry {
    /// The number of flags.
    fn flags(&self) -> usize;
    /// Corners [M, N, O] of flag g, in g's coordinates.
    fn corners(&self, g: u32) -> [DVec3; 3];
    /// Corners of g's neighbour across side s, in g's coordinates.
    fn neighbour_corners(&self, group: &Group, g: u32, s: u8) -> [DVec3; 3];
    /// The point with these weights of points of one flag's coordinates.
    fn blend(&self, points: &[DVec3], weights: &[f64]) -> DVec3;
    /// Distance between two points of one flag's coordinates.
    fn distance(&self, x: DVec3, y: DVec3) -> f64;
    /// The point at `radius` from `centre` toward `toward` turned by `fraction` of the angle to
    /// `then` (see [`crate::embed::BaseSurface::around`]).
    fn around(
        &self,
        centre: DVec3,
        toward: DVec3,
        then: DVec3,
        fraction: f64,
        radius: f64,
    ) -> DVec3;
    /// Space position and outward unit normal of point x of flag g's coordinates.
    fn to_space(&self, x: DVec3, g: u32) -> (DVec3, DVec3);
}

impl BaseGeometry for Embedding {
    fn flags(&self) -> usize {
        self.corners.len()
    }
    fn corners(&self, g: u32) -> [DVec3; 3] {
        self.corners[g as usize]
    }
    fn neighbour_corners(&self, group: &Group, g: u32, s: u8) -> [DVec3; 3] {
        self.corners[group.right(g, s) as usize]
    }
    fn blend(&self, points: &[DVec3], weights: &[f64]) -> DVec3 {
        self.surface.blend(points, weights)
    }
    fn distance(&self, x: DVec3, y: DVec3) -> f64 {
        self.surface.distance(x, y)
    }
    fn around(
        &self,
        centre: DVec3,
        toward: DVec3,
        then: DVec3,
        fraction: f64,
        radius: f64,
    ) -> DVec3 {
        self.surface.around(centre, toward, then, fraction, radius)
    }
    fn to_space(&self, x: DVec3, _: u32) -> (DVec3, DVec3) {
        self.surface.to_space(x)
    }
}

impl BaseGeometry for FlagCharts {
    fn flags(&self) -> usize {
        self.flag_count()
    }
    fn corners(&self, g: u32) -> [DVec3; 3] {
        FlagCharts::corners(self, g)
    }
    /// The neighbour's chart triangle is g's reflected in side s: both are triangles of one
    /// regular polygon (sides a, b), or of two laid side by side (side c).
    fn neighbour_corners(&self, _: &Group, g: u32, s: u8) -> [DVec3; 3] {
        let mut t = FlagCharts::corners(self, g);
        let (from, to) = side_ends(s);
        let (p, q) = (t[from as usize], t[to as usize]);
        let opposite = &mut t[(s as usize + 1) % 3];
        let along = (q - p).normalize();
        let foot = p + along * (*opposite - p).dot(along);
        *opposite = foot * 2.0 - *opposite;
        t
    }
    fn blend(&self, points: &[DVec3], weights: &[f64]) -> DVec3 {
        points.iter().zip(weights).map(|(p, &w)| *p * w).sum()
    }
    fn distance(&self, x: DVec3, y: DVec3) -> f64 {
        x.distance(y)
    }
    fn around(
        &self,
        centre: DVec3,
        toward: DVec3,
        then: DVec3,
        fraction: f64,
        radius: f64,
    ) -> DVec3 {
        let (t0, t1) = ((toward - centre).normalize(), (then - centre).normalize());
        let angle = t0.cross(t1).z.atan2(t0.dot(t1)) * fraction;
        let (sin, cos) = angle.sin_cos();
        centre + DVec3::new(t0.x * cos - t0.y * sin, t0.x * sin + t0.y * cos, 0.0) * radius
    }
    fn to_space(&self, x: DVec3, g: u32) -> (DVec3, DVec3) {
        FlagCharts::to_space(self, x, g)
    }
}

/// User-settable shape of a target mesh.
#[derive(Clone, Copy, Debug)]
pub struct MeshParams {
    /// Grid cells along each half side of a tile, raised to [`least_resolution`] where tiles are
    /// large.
    pub resolution: usize,
    /// Distance of each wall from the base surface (base units: unit sphere, torus of major
    /// radius 1); capped at 0.6 × the smallest chop radius so tunnels stay round.
    pub wall_offset: f64,
    /// Chop radius as a fraction of the largest radius that keeps the disks apart.
    pub chop_fraction: f64,
    /// Taubin smoothing steps (λ/μ pairs, which smooth without shrinking).
    pub smoothing: usize,
}

impl Default for MeshParams {
    fn default() -> Self {
        MeshParams {
            resolution: 3,
            wall_offset: 0.12,
            chop_fraction: 0.6,
            smoothing: 10,
        }
    }
}

/// Longest a grid step along a base side may be in space (base units): coarser chords on the
/// 12-flag {3,6} and {6,3} tori sagged through the other wall.
const MAX_STEP: f64 = 0.44;

/// The least resolution whose steps along every base side stay within [`MAX_STEP`]: 2 on the
/// sphere, up to 7 on the smallest tori, where one flag spans a large part of the surface.
pub fn least_resolution(e: &dyn BaseGeometry) -> usize {
    const SAMPLES: usize = 16;
    let longest = (0..e.flags() as u32)
        .flat_map(|g| {
            let t = e.corners(g);
            (0..3).map(move |s| (g, t[s], t[(s + 1) % 3]))
        })
        .map(|(g, a, b)| {
            let at = |i: usize| {
                let w = i as f64 / SAMPLES as f64;
                e.to_space(e.blend(&[a, b], &[1.0 - w, w]), g).0
            };
            (0..SAMPLES).map(|i| at(i).distance(at(i + 1))).sum::<f64>()
        })
        .fold(0.0, f64::max);
    // A side carries 2n steps (two half sides of n cells).
    (longest / (2.0 * MAX_STEP)).ceil() as usize
}

/// Why a target surface gets no 3D mesh.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The target or its base could not be rebuilt.
    #[error(transparent)]
    Target(#[from] TargetError),
    /// The base has genus ≥ 2 (a recursive target): its mesh is built on the base's own space
    /// model ([`TargetMesher::on_base_model`]), which the target alone does not give.
    #[error("{0} has genus ≥ 2: its mesh is built on its own space model, which was not given")]
    RecursiveMesh(String),
    /// A recursive target's base model gave no flag charts.
    #[error("the space model of base {0} cannot carry the doubled mesh: {1}")]
    BaseModel(String, charts::ChartError),
    /// A recursive target's walls crossed at every offset and grid its mesher tried.
    #[error(
        "the walls of {surface} cross ({crossings} triangle pairs at the fewest) at every offset and grid tried"
    )]
    WallsCross {
        /// The target surface, as base+d/chops.
        surface: String,
        /// The fewest crossing triangle pairs of any try.
        crossings: usize,
    },
}

/// The assembled surface.
#[derive(Clone, Debug)]
pub struct TargetMesh {
    /// Vertex positions, in base units (the unit sphere, or a torus of major radius 1).
    pub positions: Vec<DVec3>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Grid cells along each half side of a tile, as built.
    pub resolution: usize,
    /// Tile of each triangle: 2 × flag + wall (0 outer, 1 inner) for a doubled map, the tile
    /// itself for a wheel (see `TargetSurface::mesh_tile`).
    pub tile_of_triangle: Vec<u32>,
    /// Per tile, the global vertex of every grid point, quad by quad ((n+1)² per quad).
    pub tile_grids: Vec<Vec<u32>>,
}

/// A corner of a tile polygon: a base corner, or where a chopped corner's rim meets side `side`.
#[derive(Clone, Copy, Debug)]
enum PolyCorner {
    Base(u8),
    Rim { kind: u8, side: u8 },
}

/// A side of a tile polygon: a base side (a, b, c) or the rim arc around a chopped corner.
#[derive(Clone, Copy, Debug)]
enum PolySide {
    Base(u8),
    Arc(u8),
}

/// What names a mesh vertex, so that every tile holding it finds the same one.
#[derive(Clone, Copy, Debug, Hash, PartialEq, Eq)]
enum Key {
    Corner {
        kind: u8,
        coset: u32,
        wall: u8,
    },
    Rim {
        kind: u8,
        side: u8,
        pair: u32,
    },
    Side {
        side: u8,
        pair: u32,
        wall: u8,
        index: u32,
    },
    Arc {
        kind: u8,
        flag: u32,
        index: u32,
    },
    Inner {
        tile: u32,
        index: u32,
    },
}

/// Side s of the base triangle runs from corner (s + 2) mod 3 to corner s (a: O→M, b: M→N,
/// c: N→O), so the local order M, b, N, c, O, a goes once around.
fn side_ends(s: u8) -> (u8, u8) {
    ((s + 2) % 3, s)
}

/// The polygon of a tile with the given chops, as corners and the sides after each.
fn tile_polygon(chopped: [bool; 3]) -> (Vec<PolyCorner>, Vec<PolySide>) {
    let mut corners = Vec::new();
    let mut sides = Vec::new();
    for x in 0..3u8 {
        let (before, after) = (x, (x + 1) % 3);
        if chopped[x as usize] {
            corners.push(PolyCorner::Rim {
                kind: x,
                side: before,
            });
            sides.push(PolySide::Arc(x));
            corners.push(PolyCorner::Rim {
                kind: x,
                side: after,
            });
        } else {
            corners.push(PolyCorner::Base(x));
        }
        sides.push(PolySide::Base(after));
    }
    (corners, sides)
}

/// Chop radius of each corner kind: a fraction of the distance to the opposite side, and of half
/// the distance to an adjacent chopped corner.
fn chop_radii(e: &dyn BaseGeometry, chopped: [bool; 3], fraction: f64) -> [f64; 3] {
    let t = e.corners(0);
    let mut radii = [0.0; 3];
    for x in 0..3 {
        if !chopped[x] {
            continue;
        }
        let (y, z) = ((x + 1) % 3, (x + 2) % 3);
        let opposite = (0..=64)
            .map(|i| {
                let w = i as f64 / 64.0;
                e.distance(t[x], e.blend(&[t[y], t[z]], &[1.0 - w, w]))
            })
            .fold(f64::INFINITY, f64::min);
        let mut limit = opposite;
        for other in [y, z] {
            if chopped[other] {
                limit = limit.min(e.distance(t[x], t[other]) / 2.0);
            }
        }
        radii[x] = fraction * limit;
    }
    radii
}

struct Builder<'a> {
    group: &'a Group,
    e: &'a dyn BaseGeometry,
    chopped: [bool; 3],
    radii: [f64; 3],
    n: usize,
    cosets: [Vec<u32>; 3],
    ids: HashMap<Key, u32>,
    /// Base-surface point of each vertex, and its flag (for the nearest chopped corners).
    base: Vec<(DVec3, u32)>,
}

impl Builder<'_> {
    fn vertex(&mut self, key: Key, point: impl FnOnce() -> DVec3, flag: u32) -> u32 {
        if let Some(&id) = self.ids.get(&key) {
            return id;
        }
        let id = self.base.len() as u32;
        self.base.push((point(), flag));
        self.ids.insert(key, id);
        id
    }

    fn corner_point(&self, g: u32, c: PolyCorner) -> DVec3 {
        let t = self.e.corners(g);
        match c {
            PolyCorner::Base(x) => t[x as usize],
            PolyCorner::Rim { kind, side } => {
                let (from, to) = side_ends(side);
                let other = if from == kind { to } else { from };
                let (centre, toward) = (t[kind as usize], t[other as usize]);
                self.e
                    .around(centre, toward, toward, 0.0, self.radii[kind as usize])
            }
        }
    }

    fn corner_key(&self, g: u32, wall: u8, c: PolyCorner) -> Key {
        match c {
            PolyCorner::Base(x) => Key::Corner {
                kind: x,
                coset: self.cosets[x as usize][g as usize],
                wall,
            },
            PolyCorner::Rim { kind, side } => Key::Rim {
                kind,
                side,
                pair: g.min(self.group.right(g, side)),
            },
        }
    }

    /// Point `j` of 2n along a polygon side from `start` to `end`.
    fn side_point(&self, g: u32, side: PolySide, start: DVec3, end: DVec3, j: usize) -> DVec3 {
        let t = j as f64 / (2 * self.n) as f64;
        match side {
            PolySide::Base(_) => self.e.blend(&[start, end], &[1.0 - t, t]),
            PolySide::Arc(x) => {
                let centre = self.e.corners(g)[x as usize];
                self.e.around(centre, start, end, t, self.radii[x as usize])
            }
        }
    }

    fn side_key(&self, g: u32, wall: u8, side: PolySide, j: usize) -> Key {
        match side {
            PolySide::Base(s) => Key::Side {
                side: s,
                pair: g.min(self.group.right(g, s)),
                wall,
                index: j as u32,
            },
            PolySide::Arc(x) => Key::Arc {
                kind: x,
                flag: g,
                index: j as u32,
            },
        }
    }

    /// Meshes one tile: returns its grid (global ids, quad by quad) and appends triangles.
    fn tile(&mut self, g: u32, wall: u8, triangles: &mut Vec<[u32; 3]>) -> Vec<u32> {
        let n = self.n;
        let tile = 2 * g + wall as u32;
        let (corners, sides) = tile_polygon(self.chopped);
        let k = corners.len();
        let corner_pts: Vec<DVec3> = corners.iter().map(|&c| self.corner_point(g, c)).collect();
        // Base points along every side, 0..=2n from corner i to corner i+1.
        let side_pts: Vec<Vec<DVec3>> = (0..k)
            .map(|i| {
                let (a, b) = (corner_pts[i], corner_pts[(i + 1) % k]);
                (0..=2 * n)
                    .map(|j| self.side_point(g, sides[i], a, b, j))
                    .collect()
            })
            .collect();
        let weights = vec![1.0 / k as f64; k];
        let centre = self.e.blend(&corner_pts, &weights);
        let spoke = |i: usize, t: usize| -> DVec3 {
            let w = t as f64 / n as f64;
            self.e.blend(&[side_pts[i][n], centre], &[1.0 - w, w])
        };
        let frame = TileGrid {
            spokes: (0..k)
                .map(|i| (0..=n).map(|t| spoke(i, t)).collect())
                .collect(),
            corners: corner_pts,
            sides: side_pts,
            centre,
            n,
        };
        let mut grid = Vec::with_capacity(k * (n + 1) * (n + 1));
        for i in 0..k {
            for u in 0..=n {
                for v in 0..=n {
                    let (point, p) = frame.point(i, u, v);
                    let id = match point {
                        GridPoint::Corner(c) => {
                            self.vertex(self.corner_key(g, wall, corners[c]), || p, g)
                        }
                        GridPoint::Side(side, j) => {
                            self.vertex(self.side_key(g, wall, sides[side], j), || p, g)
                        }
                        GridPoint::Inner { index, patch } => {
                            let key = Key::Inner {
                                tile,
                                index: index as u32,
                            };
                            // Inside a quad the patch is put back on the base surface.
                            let p = if patch { self.e.blend(&[p], &[1.0]) } else { p };
                            self.vertex(key, || p, g)
                        }
                    };
                    grid.push(id);
                }
            }
        }
        // Outward for an even flag's outer tile; a reflection or the inner wall reverses it.
        let reversed = (self.group.length(g) % 2 == 1) != (wall == 1);
        grid_triangles(&grid, k, n, reversed, triangles);
        grid
    }
}

/// A k-gon tile meshed as k quads around its centre, each an n × n grid: quad i has corner i at
/// (0, 0), u running along side i, v back along side i − 1, and the centre opposite. Its sides
/// (2n + 1 points, corner i to corner i + 1) and spokes (n + 1 points, side i's midpoint to the
/// centre) are given; inside a quad a point is their Coons patch. Doubled maps mesh their tiles
/// on the base surface, wheels in the plane of strip coordinates.
pub(crate) struct TileGrid<P> {
    pub corners: Vec<P>,
    pub sides: Vec<Vec<P>>,
    pub spokes: Vec<Vec<P>>,
    pub centre: P,
    pub n: usize,
}

/// What a grid point of a tile is: corner i, point j of side i, or the tile's own point `index`
/// (the centre, a spoke's, or, with `patch`, one inside a quad).
pub(crate) enum GridPoint {
    Corner(usize),
    Side(usize, usize),
    Inner { index: usize, patch: bool },
}

impl<P> TileGrid<P>
where
    P: Copy
        + std::ops::Add<Output = P>
        + std::ops::Sub<Output = P>
        + std::ops::Mul<f64, Output = P>,
{
    /// Grid point (u, v) of quad i: what it is and where it lies.
    pub fn point(&self, i: usize, u: usize, v: usize) -> (GridPoint, P) {
        let (n, k) = (self.n, self.corners.len());
        let prev = (i + k - 1) % k;
        let spoke_index = |i: usize, t: usize| 1 + i * (n - 1) + (t - 1);
        let inner = |index: usize| GridPoint::Inner {
            index,
            patch: false,
        };
        if u == 0 && v == 0 {
            (GridPoint::Corner(i), self.corners[i])
        } else if v == 0 {
            (GridPoint::Side(i, u), self.sides[i][u])
        } else if u == 0 {
            (
                GridPoint::Side(prev, 2 * n - v),
                self.sides[prev][2 * n - v],
            )
        } else if u == n && v == n {
            (inner(0), self.centre)
        } else if u == n {
            (inner(spoke_index(i, v)), self.spokes[i][v])
        } else if v == n {
            (inner(spoke_index(prev, u)), self.spokes[prev][u])
        } else {
            let (su, sv) = (u as f64 / n as f64, v as f64 / n as f64);
            let (sides, spokes) = (&self.sides, &self.spokes);
            let coons = sides[i][u] * (1.0 - sv)
                + spokes[prev][u] * sv
                + sides[prev][2 * n - v] * (1.0 - su)
                + spokes[i][v] * su
                - (self.corners[i] * (1.0 - su) * (1.0 - sv)
                    + sides[i][n] * su * (1.0 - sv)
                    + sides[prev][n] * (1.0 - su) * sv
                    + self.centre * su * sv);
            let index = 1 + k * (n - 1) + i * (n - 1) * (n - 1) + (u - 1) * (n - 1) + (v - 1);
            (GridPoint::Inner { index, patch: true }, coons)
        }
    }
}

/// The two triangles of every cell of a tile's grid (k quads of n × n cells), turned the other
/// way when `reversed`.
fn grid_triangles(grid: &[u32], k: usize, n: usize, reversed: bool, triangles: &mut Vec<[u32; 3]>) {
    let at = |i: usize, u: usize, v: usize| grid[i * (n + 1) * (n + 1) + u * (n + 1) + v];
    for i in 0..k {
        for u in 0..n {
            for v in 0..n {
                let (p00, p10, p11, p01) = (
                    at(i, u, v),
                    at(i, u + 1, v),
                    at(i, u + 1, v + 1),
                    at(i, u, v + 1),
                );
                for tri in [[p00, p10, p11], [p00, p11, p01]] {
                    triangles.push(if reversed {
                        [tri[0], tri[2], tri[1]]
                    } else {
                        tri
                    });
                }
            }
        }
    }
}

/// Builds the 3D mesh of the doubled base map with the given corner kinds chopped.
pub fn target_mesh(
    group: &Group,
    e: &dyn BaseGeometry,
    chopped: [bool; 3],
    params: &MeshParams,
) -> TargetMesh {
    let grid = DoubledGrid::new(group, e, chopped, params);
    let offset = grid.offset(params.wall_offset);
    grid.mesh(
        group,
        e,
        Walls {
            offset,
            bend: 1.5 * offset,
        },
        params,
    )
}

/// How far the walls stand from the base, and over what distance past a rim they rise to it.
#[derive(Clone, Copy, Debug)]
struct Walls {
    offset: f64,
    bend: f64,
}

/// A doubled mesh before its walls are offset: every vertex as a base point of a flag, and the
/// tiles' triangles and grids.
struct DoubledGrid {
    chopped: [bool; 3],
    radii: [f64; 3],
    base: Vec<(DVec3, u32)>,
    triangles: Vec<[u32; 3]>,
    tile_of_triangle: Vec<u32>,
    tile_grids: Vec<Vec<u32>>,
    resolution: usize,
}

impl DoubledGrid {
    fn new(group: &Group, e: &dyn BaseGeometry, chopped: [bool; 3], params: &MeshParams) -> Self {
        let radii = chop_radii(e, chopped, params.chop_fraction);
        let cosets = CORNER_GENERATORS.map(|gens| group.generator_cosets(&gens).class_of);
        let mut b = Builder {
            group,
            e,
            chopped,
            radii,
            n: params.resolution.max(least_resolution(e)).max(1),
            cosets,
            ids: HashMap::new(),
            base: Vec::new(),
        };
        let mut triangles = Vec::new();
        let mut tile_of_triangle = Vec::new();
        let mut tile_grids = Vec::new();
        for g in 0..group.order() as u32 {
            for wall in 0..2u8 {
                let before = triangles.len();
                tile_grids.push(b.tile(g, wall, &mut triangles));
                tile_of_triangle.extend(std::iter::repeat_n(
                    2 * g + wall as u32,
                    triangles.len() - before,
                ));
            }
        }
        DoubledGrid {
            chopped,
            radii,
            resolution: b.n,
            base: b.base,
            triangles,
            tile_of_triangle,
            tile_grids,
        }
    }

    /// The walls' distance from the base: `asked`, capped at 0.6 × the smallest chop radius so
    /// tunnels stay round.
    fn offset(&self, asked: f64) -> f64 {
        asked.min(0.6 * self.smallest_radius())
    }

    /// The smallest radius of a chopped corner's disk.
    fn smallest_radius(&self) -> f64 {
        self.radii
            .iter()
            .copied()
            .filter(|&r| r > 0.0)
            .fold(f64::INFINITY, f64::min)
    }

    /// The mesh with its walls `offset` from the base, lowered to the base along a round lip
    /// at the rims, then smoothed.
    fn mesh(
        &self,
        group: &Group,
        e: &dyn BaseGeometry,
        walls: Walls,
        params: &MeshParams,
    ) -> TargetMesh {
        let wall_of_vertex = wall_sides(self.base.len(), &self.triangles, &self.tile_of_triangle);
        let positions = self
            .base
            .iter()
            .zip(&wall_of_vertex)
            .map(|(&(x, flag), &sign)| {
                let rim = nearest_rim(group, e, self.chopped, &self.radii, flag, x);
                let (p, normal) = e.to_space(x, flag);
                p + normal * (sign * walls.offset * rim_profile(rim, walls.bend))
            })
            .collect();
        let mut mesh = TargetMesh {
            positions,
            triangles: self.triangles.clone(),
            resolution: self.resolution,
            tile_of_triangle: self.tile_of_triangle.clone(),
            tile_grids: self.tile_grids.clone(),
        };
        smooth(&mut mesh, params.smoothing);
        mesh
    }
}

/// Halvings of the wall offset a recursive mesh takes at one resolution before it refines its
/// grid: a space model's tight places (two sheets a few flags apart) are a fraction of a flag
/// across, and past 1/8 of the asked offset the walls cross where the grid's chords cut
/// through the model's bends, which only finer cells mend.
const MOST_HALVINGS: usize = 3;

/// Finer grids a recursive mesh tries, each two cells per half side finer than the last.
const MOST_REFINEMENTS: usize = 3;

/// The doubled mesh on a space model's flag charts. Its walls are offset along the model's
/// normals, which cross where the model passes close to itself or bends within a grid cell:
/// the offset is halved, then the grid refined, until no two triangles cross. The fewest
/// crossings found are reported when none passes.
fn recursive_mesh(
    group: &Group,
    charts: &FlagCharts,
    chopped: [bool; 3],
    params: &MeshParams,
) -> Result<TargetMesh, usize> {
    let mut resolution = params.resolution;
    let mut fewest = usize::MAX;
    for _ in 0..=MOST_REFINEMENTS {
        let asked = MeshParams {
            resolution,
            ..*params
        };
        let grid = DoubledGrid::new(group, charts, chopped, &asked);
        // The lip rises over half the smallest chop radius at least: a thin wall's 1.5
        // offsets are less than a grid cell, and a lip that steep folded the cells beside it.
        let least_bend = 0.5 * grid.smallest_radius();
        let mut offset = grid.offset(params.wall_offset);
        for _ in 0..=MOST_HALVINGS {
            let walls = Walls {
                offset,
                bend: (1.5 * offset).max(least_bend),
            };
            let tried = grid.mesh(group, charts, walls, params);
            let crossing = crossings(&tried);
            if crossing == 0 {
                return Ok(tried);
            }
            fewest = fewest.min(crossing);
            offset /= 2.0;
        }
        resolution = grid.resolution + 2;
    }
    Err(fewest)
}

/// Triangle pairs of the mesh that cross.
fn crossings(mesh: &TargetMesh) -> usize {
    let solid = crate::mesh::TriMesh {
        positions: mesh.positions.clone(),
        triangles: mesh.triangles.clone(),
    };
    crate::mesh::inspect::self_intersections(&solid)
}

/// +1 for vertices of outer tiles, −1 for inner ones (rim vertices, on both, get offset 0 anyway).
fn wall_sides(count: usize, triangles: &[[u32; 3]], tile_of_triangle: &[u32]) -> Vec<f64> {
    let mut sign = vec![1.0; count];
    for (tri, &tile) in triangles.iter().zip(tile_of_triangle) {
        if tile % 2 == 1 {
            for &v in tri {
                sign[v as usize] = -1.0;
            }
        }
    }
    sign
}

/// Distance past the nearest rim among the chopped corners of the flag and its neighbours.
fn nearest_rim(
    group: &Group,
    e: &dyn BaseGeometry,
    chopped: [bool; 3],
    radii: &[f64; 3],
    flag: u32,
    x: DVec3,
) -> f64 {
    let mut best = f64::INFINITY;
    let seen = [
        e.corners(flag),
        e.neighbour_corners(group, flag, 0),
        e.neighbour_corners(group, flag, 1),
        e.neighbour_corners(group, flag, 2),
    ];
    for corners in seen {
        for kind in 0..3 {
            if chopped[kind] {
                let d = e.distance(x, corners[kind]) - radii[kind];
                best = best.min(d);
            }
        }
    }
    best.max(0.0)
}

/// Height of a wall over the base surface at distance s past the rim: 0 on the rim, rising along
/// a quarter circle of width `bend` to 1, so the tunnel's lip is round.
fn rim_profile(s: f64, bend: f64) -> f64 {
    let t = 1.0 - (s / bend).clamp(0.0, 1.0);
    (1.0 - t * t).sqrt()
}

/// Taubin λ/μ smoothing over the mesh's vertex neighbours.
fn smooth(mesh: &mut TargetMesh, steps: usize) {
    let n = mesh.positions.len();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in &mesh.triangles {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            if !neighbours[a as usize].contains(&b) {
                neighbours[a as usize].push(b);
                neighbours[b as usize].push(a);
            }
        }
    }
    for _ in 0..steps {
        for factor in [0.5, -0.53] {
            let moved: Vec<DVec3> = (0..n)
                .map(|v| {
                    let nb = &neighbours[v];
                    let mean = nb
                        .iter()
                        .map(|&w| mesh.positions[w as usize])
                        .sum::<DVec3>()
                        / nb.len() as f64;
                    mesh.positions[v] + (mean - mesh.positions[v]) * factor
                })
                .collect();
            mesh.positions = moved;
        }
    }
}

/// Genus of the doubled base of genus `base_genus` with `chopped_points` disks cut: 2g + k − 1.
pub fn expected_genus(base_genus: u32, chopped_points: usize) -> i64 {
    2 * base_genus as i64 + chopped_points as i64 - 1
}

/// Number of chopped points: one per coset of each chopped corner's stabiliser.
pub fn chopped_points(group: &Group, chopped: [bool; 3]) -> usize {
    (0..3)
        .filter(|&x| chopped[x])
        .map(|x| group.generator_cosets(&CORNER_GENERATORS[x]).classes)
        .sum()
}

impl TargetMesh {
    /// V − E + F of the mesh.
    pub fn euler_characteristic(&self) -> i64 {
        let mut edges = std::collections::HashSet::new();
        for t in &self.triangles {
            for i in 0..3 {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                edges.insert((a.min(b), a.max(b)));
            }
        }
        self.positions.len() as i64 - edges.len() as i64 + self.triangles.len() as i64
    }

    /// Signed volume enclosed (positive when triangles face outward).
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }
}

/// The 3D mesh of a target with the face of the target map (an image h·A_T) of every triangle.
pub struct TargetModel {
    /// The target surface's mesh.
    pub mesh: TargetMesh,
    /// Index of the element h of H_T whose face h·A_T holds the triangle.
    pub face_of_triangle: Vec<u32>,
    /// The number of faces of the target map: |H_T|.
    pub faces: usize,
}

/// What meshing a target surface takes besides the grid, found once for every resolution tried:
/// a doubled map's base group, its embedding and chopped corners; a wheel needs nothing more.
pub struct TargetMesher<'a> {
    surface: &'a TargetSurface,
    shape: Prepared,
}

enum Prepared {
    // Boxed: one mesher per model build, and the wheel's variant is two numbers.
    Doubled(Box<(Group, Embedding, [bool; 3])>),
    Recursive(Box<(Group, FlagCharts, [bool; 3])>),
    Wheel { spokes: u32, rings: u32 },
}

impl<'a> TargetMesher<'a> {
    /// Prepares the meshing of `surface`: for a doubled map, its base's group, embedding and chops.
    pub fn new(surface: &'a TargetSurface) -> Result<TargetMesher<'a>, MeshError> {
        let shape = match surface.shape {
            Shape::Doubled(chops) => {
                if surface.base_genus > 1 {
                    return Err(MeshError::RecursiveMesh(surface.base.clone()));
                }
                let base = crate::catalog::Catalogue::shipped()
                    .find(&surface.base)
                    .map_err(TargetError::from)?;
                let base_map =
                    crate::regular::RegularMap::build(base).map_err(TargetError::from)?;
                let (p, q) = base.pq();
                let embedding = crate::embed::embed(&base_map.group, p, q, &base.relators())
                    .map_err(TargetError::Embed)?;
                let chopped = [Chops::M, Chops::N, Chops::O].map(|c| chops.contains(c));
                Prepared::Doubled(Box::new((base_map.group, embedding, chopped)))
            }
            Shape::Wheel { spokes, rings } => Prepared::Wheel { spokes, rings },
        };
        Ok(TargetMesher { surface, shape })
    }

    /// Prepares the meshing of a recursive target (a doubled base of genus ≥ 2) on the base's
    /// verified space model `positions`, `cells`.
    pub fn on_base_model(
        surface: &'a TargetSurface,
        positions: &[[f64; 3]],
        cells: &crate::verify::SurfaceCells,
    ) -> Result<TargetMesher<'a>, MeshError> {
        let Shape::Doubled(chops) = surface.shape else {
            return Err(TargetError::NotABase(surface.base.clone()).into());
        };
        let base = crate::catalog::Catalogue::shipped()
            .find(&surface.base)
            .map_err(TargetError::from)?;
        let base_map = crate::regular::RegularMap::build(base).map_err(TargetError::from)?;
        let charts = FlagCharts::new(&base_map.group, positions, cells)
            .map_err(|e| MeshError::BaseModel(surface.base.clone(), e))?;
        let chopped = [Chops::M, Chops::N, Chops::O].map(|c| chops.contains(c));
        let shape = Prepared::Recursive(Box::new((base_map.group, charts, chopped)));
        Ok(TargetMesher { surface, shape })
    }

    /// The 3D mesh at these parameters: a doubled map from its base's embedding or space model,
    /// a wheel from its own shape. A recursive target whose walls cannot be kept apart is
    /// refused ([`MeshError::WallsCross`]).
    pub fn mesh(&self, params: &MeshParams) -> Result<TargetMesh, MeshError> {
        Ok(match &self.shape {
            Prepared::Doubled(base) => {
                let (group, embedding, chopped) = base.as_ref();
                target_mesh(group, embedding, *chopped, params)
            }
            Prepared::Recursive(base) => {
                let (group, charts, chopped) = base.as_ref();
                recursive_mesh(group, charts, *chopped, params).map_err(|crossings| {
                    MeshError::WallsCross {
                        surface: format!("{}+d/{}", self.surface.base, self.surface.chops_text()),
                        crossings,
                    }
                })?
            }
            Prepared::Wheel { spokes, rings } => {
                wheel::wheel_mesh(self.surface, *spokes, *rings, params)
            }
        })
    }
}

/// The 3D mesh of any target surface (see [`TargetMesher`]).
pub fn target_mesh_of(
    surface: &TargetSurface,
    params: &MeshParams,
) -> Result<TargetMesh, MeshError> {
    TargetMesher::new(surface)?.mesh(params)
}

/// Builds the mesh of a target surface and labels it with the target's faces.
pub fn target_model(
    mesher: &TargetMesher,
    target: &crate::target::Target,
    params: &MeshParams,
) -> Result<TargetModel, MeshError> {
    let mesh = mesher.mesh(params)?;
    let face_of_triangle = target_faces(mesher.surface, target, &mesh);
    Ok(TargetModel {
        mesh,
        face_of_triangle,
        faces: target.subgroup.order(),
    })
}

/// The face h·A_T (as the index of h in H_T's elements) of every triangle of a target's mesh.
pub fn target_faces(
    surface: &TargetSurface,
    target: &crate::target::Target,
    mesh: &TargetMesh,
) -> Vec<u32> {
    let group = &surface.surface.group;
    let mut face_of_tile = vec![u32::MAX; mesh.tile_grids.len()];
    for (i, &h) in target.subgroup.elements.iter().enumerate() {
        for &a in &target.region_tiles {
            let x = group.mul(h, a);
            face_of_tile[surface.mesh_tile[x as usize] as usize] = i as u32;
        }
    }
    mesh.tile_of_triangle
        .iter()
        .map(|&t| face_of_tile[t as usize])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::Catalogue;
    use crate::embed::embed;
    use crate::regular::RegularMap;
    use crate::target::Chops;
    use crate::verify::topology::Fans;

    fn check(name: &str, chopped: [bool; 3], params: &MeshParams) {
        let map = Catalogue::shipped().find(name).unwrap();
        let r = RegularMap::build(map).unwrap();
        let (p, q) = map.pq();
        let e = embed(&r.group, p, q, &map.relators()).unwrap();
        let mesh = target_mesh(&r.group, &e, chopped, params);
        let label = format!("{name} chopped {chopped:?}");
        Fans::new(mesh.positions.len(), &mesh.triangles, &[])
            .unwrap_or_else(|err| panic!("{label}: {err}"));
        let genus = expected_genus(map.genus(), chopped_points(&r.group, chopped));
        assert_eq!(mesh.euler_characteristic(), 2 - 2 * genus, "{label}");
        assert!(mesh.signed_volume() > 0.0, "{label}: faces point inward");
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            assert!(
                (b - a).cross(c - a).length() > crate::tolerance::ROUNDING,
                "{label}: degenerate triangle"
            );
        }
        assert_eq!(mesh.tile_grids.len(), 2 * r.group.order());
    }

    #[test]
    fn every_small_base_and_chop_set_gives_a_closed_surface_of_the_right_genus() {
        let params = MeshParams {
            resolution: 2,
            smoothing: 2,
            ..Default::default()
        };
        // the spherical bases to 120 flags (the icosahedron; hosohedra and dihedra to n = 30)
        // and the tori to 192; tests/it/target_meshes.rs samples the larger ones
        let names: Vec<&str> = Catalogue::shipped()
            .entries
            .iter()
            .filter(|e| match e.genus {
                0 => e.rotation_order <= 60,
                1 => e.rotation_order <= 96,
                _ => false,
            })
            .map(|e| e.name.as_str())
            .collect();
        for name in names {
            for mask in 1..8u8 {
                let chopped = [mask & 1 != 0, mask & 2 != 0, mask & 4 != 0];
                check(name, chopped, &params);
            }
        }
    }

    /// Every wheel's mesh is a closed oriented surface of its genus without self-intersections
    /// (that its tiles are rigid copies of one another is tested beside the wheel's mesh).
    #[test]
    fn every_wheel_mesh_is_a_closed_surface_of_its_genus() {
        let wheels = (1..=crate::target::MAX_WHEEL_RINGS)
            .flat_map(|r| (2..=crate::target::most_spokes(r)).map(move |n| (n, r)));
        for (n, r) in wheels {
            for resolution in 2..=wheel::MAX_RESOLUTION {
                let ts = TargetSurface::wheel(n, r).unwrap();
                let params = MeshParams {
                    resolution,
                    ..Default::default()
                };
                let mesh = target_mesh_of(&ts, &params).unwrap();
                let label = format!("{} at resolution {resolution}", ts.base);
                Fans::new(mesh.positions.len(), &mesh.triangles, &[])
                    .unwrap_or_else(|err| panic!("{label}: {err}"));
                assert_eq!(
                    mesh.euler_characteristic(),
                    2 - 2 * (n * r) as i64,
                    "{label}"
                );
                assert!(mesh.signed_volume() > 0.0, "{label}: faces point inward");
                let solid = crate::mesh::TriMesh {
                    positions: mesh.positions.clone(),
                    triangles: mesh.triangles.clone(),
                };
                assert_eq!(
                    crate::mesh::inspect::self_intersections(&solid),
                    0,
                    "{label}"
                );
                assert_eq!(mesh.tile_grids.len(), 4 * n as usize, "{label}");
            }
        }
    }

    /// A recursive target's mesh on its base's space model is closed, outward, of genus
    /// 2g + k − 1, with a tile per base flag and wall, and has no crossing triangles, or the
    /// mesher refuses it by name: for every chop set on the first two genus-2 reflexible maps
    /// with a model (R2.1 and its dual; all of genus 2 take minutes, see docs/notes.md).
    #[test]
    fn recursive_meshes_on_genus_2_models_are_closed_surfaces_of_their_genus() {
        let params = MeshParams {
            resolution: 3,
            smoothing: 2,
            ..Default::default()
        };
        let catalogue = Catalogue::shipped();
        let bases: Vec<_> = catalogue
            .maps_with_duals(2, 2)
            .into_iter()
            .filter(|m| !m.is_chiral())
            .collect();
        let (mut meshed, mut refused) = (0, 0);
        let modelled = bases
            .into_iter()
            .filter_map(|b| Some((b, crate::mapping::model::base_model(b).ok()?)))
            .take(2);
        for (base, model) in modelled {
            for chops in Chops::all() {
                let ts = TargetSurface::build(base, chops).unwrap();
                let mesher =
                    TargetMesher::on_base_model(&ts, &model.positions, &model.cells).unwrap();
                let label = format!("{}+d/{}", base.name(), ts.chops_text());
                let mesh = match mesher.mesh(&params) {
                    Ok(mesh) => mesh,
                    Err(MeshError::WallsCross { surface, crossings }) => {
                        assert_eq!(surface, label);
                        eprintln!("{label}: refused, {crossings} crossings at the fewest");
                        refused += 1;
                        continue;
                    }
                    Err(e) => panic!("{label}: {e}"),
                };
                Fans::new(mesh.positions.len(), &mesh.triangles, &[])
                    .unwrap_or_else(|err| panic!("{label}: {err}"));
                assert_eq!(
                    mesh.euler_characteristic(),
                    2 - 2 * ts.expected_genus(),
                    "{label}"
                );
                assert!(mesh.signed_volume() > 0.0, "{label}: faces point inward");
                assert_eq!(mesh.tile_grids.len(), ts.surface.group.order(), "{label}");
                let solid = crate::mesh::TriMesh {
                    positions: mesh.positions.clone(),
                    triangles: mesh.triangles.clone(),
                };
                assert_eq!(
                    crate::mesh::inspect::self_intersections(&solid),
                    0,
                    "{label}"
                );
                meshed += 1;
            }
        }
        eprintln!("{meshed} recursive surfaces meshed, {refused} refused");
        assert!(meshed >= 7, "only {meshed} recursive surfaces meshed");
    }

    #[test]
    fn default_resolution_on_the_tetrus_and_the_eight_hole_ring() {
        check("tetrahedron", [true, false, false], &MeshParams::default());
        check("hosohedron-8", [true, false, false], &MeshParams::default());
    }
}
