//! Alignment by braid transport (docs/design.md §8): no search over cone points.
//!
//! The map realises its own genus-0 subgroup H_S around a region of its own tiles. One copy of
//! each cone point on that region's boundary, in counter-clockwise order (as a chain reads them,
//! or as a star does from inside any region), places cone points B₁ … B_n on corners of the map's
//! tiling with rotations y_k about them, y₁⋯y_n = 1: a standard vector v = π(y) of H_S, placed. Where the braid
//! walk finds a braid β whose image β(h) of the target's vector h extends to an isomorphism onto
//! v, undoing β on the points (each move turns one point about its neighbour) gives cone points
//! whose rotations map onto φ(h): an alignment of h itself, in the time of the walk, whatever the
//! number of cone points. The placed polygon is proved as the search proves its own (the product
//! closes, the chain polygon is convex, h_k ↦ π(y_k) extends to an isomorphism), so a wrong
//! transport can only be rejected, never accepted.

use super::chain::{Chain, Regions};
use super::cut::{CutLimits, cut_chains};
use super::driver::{WalkLimits, braid_to_any};
use super::search::{
    Alignment, ConeVector, Corner, CornerPoint, FoundBy, SearchStats, chain_polygon, corner_at,
    corner_candidates_of, corner_rotation, is_convex, placed_cone,
};
use crate::geometry::{Complex, Isometry, Triangle};
use crate::group::isomorphism::extend;
use crate::group::{Element, Subgroup};
use crate::surface::Surface;
use crate::tiles::MapTiles;
use crate::tolerance::SAME_ISOMETRY;
use std::collections::{HashMap, VecDeque};
use std::time::Instant;
use thiserror::Error;

/// A standard vector of the map's own subgroup H_S, placed: its cone points as corners of the
/// map's tiling, and the rotations about them (elements of H_S, product the identity).
#[derive(Clone, Debug)]
pub struct OwnVector {
    /// The cone points, in vector order.
    points: Vec<Cone>,
    /// The rotations about the points, elements of H_S.
    pub rotations: Vec<Element>,
    /// The cone orders of the rotations.
    pub orders: Vec<u32>,
    /// Read off a chain region, or off a Dirichlet star whose copies are certainly the nearest
    /// (the margin check of [`StarCheck::Proof`]): a standard vector of H_S, fit for a proof.
    certain: bool,
}

/// How sure a Dirichlet star's copies must be to be read (docs/design.md §8): a proof needs the
/// star to be a standard vector of H_S, a transport needs only a start that its proof then
/// checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StarCheck {
    /// For the braid proofs that actions differ: a star only where each nearest copy found is
    /// certainly the nearest of all (nearer P than any corner beyond the radius can be) and no
    /// two lie in one direction from P. A star read wrong may be no standard vector of H_S, and
    /// a walk that misses it would prove nothing.
    Proof,
    /// For transport: the nearest copy found within the radius, certain or not. A transported
    /// alignment is proved afterwards as a searched one is (it closes, its polygon is convex,
    /// h_k ↦ π(y_k) extends to an isomorphism, and its model is verified), so a star read wrong
    /// costs a walk, never a wrong model; checked, the stars lost 26 maps of the catalogue run
    /// (issue #27), R8.8 on `wheel-4x2/8a` among them.
    Transport,
}

impl OwnVector {
    /// A chain region's vector: its points B₁ … B_n, the region laid out in the plane.
    pub fn of_chain(
        surface: &Surface,
        triangle: &Triangle,
        region: &[Element],
        chain: &Chain,
    ) -> OwnVector {
        let n = chain.orders.len();
        let copies: Vec<(Element, usize)> = chain.cone_vertices[..n]
            .iter()
            .map(|&v| {
                (
                    chain.boundary.vertices[v].tile,
                    chain.boundary.vertices[v].corner,
                )
            })
            .collect();
        OwnVector {
            points: placed_copies(surface, triangle, region, &copies, &chain.orders),
            rotations: chain.rotations.clone(),
            orders: chain.orders.clone(),
            certain: true,
        }
    }

    /// Whether the vector is certainly a standard vector of H_S (or of its mirror image): read
    /// off a chain region, or off a star that passed the margin check. Only such a vector may
    /// stand in a proof that actions differ.
    pub fn certain(&self) -> bool {
        self.certain
    }

