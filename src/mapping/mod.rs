//! Mapping (docs/design.md §9): a regular map drawn on a target surface. The aligned target region's
//! mesh is laid out in the map's hyperbolic plane, cut along the map's edges, labelled with the
//! map's faces, and copied to every face h·A_T of the target with the labels moved by the
//! isomorphism. The result is a decorated surface that `verify` can prove from its file alone.

pub mod chiral;
pub mod layout;
pub mod model;
pub mod quality;
pub mod split;
pub mod sweep;

use crate::align::Alignment;
use crate::align::chain::Chain;
use crate::geometry::{Complex, Geometry, Isometry};
use crate::group::{Element, Group};
use crate::target::TargetSurface;
use crate::target_mesh::TargetMesh;
use crate::tiles::MapTiles;
use crate::tolerance::{EDGE_PARAMETER_KEY, PIECE_POINT_KEY};
use crate::verify::SurfaceCells;
use glam::DVec3;
use layout::{Partner, along, mean_value_weights, smooth_periodic, to_klein, tutte};
use split::{PiecePoint, Tiling};
use std::collections::HashMap;
use std::f64::consts::TAU;
use thiserror::Error;

/// Why a region could not be mapped to a closed, verified space model.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum MappingError {
    /// The alignment's polygon and the region's chain have different numbers of corners.
    #[error(
        "the alignment's polygon has {polygon} corners but the region has {cones} cone vertices"
    )]
    PolygonMismatch {
        /// Corners of the alignment's polygon.
        polygon: usize,
        /// Cone vertices of the region's chain.
        cones: usize,
    },
    /// A mesh vertex laid out in the plane could not be located in the map's tiling.
    #[error("a mesh vertex fell outside the map's tiling")]
    Lost,
    /// The pieces of map edge `.0` did not join into one polyline from vertex to vertex.
    #[error("map edge {0} did not come out as one curve from vertex to vertex")]
    BrokenEdge(usize),
    /// The assembled model failed verification: it is not the map.
    #[error("the model is not the map: {0}")]
    NotProved(String),
}

/// Parameters along a mesh edge closer than this name one crossing by one map edge. Two lifts of
/// one map edge cross a mesh edge at least about 1e-2 apart; the two readings of one crossing from
/// the two sides of a paired region side agree to the precision of `locate` (the partner side is
/// carried through the tiling, see `carry_partners_exactly`).
const SAME_CROSSING: f64 = 1e-3;

/// The decorated surface of a space model.
#[derive(Clone, Debug, Default)]
pub struct SpaceModel {
    /// The 3D position of every mesh vertex.
    pub positions: Vec<[f64; 3]>,
    /// The mesh triangles with their face labels, and the map's edges as polylines.
    pub cells: SurfaceCells,
    /// Mesh triangles of the laid-out region, before copying.
    pub region_triangles: usize,
    /// Periodic smoothing sweeps the layout kept.
    pub smoothing_sweeps: usize,
}

/// Mesh vertices along a target boundary side (tile t, polygon side i), in the walk's direction.
fn side_vertices(
    mesh: &TargetMesh,
    tile: usize,
    side: usize,
    sides: usize,
    n: usize,
    reversed: bool,
) -> Vec<u32> {
    // Target side i is the mesh polygon's side i − 1, from its corner i − 1 to corner i.
    let j = (side + sides - 1) % sides;
    let grid = &mesh.tile_grids[tile];
    let at = |quad: usize, u: usize, v: usize| grid[quad * (n + 1) * (n + 1) + u * (n + 1) + v];
    let mut out: Vec<u32> = (0..=n).map(|u| at(j, u, 0)).collect();
    out.extend((0..n).rev().map(|v| at((j + 1) % sides, 0, v)));
    if reversed {
        out.reverse();
    }
    out
}

/// A length for each side of the target polygon, the same wherever the side is (paired sides
/// must be laid out alike): the mean 3D length of that side over all tiles.
fn side_lengths(input: &MappingInput, tile_index: &dyn Fn(Element) -> usize) -> Vec<f64> {
    let n = input.resolution;
    let sides = input.target.surface.polygon.sides.len();
    let group = &input.target.surface.group;
    (0..sides)
        .map(|i| {
            let tiles = group.order();
            let total: f64 = (0..tiles as Element)
                .map(|x| {
                    let verts = side_vertices(input.mesh, tile_index(x), i, sides, n, false);
                    verts
                        .windows(2)
                        .map(|w| {
                            (input.mesh.positions[w[0] as usize]
                                - input.mesh.positions[w[1] as usize])
                                .length()
                        })
                        .sum::<f64>()
                })
                .sum();
            total / tiles as f64
        })
        .collect()
}

/// Everything the mapping needs, gathered by the caller.
pub struct MappingInput<'a> {
    /// The map's triangles (flags, or a chiral map's darts) and its rotations acting on them.
    pub map: MapTiles<'a>,
    /// Sides of each map face.
    pub p: u32,
    /// Faces at each map vertex.
    pub q: u32,
    /// The target surface the map is drawn on.
    pub target: &'a TargetSurface,
    /// The target surface's 3D mesh.
    pub mesh: &'a TargetMesh,
    /// The target mesh's grid resolution: cells along each half side of a tile.
    pub resolution: usize,
    /// The target's fundamental region A_T, as tiles.
    pub region: &'a [Element],
    /// The elements of H_T, one per face h·A_T the region is copied to.
    pub h: &'a [Element],
    /// The region read as a chain polygon, whose cone vertices the alignment places.
    pub chain: &'a Chain,
    /// The alignment: cone points in the map's plane and the isomorphism φ: H_T → H_S.
    pub alignment: &'a Alignment,
    /// Sweeps of periodic Laplacian smoothing in the hyperbolic plane (0: the Tutte layout).
    pub smoothing_steps: usize,
}

/// Builds the space model.
pub fn map_onto_target(input: &MappingInput) -> Result<SpaceModel, MappingError> {
    let mut tiling = Tiling::on(input.map, input.p, input.q);
    let (alignment, shift) = recentred(input.alignment, input.map.rotations(), &tiling);
    let input = &MappingInput {
        alignment: &alignment,
        ..*input
    };
    let n = input.resolution;
    let target_group = &input.target.surface.group;
    let sides = input.target.surface.polygon.sides.len();
    let tile_index = |x: Element| input.target.mesh_tile[x as usize] as usize;
    // Boundary: mesh vertices along the walk, split at the cone vertices.
    let boundary = &input.chain.boundary;
    let cones = &input.chain.cone_vertices;
    let polygon = input.alignment.polygon_points();
    if polygon.len() != cones.len() {
        return Err(MappingError::PolygonMismatch {
            polygon: polygon.len(),
            cones: cones.len(),
        });
    }
    let walk = boundary.sides.len();
    let nominal = side_lengths(input, &tile_index);
    let mut pinned: HashMap<u32, Complex> = HashMap::new();
    // The mesh vertices of each polygon side, from its first corner to its second.
    let mut side_lists: Vec<Vec<u32>> = Vec::new();
    for (j, &start) in cones.iter().enumerate() {
        let end = cones[(j + 1) % cones.len()];
        let count = (end + walk - start) % walk;
        // Mesh vertices along this polygon side, each with the nominal length walked so far.
        let mut chain_vertices: Vec<(u32, f64)> = Vec::new();
        let mut walked = 0.0;
        for k in 0..count {
            let (t, i) = boundary.sides[(start + 1 + k) % walk];
            let odd = target_group.length(t) % 2 == 1;
            let verts = side_vertices(input.mesh, tile_index(t), i, sides, n, odd);
            let step = nominal[i] / (verts.len() - 1) as f64;
            let skip = usize::from(!chain_vertices.is_empty());
            for (m, &v) in verts.iter().enumerate().skip(skip) {
                chain_vertices.push((v, walked + m as f64 * step));
            }
            walked += nominal[i];
        }
        let (a, b) = (polygon[j], polygon[(j + 1) % polygon.len()]);
        side_lists.push(chain_vertices.iter().map(|&(v, _)| v).collect());
        for &(v, at) in &chain_vertices {
            pinned.insert(v, along(a, b, at / walked));
        }
    }
    // The region's triangles and vertex neighbours, and a grid slot for every vertex.
    let mut region_tris: Vec<[u32; 3]> = Vec::new();
    let mut slot: HashMap<u32, (Element, usize)> = HashMap::new();
    let tiles: Vec<usize> = input.region.iter().map(|&x| tile_index(x)).collect();
    for (&x, &tile) in input.region.iter().zip(&tiles) {
        for (k, &v) in input.mesh.tile_grids[tile].iter().enumerate() {
            slot.entry(v).or_insert((x, k));
        }
    }
    for (t, tri) in input.mesh.triangles.iter().enumerate() {
        if tiles.contains(&(input.mesh.tile_of_triangle[t] as usize)) {
            region_tris.push(*tri);
        }
    }
    let position = |v: u32| {
        let p = input.mesh.positions[v as usize];
        [p.x, p.y, p.z]
    };
    let weights = mean_value_weights(&region_tris, &position);
    let mut plane = tutte(&weights, &pinned);
    let pairs = side_partners(&side_lists);
    let corners: std::collections::HashSet<u32> = side_lists
        .iter()
        .flat_map(|l| [l[0], l[l.len() - 1]])
        .collect();
    let sweeps = if input.smoothing_steps > 0 {
        smooth_on_the_surface(
            input,
            &weights,
            pairs.as_deref(),
            &corners,
            &region_tris,
            &mut plane,
        )
    } else {
        0
    };
    carry_partners_exactly(input, &tiling, pairs.as_deref(), &corners, &mut plane);
    // Cut every region triangle along the map.
    let mut pieces = Vec::new();
    for (t, tri) in region_tris.iter().enumerate() {
        pieces.extend(tiling.split(t, *tri, tri.map(|v| plane[&v])));
    }
    let mut model = assemble(input, shift, &region_tris, &slot, &pieces, &tile_index)?;
    model.smoothing_sweeps = sweeps;
    Ok(model)
}