    /// The vector of a star from a point P inside a Dirichlet region of H_S: the nearest copy
    /// of each cone point to P lies on the region's boundary (it is as near P as the images of
    /// P it is equidistant from), and the region is convex, so the straight arcs from P to the
    /// copies are disjoint and, taken by angle, form a standard generating system. `corners`
    /// are those within `radius` of the origin. The star is certain where each nearest copy
    /// found is certainly the nearest of all (nearer P than any corner beyond the radius can
    /// be) and no two lie in one direction from P; `check` says whether an uncertain one is
    /// read. None where the rotations do not close.
    fn star_from(
        tiles: &MapTiles,
        triangle: &Triangle,
        reader: &Regions,
        (corners, radius): (&[CornerPoint], f64),
        from: Complex,
        (cone_points, check): (usize, StarCheck),
    ) -> Option<OwnVector> {
        let geometry = triangle.geometry;
        let nearest = nearest_copies(reader, geometry, corners, from);
        if nearest.len() != cone_points {
            return None;
        }
        // A corner beyond the radius is at least this far from P.
        let reach = radius - geometry.distance(Complex::ZERO, from);
        let nearest_of_all = nearest.iter().all(|n| n.0 < reach);
        let to = geometry.to_origin(from);
        let mut points: Vec<(f64, Cone)> = nearest
            .into_iter()
            .map(|(_, c)| (to.apply(c.corner.point).arg(), c))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let apart = points.windows(2).all(|w| w[1].0 - w[0].0 >= SAME_DIRECTION);
        let certain = nearest_of_all && apart;
        if check == StarCheck::Proof && !certain {
            return None;
        }
        let points: Vec<Cone> = points.into_iter().map(|(_, c)| c).collect();
        let turned: Vec<(Isometry, Element)> = points
            .iter()
            .map(|c| corner_rotation(tiles, geometry, &c.corner, c.order))
            .collect();
        let product = turned
            .iter()
            .fold(Isometry::identity(geometry), |p, y| p.compose(&y.0));
        if !product.approx_eq(&Isometry::identity(geometry), SAME_ISOMETRY) {
            return None;
        }
        Some(OwnVector {
            rotations: turned.iter().map(|r| r.1).collect(),
            orders: points.iter().map(|c| c.order).collect(),
            points,
            certain,
        })
    }

    /// The vector's mirror image in the base triangle's mirror a: the points reflected, in
    /// reverse order, with the counter-clockwise rotations about them (which generate the
    /// conjugate of H_S by a). A target's action of H may be the map's only up to a reflection,
    /// and braids never reverse orientation.
    fn mirrored(&self, tiles: &MapTiles, triangle: &Triangle) -> Option<OwnVector> {
        let mirror = triangle.reflection(0);
        let mut points = Vec::new();
        for c in self.points.iter().rev() {
            let corner = snapped(tiles, triangle, mirror.apply(c.corner.point)).ok()?;
            points.push(Cone {
                corner,
                order: c.order,
            });
        }
        let rotations = points
            .iter()
            .map(|c| corner_rotation(tiles, triangle.geometry, &c.corner, c.order).1)
            .collect();
        // The mirror image of a chain region or of a Dirichlet star is one.
        Some(OwnVector {
            rotations,
            orders: points.iter().map(|c| c.order).collect(),
            points,
            certain: self.certain,
        })
    }

    /// The vector read from the next cone point on: (h₂ … h_n, h₁), standard too.
    fn shifted(&self, by: usize) -> OwnVector {
        let mut out = self.clone();
        out.points.rotate_left(by);
        out.rotations.rotate_left(by);
        out.orders.rotate_left(by);
        out
    }
}

/// The nearest copy to `from` among `corners` of each cone point of S/H_S (an orbit of a corner
/// type with a non-trivial rotation in H_S), with its distance.
fn nearest_copies(
    reader: &Regions,
    geometry: crate::geometry::Geometry,
    corners: &[CornerPoint],
    from: Complex,
) -> Vec<(f64, Cone)> {
    let mut nearest: HashMap<(usize, u32), (f64, &CornerPoint, u32)> = HashMap::new();
    for c in corners {
        let corner = c.kind.index();
        let order = reader.cone_order(c.flag, corner);
        if order < 2 {
            continue;
        }
        let orbit = (
            corner,
            reader.point_orbits()[corner].class_of[c.flag as usize],
        );
        let d = geometry.distance(from, c.point);
        let slot = nearest.entry(orbit).or_insert((f64::INFINITY, c, order));
        if d < slot.0 {
            *slot = (d, c, order);
        }
    }
    nearest
        .into_values()
        .map(|(d, c, order)| {
            let cone = Cone {
                corner: c.clone(),
                order,
            };
            (d, cone)
        })
        .collect()
}

/// Directions from P (radians) closer than this are one: two copies there would make arcs that
/// overlap. Distinct corners seen from a generic point of a triangle differ by far more.
const SAME_DIRECTION: f64 = 1e-9;