/// The alignment moved by a rotation of the map's tiling so that its polygon lies about the
/// origin, and that rotation's element g (a flag f of the plane is g⁻¹·f after the move; the
/// isomorphism is kept as it was, so φ(h)·g acts on the moved flags as φ(h) did). Far out the
/// disk's points lose digits: the polygons of R6.10 and R10.3 on the two-ring wheels reach far
/// from the origin, and there the two sides of a paired side cut map edges at different places.
pub(crate) fn recentred(
    alignment: &Alignment,
    group: &Group,
    tiling: &Tiling,
) -> (Alignment, Element) {
    let g = Geometry::Hyperbolic;
    let origin = Complex::ZERO;
    let points = alignment.polygon_points();
    // The midpoint of the polygon's diameter.
    let mut widest = (0.0, origin);
    for (i, &z) in points.iter().enumerate() {
        for &w in &points[i + 1..] {
            let d = g.distance(z, w);
            if d > widest.0 {
                widest = (d, g.midpoint(z, w));
            }
        }
    }
    let Some((shift, rotation)) = tiling.rotation_near(widest.1) else {
        return (alignment.clone(), crate::group::IDENTITY);
    };
    let back = rotation.inverse();
    let unshift = group.inverse(shift);
    let moved = |p: [f64; 2]| {
        let z = back.apply(Complex::new(p[0], p[1]));
        [z.re, z.im]
    };
    let mut out = alignment.clone();
    for cone in &mut out.cones {
        let from = Complex::new(cone.position[0], cone.position[1]);
        cone.position = moved(cone.position);
        let to = Complex::new(cone.position[0], cone.position[1]);
        cone.distance = g.distance(origin, to);
        cone.element = group.mul(unshift, group.mul(cone.element, shift));
        cone.rotation = moved_rotation(&cone.rotation, from, to, cone.order);
    }
    out.polygon = out.polygon.iter().map(|&p| moved(p)).collect();
    (out, shift)
}

/// The rotation about `to` by the angle `rotation` turns about `from`, a multiple of 2π/order:
/// built afresh, as the conjugate's products lose digits far out (1e-4 where the rotation itself
/// was good to 5e-6).
fn moved_rotation(rotation: &Isometry, from: Complex, to: Complex, order: u32) -> Isometry {
    let g = Geometry::Hyperbolic;
    let there = g.to_origin(from);
    let turned = there.conjugate(rotation).apply(Complex::new(0.5, 0.0));
    let steps = (turned.im.atan2(turned.re) * order as f64 / TAU).round();
    let here = g.to_origin(to);
    here.inverse()
        .conjugate(&Isometry::rotation(g, steps * TAU / order as f64))
}

/// Smooths the Tutte layout with periodic boundary conditions: side B_k B_(k+1) and its partner
/// B′_(k+1) B′_k move together through the pairing P_k, the cone points stay where the alignment
/// put them. Kept only if every triangle still turns the same way (the layout stays one-to-one);
/// returns the sweeps kept (0: the Tutte layout).
fn smooth_on_the_surface(
    input: &MappingInput,
    weights: &HashMap<u32, Vec<(u32, f64)>>,
    pairs: Option<&[(u32, u32, usize)]>,
    corners: &std::collections::HashSet<u32>,
    region_tris: &[[u32; 3]],
    plane: &mut HashMap<u32, Complex>,
) -> usize {
    let pairings = input.alignment.pairings();
    let Some(pairs) = pairs else {
        return 0;
    };
    let partners: HashMap<u32, Partner> = pairs
        .iter()
        .map(|&(w, rep, k)| {
            let pairing = pairings[k];
            (w, Partner { rep, pairing })
        })
        .collect();
    let before = plane.clone();
    let sweeps = smooth_periodic(
        weights,
        plane,
        &partners,
        &|v| corners.contains(&v),
        input.smoothing_steps,
    );
    let turns = |plane: &HashMap<u32, Complex>, t: &[u32; 3]| {
        let frame = Geometry::Hyperbolic.to_origin(plane[&t[0]]);
        let k = t.map(|v| to_klein(frame.apply(plane[&v])));
        (k[1] - k[0]).re * (k[2] - k[0]).im - (k[1] - k[0]).im * (k[2] - k[0]).re
    };
    let folded = region_tris
        .iter()
        .any(|t| turns(plane, t).signum() != turns(&before, t).signum());
    if folded {
        *plane = before;
        return 0;
    }
    sweeps
}

/// Each vertex inside a partner side B′_(k+1) B′_k, with the vertex of side k whose image it
/// is, and k. None when a side and its partner have different numbers of vertices.
fn side_partners(side_lists: &[Vec<u32>]) -> Option<Vec<(u32, u32, usize)>> {
    let sides = side_lists.len();
    let mut out = Vec::new();
    // The polygon B₁ … B_n B′_(n−1) … B′₂ has 2n − 2 sides, paired by P₁ … P_(n−1).
    for k in 0..sides / 2 {
        // Side k runs B_(k+1) → B_(k+2) (0-based k); its partner runs the other way.
        let mine = &side_lists[k];
        let theirs = &side_lists[(2 * sides - k - 1) % sides];
        if mine.len() != theirs.len() {
            return None;
        }
        for (i, &v) in mine
            .iter()
            .enumerate()
            .skip(1)
            .take(mine.len().saturating_sub(2))
        {
            out.push((theirs[theirs.len() - 1 - i], v, k));
        }
    }
    Some(out)
}