/// Points P the Dirichlet stars are read from: the centres of this many triangles nearest the
/// origin, each giving its own vector.
const STAR_CENTRES: usize = 3;

/// Farthest a Dirichlet star looks for a copy of a cone point: beyond about 8 the disk's digits
/// no longer place corners (see [`placed_copies`]).
const STAR_RADIUS: f64 = 8.0;

/// The map's own placed vectors of H_S, each with all its cyclic shifts: chain regions cut
/// along paths through S/H_S (at most `limits.max_regions`), then stars from inside Dirichlet
/// regions, which exist where no path through the cone points does (a small S/H_S with many
/// cone points), read as `check` says: from the nearest radius where any star is read.
pub fn own_vectors(
    surface: &Surface,
    tiles: &MapTiles,
    triangle: &Triangle,
    h: &Subgroup,
    (limits, check): (CutLimits, StarCheck),
) -> Vec<OwnVector> {
    // A placed vector that closes but does not generate H_S is no standard vector of it.
    let generates = |v: &OwnVector| surface.group.subgroup(&v.rotations).order() == h.order();
    let mut found: Vec<OwnVector> = cut_chains(surface, h, limits)
        .into_iter()
        .map(|(region, chain)| OwnVector::of_chain(surface, triangle, &region, &chain))
        .filter(generates)
        .collect();
    let reader = Regions::new(surface, h);
    let cone_points = found
        .first()
        .map(|v| v.orders.len())
        .unwrap_or_else(|| cone_count(&reader, surface));
    let mut radius = 2.0;
    while radius <= STAR_RADIUS {
        let corners = corner_candidates_of(tiles, triangle, radius);
        let centres = corners
            .iter()
            .filter(|c| c.kind == Corner::O)
            .take(STAR_CENTRES);
        // A star that does not generate looks farther, as one not read does: so the stars of
        // `StarCheck::Transport` are there wherever those of `StarCheck::Proof` are.
        let stars: Vec<OwnVector> = centres
            .filter_map(|c| {
                // Off every mirror and corner: a point of the triangle next to the edge midpoint.
                let from = triangle
                    .geometry
                    .midpoint(c.point, c.transform.apply(triangle.centre));
                let within = (&corners[..], radius);
                OwnVector::star_from(tiles, triangle, &reader, within, from, (cone_points, check))
            })
            .filter(generates)
            .collect();
        if !stars.is_empty() {
            found.extend(stars);
            break;
        }
        radius += 2.0;
    }
    let mirrors: Vec<OwnVector> = found
        .iter()
        .filter_map(|v| v.mirrored(tiles, triangle))
        .collect();
    found.extend(mirrors);
    let mut out: Vec<OwnVector> = Vec::new();
    for v in found {
        for by in 0..v.orders.len() {
            let w = v.shifted(by);
            match out.iter_mut().find(|u| u.rotations == w.rotations) {
                // The rotations are what a proof compares: certain if read certainly once.
                Some(u) => u.certain |= w.certain,
                None => out.push(w),
            }
        }
    }
    out
}

/// The number of cone points of S/H: H-orbits of points with a non-trivial stabiliser.
fn cone_count(reader: &Regions, surface: &Surface) -> usize {
    let mut seen = std::collections::HashSet::new();
    for t in 0..surface.tiles() as Element {
        for c in 0..surface.polygon.corners.len() {
            if reader.cone_order(t, c) > 1 {
                seen.insert((c, reader.point_orbits()[c].class_of[t as usize]));
            }
        }
    }
    seen.len()
}

/// Why a transport gave no alignment.
#[derive(Clone, Copy, Debug, Error, PartialEq, Eq)]
pub enum TransportFailure {
    /// The braid walk found no braid of the target's vector onto the map's within its limits
    /// (or proved there is none: `exhausted`).
    #[error("no braid of the target's vector reached the map's (orbit exhausted: {exhausted})")]
    NoBraid {
        /// The whole orbit was walked: the actions differ.
        exhausted: bool,
    },
    /// A moved cone point is not a corner of the tiling (the points lost digits).
    #[error("a transported cone point is not a corner of the map's tiling")]
    OffTheTiling,
    /// The transported rotations do not multiply to the identity.
    #[error("the transported rotations do not close")]
    NotClosed,
    /// The transported chain polygon is not convex.
    #[error("the transported chain polygon is not convex")]
    NotConvex,
    /// The transported rotations do not extend to an isomorphism H_T → H_S.
    #[error("the transported rotations give no isomorphism onto the map's subgroup")]
    NoIsomorphism,
}