/// Puts each corner of the region on its point of the tiling and each partner vertex at the
/// exact image of its representative, through the map's tiling rather than the pairings'
/// matrices: far out those are good to about 1e-5, and the two sides of a paired side must cut
/// the map's edges at the same places for every map edge to come out as one curve.
fn carry_partners_exactly(
    input: &MappingInput,
    tiling: &Tiling,
    pairs: Option<&[(u32, u32, usize)]>,
    corners: &std::collections::HashSet<u32>,
    plane: &mut HashMap<u32, Complex>,
) {
    for &v in corners {
        if let Some(corner) = tiling.corner_near(plane[&v]) {
            plane.insert(v, corner);
        }
    }
    let Some(pairs) = pairs else {
        return;
    };
    // P_k = y₁⋯y_(k+1), as `Alignment::pairings` composes it.
    let group = input.map.rotations();
    let mut elements: Vec<Element> = Vec::new();
    for cone in &input.alignment.cones {
        let e = elements
            .last()
            .map_or(cone.element, |&prefix| group.mul(prefix, cone.element));
        elements.push(e);
    }
    for &(w, rep, k) in pairs {
        if let Some(z) = tiling.carry(elements[k], plane[&rep], plane[&w]) {
            plane.insert(w, z);
        }
    }
}

/// Copies the cut region to every face h·A_T and gathers the map's edges into polylines.
fn assemble(
    input: &MappingInput,
    shift: Element,
    region_tris: &[[u32; 3]],
    slot: &HashMap<u32, (Element, usize)>,
    pieces: &[split::Piece],
    tile_index: &dyn Fn(Element) -> usize,
) -> Result<SpaceModel, MappingError> {
    let target_group = &input.target.surface.group;
    let map = input.map;
    let map_group = map.rotations();
    let iso = &input.alignment.isomorphism;
    let faces = map.cells(&[0, 1]);
    let edges = map.cells(&[2, 0]);
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut ids: HashMap<(u8, u64, u64, i64), u32> = HashMap::new();
    let mut cells = SurfaceCells::default();
    // Map-edge segments: (edge coset) → list of (a, b).
    let mut segments: HashMap<u32, Vec<(u32, u32)>> = HashMap::new();
    let mut is_map_vertex: Vec<bool> = Vec::new();
    // The parameters of the crossings seen so far of (mesh edge, map edge).
    let mut crossings: HashMap<(u32, u32, u32), Vec<f64>> = HashMap::new();
    for &h in input.h {
        // φ(h) as it acts on the flags of the recentred plane.
        let phi = map_group.mul(iso.apply(h).ok_or(MappingError::Lost)?, shift);
        // The copy of a region mesh vertex on the face h·A_T.
        let copy = |v: u32| -> u32 {
            let (x, k) = slot[&v];
            input.mesh.tile_grids[tile_index(target_group.mul(h, x))][k]
        };
        for piece in pieces {
            let tri = region_tris[piece.triangle];
            let corners3 = tri.map(|v| input.mesh.positions[copy(v) as usize]);
            let mut piece_ids = Vec::with_capacity(piece.points.len());
            for (k, point) in piece.points.iter().enumerate() {
                let (key, pos) = match *point {
                    PiecePoint::Mesh(v) => {
                        let c = copy(v);
                        ((0, c as u64, 0, 0), input.mesh.positions[c as usize])
                    }
                    PiecePoint::OnEdge(u, v, t) => {
                        let (cu, cv) = (copy(u), copy(v));
                        let (lo, hi, tt) = if cu < cv {
                            (cu, cv, t)
                        } else {
                            (cv, cu, 1.0 - t)
                        };
                        let pos = input.mesh.positions[lo as usize] * (1.0 - tt)
                            + input.mesh.positions[hi as usize] * tt;
                        let m = piece.points.len();
                        let crossed = [piece.on_map_edge[(k + m - 1) % m], piece.on_map_edge[k]]
                            .map(|g| g.map(|g| edges.class_of[map.act(phi, g) as usize]));
                        let crossing = match crossed {
                            [Some(e), None] | [None, Some(e)] => Some(e),
                            [Some(e), Some(f)] if e == f => Some(e),
                            _ => None,
                        };
                        match crossing {
                            // Where a map edge crosses a mesh edge, named by the two; the
                            // parameter, which the two sides of a paired region side give a
                            // little differently far out in the plane, only tells apart two
                            // crossings of one mesh edge by one map edge (lifts far apart).
                            Some(e) if !piece.map_vertex[k] => {
                                let seen = crossings.entry((lo, hi, e)).or_default();
                                let index = match seen
                                    .iter()
                                    .position(|&s: &f64| (s - tt).abs() < SAME_CROSSING)
                                {
                                    Some(i) => i,
                                    None => {
                                        seen.push(tt);
                                        seen.len() - 1
                                    }
                                };
                                (
                                    (3, lo as u64, (hi as u64) << 32 | e as u64, index as i64),
                                    pos,
                                )
                            }
                            _ => {
                                let t = (tt * EDGE_PARAMETER_KEY).round() as i64;
                                ((1, lo as u64, hi as u64, t), pos)
                            }
                        }
                    }
                    PiecePoint::Inside(z) => {
                        let w = piece.surface_weights[k];
                        let pos = corners3[0] * w[0] + corners3[1] * w[1] + corners3[2] * w[2];
                        let kx = ((z.re * PIECE_POINT_KEY).round() as i64) as u64;
                        (
                            (2, h as u64, kx, (z.im * PIECE_POINT_KEY).round() as i64),
                            pos,
                        )
                    }
                };
                let id = *ids.entry(key).or_insert_with(|| {
                    positions.push(dvec(pos));
                    is_map_vertex.push(false);
                    (positions.len() - 1) as u32
                });
                if piece.map_vertex[k] {
                    is_map_vertex[id as usize] = true;
                }
                piece_ids.push(id);
            }
            let flag = map.act(phi, piece.flag);
            let face = faces.class_of[flag as usize];
            // Fan triangulation, turned to run the way the mesh triangle runs.
            let reversed = piece.reversed;
            for k in 1..piece_ids.len() - 1 {
                let t = [piece_ids[0], piece_ids[k], piece_ids[k + 1]];
                if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                    continue;
                }
                cells
                    .triangles
                    .push(if reversed { [t[0], t[2], t[1]] } else { t });
                cells.triangle_face.push(Some(face));
            }
            for (k, side) in piece.on_map_edge.iter().enumerate() {
                if let Some(g) = side {
                    let moved = map.act(phi, *g);
                    let e = edges.class_of[moved as usize];
                    let (a, b) = (piece_ids[k], piece_ids[(k + 1) % piece_ids.len()]);
                    if a != b {
                        let list = segments.entry(e).or_default();
                        let seg = (a.min(b), a.max(b));
                        if !list.contains(&seg) {
                            list.push(seg);
                        }
                    }
                }
            }
        }
    }
    cells.vertex_count = positions.len();
    let mut edge_ids: Vec<u32> = segments.keys().copied().collect();
    edge_ids.sort_unstable();
    for e in edge_ids {
        let polyline = chain_segments(&segments[&e], &is_map_vertex)
            .ok_or(MappingError::BrokenEdge(e as usize))?;
        cells.edges.push(polyline);
    }
    Ok(SpaceModel {
        positions,
        cells,
        region_triangles: region_tris.len(),
        smoothing_sweeps: 0,
    })
}