/// A cone point being moved: its corner of the tiling and its rotation's order.
#[derive(Clone, Debug)]
struct Cone {
    corner: CornerPoint,
    order: u32,
}

/// Own vectors a transport gives up on after their braid's points failed (not convex, say):
/// each retry is another walk.
const TRANSPORT_TRIES: usize = 3;

/// The alignment of the target's vector obtained by moving one of the map's own vectors' cone
/// points along the braid that takes the target's vector onto that vector: one walk aims at all
/// of them, and where the first met gives no alignment, the walk is repeated without it.
pub fn transported(
    tiles: &MapTiles,
    triangle: &Triangle,
    map: (&Surface, &[OwnVector]),
    target: &ConeVector,
    limits: WalkLimits,
) -> Result<Alignment, TransportFailure> {
    let start = Instant::now();
    let (surface, owns) = map;
    let mut left: Vec<&OwnVector> = owns.iter().collect();
    // The failure of the first vector met says more than a later walk that met nothing.
    let mut failure = None;
    for _ in 0..TRANSPORT_TRIES {
        let aims: Vec<(&[Element], &[u32])> = left
            .iter()
            .map(|v| (&v.rotations[..], &v.orders[..]))
            .collect();
        let (walk, met) = braid_to_any(
            target.group,
            &target.rotations,
            &target.orders,
            &surface.group,
            &aims,
            limits,
        );
        let (Some((_, _, braid)), Some(j)) = (walk.found, met) else {
            return Err(failure.unwrap_or(TransportFailure::NoBraid {
                exhausted: walk.exhausted,
            }));
        };
        match moved_along(tiles, triangle, left[j], &braid, target) {
            Ok(mut alignment) => {
                alignment.stats.seconds = start.elapsed().as_secs_f64();
                return Ok(alignment);
            }
            Err(f) => failure = failure.or(Some(f)),
        }
        left.remove(j);
    }
    Err(failure.expect("every try that did not return failed"))
}

/// The own vector's points moved back along `braid`, proved as an alignment of the target's
/// vector.
fn moved_along(
    tiles: &MapTiles,
    triangle: &Triangle,
    own: &OwnVector,
    braid: &[i32],
    target: &ConeVector,
) -> Result<Alignment, TransportFailure> {
    let mut cones = own.points.clone();
    // β was applied left to right to the target's vector; undo it on the map's points.
    for &mv in braid.iter().rev() {
        undo_move(
            tiles,
            triangle,
            &mut cones,
            mv.unsigned_abs() as usize - 1,
            mv > 0,
        )?;
    }
    realised(tiles, triangle, target, &cones)
}

/// The copies (tile, corner) of a region's boundary as corners of the tiling, with their cone
/// orders: the region laid out from its central tile, tile by tile across shared sides.
fn placed_copies(
    surface: &Surface,
    triangle: &Triangle,
    region: &[Element],
    copies: &[(Element, usize)],
    cone_orders: &[u32],
) -> Vec<Cone> {
    let group = &surface.group;
    let inside: std::collections::HashSet<Element> = region.iter().copied().collect();
    // Laid out from its central tile, placed where its shortest word puts it (near the origin),
    // the region stays near the origin, where the disk keeps its digits: a region 12 from the
    // origin gave products of rotations off the identity by 1e-5.
    let root = central_tile(surface, region, &inside);
    let word = group.word(root);
    let place = word
        .0
        .iter()
        .fold(Isometry::identity(triangle.geometry), |t, &s| {
            t.compose(&triangle.reflection(s))
        });
    let mut transform: HashMap<Element, Isometry> = HashMap::from([(root, place)]);
    let mut queue = VecDeque::from([root]);
    while let Some(t) = queue.pop_front() {
        for &s in &surface.polygon.sides {
            let next = group.right(t, s);
            if inside.contains(&next) && !transform.contains_key(&next) {
                transform.insert(next, transform[&t].compose(&triangle.reflection(s)));
                queue.push_back(next);
            }
        }
    }
    let orders = [triangle.p, triangle.q, 2];
    copies
        .iter()
        .zip(cone_orders)
        .map(|(&(tile, corner), &order)| {
            let kind = Corner::ALL[corner];
            let t = transform[&tile];
            let point = t.apply(triangle.corners()[kind.index()]);
            Cone {
                corner: CornerPoint {
                    point,
                    kind,
                    order: orders[kind.index()],
                    flag: tile,
                    transform: t,
                    distance: triangle.geometry.distance(Complex::ZERO, point),
                },
                order,
            }
        })
        .collect()
}

/// The region's tile with the fewest steps across sides to its farthest tile.
fn central_tile(
    surface: &Surface,
    region: &[Element],
    inside: &std::collections::HashSet<Element>,
) -> Element {
    let eccentricity = |from: Element| {
        let mut depth: HashMap<Element, usize> = HashMap::from([(from, 0)]);
        let mut queue = VecDeque::from([from]);
        let mut farthest = 0;
        while let Some(t) = queue.pop_front() {
            let d = depth[&t];
            farthest = farthest.max(d);
            for &s in &surface.polygon.sides {
                let next = surface.group.right(t, s);
                if inside.contains(&next) && !depth.contains_key(&next) {
                    depth.insert(next, d + 1);
                    queue.push_back(next);
                }
            }
        }
        farthest
    };
    *region
        .iter()
        .min_by_key(|&&t| (eccentricity(t), t))
        .expect("a region has a tile")
}

/// The inverse of the braid move on entries i, i + 1 (σ_i when `positive`, else σ_i⁻¹), on
/// the points: σ_i takes (x, y) to (y, y⁻¹xy), whose second point is y⁻¹ of x's; σ_i⁻¹ takes
/// (x, y) to (xyx⁻¹, x), whose first point is x of y's. Undoing σ_i is doing σ_i⁻¹.
fn undo_move(
    tiles: &MapTiles,
    triangle: &Triangle,
    cones: &mut [Cone],
    i: usize,
    positive: bool,
) -> Result<(), TransportFailure> {
    let geometry = triangle.geometry;
    let rotation = |c: &Cone| corner_rotation(tiles, geometry, &c.corner, c.order).0;
    let (x, y) = (cones[i].clone(), cones[i + 1].clone());
    if positive {
        // σ_i⁻¹: (x, y) ↦ (xyx⁻¹ about x(P_y), x).
        let moved = rotation(&x).apply(y.corner.point);
        cones[i] = Cone {
            corner: snapped(tiles, triangle, moved)?,
            order: y.order,
        };
        cones[i + 1] = x;
    } else {
        // σ_i: (x, y) ↦ (y, y⁻¹xy about y⁻¹(P_x)).
        let moved = rotation(&y).inverse().apply(x.corner.point);
        cones[i] = y;
        cones[i + 1] = Cone {
            corner: snapped(tiles, triangle, moved)?,
            order: x.order,
        };
    }
    Ok(())
}

/// The tiling corner at z, its point put back exactly on the corner: moved points would
/// otherwise lose digits with every move.
fn snapped(
    tiles: &MapTiles,
    triangle: &Triangle,
    z: Complex,
) -> Result<CornerPoint, TransportFailure> {
    let c = corner_at(tiles, triangle, z).ok_or(TransportFailure::OffTheTiling)?;
    let point = c.transform.apply(triangle.corners()[c.kind.index()]);
    Ok(CornerPoint {
        point,
        distance: triangle.geometry.distance(Complex::ZERO, point),
        ..c
    })
}

/// The cone points as an alignment of the target's vector, proved as the search proves its own.
fn realised(
    tiles: &MapTiles,
    triangle: &Triangle,
    target: &ConeVector,
    cones: &[Cone],
) -> Result<Alignment, TransportFailure> {
    let geometry = triangle.geometry;
    let turned: Vec<(Isometry, Element)> = cones
        .iter()
        .map(|c| corner_rotation(tiles, geometry, &c.corner, c.order))
        .collect();
    let rotations: Vec<Isometry> = turned.iter().map(|r| r.0).collect();
    let product = rotations
        .iter()
        .fold(Isometry::identity(geometry), |p, y| p.compose(y));
    if !product.approx_eq(&Isometry::identity(geometry), SAME_ISOMETRY) {
        return Err(TransportFailure::NotClosed);
    }
    let points: Vec<Complex> = cones.iter().map(|c| c.corner.point).collect();
    let polygon = chain_polygon(geometry, &points, &rotations);
    if !is_convex(&polygon) {
        return Err(TransportFailure::NotConvex);
    }
    let images: Vec<Element> = turned.iter().map(|r| r.1).collect();
    let isomorphism = extend(target.group, &target.rotations, tiles.rotations(), &images)
        .map_err(|_| TransportFailure::NoIsomorphism)?;
    let placed = cones
        .iter()
        .zip(&turned)
        .map(|(c, &(rotation, e))| {
            placed_cone(
                tiles,
                geometry,
                c.corner.point,
                c.order,
                c.corner.kind,
                e,
                rotation,
            )
        })
        .collect();
    Ok(Alignment {
        cones: placed,
        polygon: polygon.iter().map(|z| [z.re, z.im]).collect(),
        isomorphism,
        stats: SearchStats::default(),
        found_by: FoundBy::Transport,
    })
}