fn dvec(p: DVec3) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// Orders the segments of one map edge into a polyline from map vertex to map vertex.
fn chain_segments(segments: &[(u32, u32)], is_map_vertex: &[bool]) -> Option<Vec<u32>> {
    let mut next: HashMap<u32, Vec<u32>> = HashMap::new();
    for &(a, b) in segments {
        next.entry(a).or_default().push(b);
        next.entry(b).or_default().push(a);
    }
    let start = next
        .keys()
        .copied()
        .filter(|&v| is_map_vertex[v as usize] && next[&v].len() == 1)
        .min()
        .or_else(|| {
            next.keys()
                .copied()
                .filter(|&v| is_map_vertex[v as usize])
                .min()
        })?;
    let mut line = vec![start];
    let mut prev = u32::MAX;
    let mut cur = start;
    loop {
        let options = &next[&cur];
        let step = options
            .iter()
            .copied()
            .find(|&w| w != prev && !(line.len() > 1 && w == line[line.len() - 2]));
        let Some(w) = step else { break };
        line.push(w);
        if line.len() > segments.len() + 1 {
            return None;
        }
        prev = cur;
        cur = w;
        if is_map_vertex[cur as usize] {
            break;
        }
    }
    (line.len() == segments.len() + 1).then_some(line)
}
