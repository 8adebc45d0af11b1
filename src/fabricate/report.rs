//! The checks of every body as numbers: Manifold status, watertight, 2-manifold, oriented,
//! genus of each component against the expected one, volume, area, bounding box.

use crate::clearance::{Clearance, FrameTouches};
use crate::fabricate::bodies::{Body, Fabrication, Role};
use crate::fabricate::drain::Drainage;
use crate::fabricate::manifold::Manifold;
use crate::fabricate::profile::{Profile, Style};
use crate::mesh::inspect::{WallThickness, self_intersections, wall_thickness};
use crate::mesh::{BoundingBox, MeshCheck};
use crate::tolerance::OVERLAP;
use rayon::prelude::*;
use serde::Serialize;

/// The checks of one printable body (docs/design.md §10), as `report.json` gives them.
#[derive(Clone, Debug, Serialize)]
pub struct BodyReport {
    /// The body's name, such as `frame` or a colour's tiles.
    pub name: String,
    /// What the body is: tiles, frame, core or union.
    pub role: Role,
    /// The body's colour as hex, or "per triangle" for the union.
    pub colour: String,
    /// Triangles in the body's mesh.
    pub triangles: usize,
    /// Vertices used by its triangles.
    pub vertices: usize,
    /// "ok", or Manifold's error when the exported mesh is read back into Manifold.
    pub manifold_status: String,
    /// Every edge in exactly two triangles.
    pub watertight: bool,
    /// Watertight, and every vertex link one cycle.
    pub two_manifold: bool,
    /// Every edge run once in each direction.
    pub oriented: bool,
    /// Edges with one incident triangle.
    pub boundary_edges: usize,
    /// Edges with more than two incident triangles.
    pub nonmanifold_edges: usize,
    /// Interior edges whose two triangles run them in the same direction.
    pub misoriented_edges: usize,
    /// Vertices whose triangles form more than one fan, or none closing up.
    pub nonmanifold_vertices: usize,
    /// Triangles with a repeated vertex or zero area.
    pub degenerate_triangles: usize,
    /// Connected components of the mesh.
    pub components: usize,
    /// Genus of each component, sorted (−1 for a component that is not closed).
    pub genus_measured: Vec<i64>,
    /// The genus each component should have, sorted.
    pub genus_expected: Vec<i64>,
    /// Whether the measured genera are the expected ones.
    pub genus_ok: bool,
    /// Boundary components of the solid (the connected components of its surface).
    pub boundaries: usize,
    /// Boundary components the construction and the profile allow (a sealed cavity the profile
    /// forbids is one too many).
    pub boundaries_expected: usize,
    /// Whether the two agree.
    pub boundaries_ok: bool,
    /// Volume of each sealed cavity (a boundary component facing inward), mm³.
    pub cavities: Vec<f64>,
    /// Splinters below the smallest feature that the boolean left and the build removed.
    pub debris: crate::fabricate::bodies::Debris,
    /// Triangle pairs that cross or touch (pairs sharing a vertex skipped).
    pub self_intersections: usize,
    /// Wall thickness by inward rays, against the profile's minimum wall.
    pub wall: WallThickness,
    /// mm³, from the mesh (divergence theorem) and from Manifold.
    pub volume: f64,
    /// The volume Manifold computes for the body, mm³.
    pub manifold_volume: f64,
    /// mm².
    pub area: f64,
    /// The body's axis-aligned bounding box, mm (`None` for an empty mesh).
    pub bounding_box: Option<BoundingBox>,
}

impl BodyReport {
    /// The checks of one body; walls are measured against `min_wall`.
    pub fn of(body: &Body, min_wall: f64) -> BodyReport {
        let check = MeshCheck::of(&body.mesh);
        let mut genus_measured: Vec<i64> = check
            .components
            .iter()
            .map(|c| c.genus.unwrap_or(-1))
            .collect();
        genus_measured.sort_unstable();
        let mut genus_expected = body.expected_genus.clone();
        genus_expected.sort_unstable();
        let manifold_status = match Manifold::from_mesh(&body.mesh) {
            Ok(_) => "ok".to_string(),
            Err(e) => e.to_string(),
        };
        BodyReport {
            name: body.name.clone(),
            role: body.role,
            colour: if body.role == Role::Union {
                "per triangle".to_string()
            } else {
                body.colour.hex()
            },
            triangles: check.triangles,
            vertices: check.vertices,
            manifold_status,
            debris: body.debris,
            watertight: check.watertight,
            two_manifold: check.two_manifold,
            oriented: check.oriented,
            boundary_edges: check.boundary_edges,
            nonmanifold_edges: check.nonmanifold_edges,
            misoriented_edges: check.misoriented_edges,
            nonmanifold_vertices: check.nonmanifold_vertices,
            degenerate_triangles: check.degenerate_triangles,
            components: check.components.len(),
            genus_ok: genus_measured == genus_expected,
            boundaries: check.components.len(),
            boundaries_expected: body.expected_boundaries,
            boundaries_ok: check.components.len() == body.expected_boundaries,
            cavities: check
                .components
                .iter()
                .filter(|c| c.volume < 0.0)
                .map(|c| -c.volume)
                .collect(),
            genus_measured,
            genus_expected,
            self_intersections: self_intersections(&body.mesh),
            wall: wall_thickness(&body.mesh, min_wall),
            volume: check.volume,
            manifold_volume: body.manifold_volume,
            area: check.area,
            bounding_box: check.bounding_box,
        }
    }

    /// Every topological check passed, and no triangles cross (degenerate slivers from booleans
    /// are reported, not failed; walls are judged in [`FabricationReport`]).
    pub fn passed(&self) -> bool {
        self.manifold_status == "ok"
            && self.watertight
            && self.two_manifold
            && self.oriented
            && self.genus_ok
            && self.boundaries_ok
            && self.self_intersections == 0
    }

    /// Whether this body's walls count toward passing: tiles end in thin wedges against the
    /// tubes they are printed fused to, so their walls are reported, and judged on the union
    /// (what holds together) and the frame.
    pub fn walls_judged(&self) -> bool {
        self.role == Role::Frame || self.role == Role::Union
    }

    /// No wall thinner than the limit it was measured against.
    pub fn walls_ok(&self) -> bool {
        self.wall.thin_triangles == 0
    }
}

/// Whether the colour bodies overlap: Σ body volumes − union volume beyond rounding
/// ([`OVERLAP`] of the union's volume).
pub fn overlapping(overlap_volume: f64, union_volume: f64) -> bool {
    overlap_volume.abs() > OVERLAP * union_volume.abs().max(1.0)
}

/// A list of genera as runs of equal values, sorted: "0×53, 1×5".
fn runs(genera: &[i64]) -> String {
    let mut sorted = genera.to_vec();
    sorted.sort_unstable();
    let mut out: Vec<String> = Vec::new();
    for chunk in sorted.chunk_by(|a, b| a == b) {
        out.push(match chunk.len() {
            1 => chunk[0].to_string(),
            n => format!("{}×{n}", chunk[0]),
        });
    }
    out.join(", ")
}

/// One failed check of a print.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Failure {
    /// Manifold refuses the body's exported mesh.
    Manifold {
        /// The body.
        body: String,
        /// Manifold's error.
        status: String,
    },
    /// The body is not a closed, consistently oriented 2-manifold.
    NotClosed {
        /// The body.
        body: String,
    },
    /// The genera of the body's components differ from the construction's.
    Genus {
        /// The body.
        body: String,
        /// Measured, sorted.
        measured: Vec<i64>,
        /// Expected, sorted.
        expected: Vec<i64>,
    },
    /// The body has other than the expected number of boundary components.
    Boundaries {
        /// The body.
        body: String,
        /// Boundary components measured.
        measured: usize,
        /// Boundary components expected.
        expected: usize,
        /// Volumes of its sealed cavities, mm³.
        cavities: Vec<f64>,
    },
    /// Triangles of the body cross.
    SelfIntersections {
        /// The body.
        body: String,
        /// Crossing pairs.
        pairs: usize,
    },
    /// Walls thinner than the profile's minimum.
    ThinWalls {
        /// The body.
        body: String,
        /// Triangles whose inward ray is too short.
        triangles: usize,
    },
    /// The colour bodies overlap.
    Overlap {
        /// Σ body volumes − union volume, mm³.
        volume: f64,
    },
}

impl Failure {
    /// The body that failed, if the failure is one body's.
    pub fn body(&self) -> Option<&str> {
        match self {
            Failure::Manifold { body, .. }
            | Failure::NotClosed { body }
            | Failure::Genus { body, .. }
            | Failure::Boundaries { body, .. }
            | Failure::SelfIntersections { body, .. }
            | Failure::ThinWalls { body, .. } => Some(body),
            Failure::Overlap { .. } => None,
        }
    }
}

impl std::fmt::Display for Failure {
    /// What failed, without the body's name.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Manifold { status, .. } => write!(f, "Manifold {status}"),
            Failure::NotClosed { .. } => write!(f, "not a closed oriented 2-manifold"),
            Failure::Genus {
                measured, expected, ..
            } => write!(f, "genus [{}] for [{}]", runs(measured), runs(expected)),
            Failure::Boundaries {
                measured,
                expected,
                cavities,
                ..
            } => {
                write!(f, "{measured} boundary components for {expected}")?;
                if !cavities.is_empty() {
                    let volumes: Vec<String> = cavities.iter().map(|v| format!("{v:.1}")).collect();
                    write!(f, " (sealed cavities of {} mm³)", volumes.join(", "))?;
                }
                Ok(())
            }
            Failure::SelfIntersections { pairs, .. } => write!(f, "{pairs} self-intersections"),
            Failure::ThinWalls { triangles, .. } => {
                write!(f, "{triangles} triangles under the minimum wall")
            }
            Failure::Overlap { volume } => write!(f, "bodies overlap by {volume:.3} mm³"),
        }
    }
}

impl BodyReport {
    /// This body's failed checks.
    pub fn failures(&self) -> Vec<Failure> {
        let body = self.name.clone();
        let mut out = Vec::new();
        if self.manifold_status != "ok" {
            out.push(Failure::Manifold {
                body: body.clone(),
                status: self.manifold_status.clone(),
            });
        }
        if !(self.watertight && self.two_manifold && self.oriented) {
            out.push(Failure::NotClosed { body: body.clone() });
        }
        if !self.genus_ok {
            out.push(Failure::Genus {
                body: body.clone(),
                measured: self.genus_measured.clone(),
                expected: self.genus_expected.clone(),
            });
        }
        if !self.boundaries_ok {
            out.push(Failure::Boundaries {
                body: body.clone(),
                measured: self.boundaries,
                expected: self.boundaries_expected,
                cavities: self.cavities.clone(),
            });
        }
        if self.self_intersections > 0 {
            out.push(Failure::SelfIntersections {
                body: body.clone(),
                pairs: self.self_intersections,
            });
        }
        if self.walls_judged() && !self.walls_ok() {
            out.push(Failure::ThinWalls {
                body,
                triangles: self.wall.thin_triangles,
            });
        }
        out
    }
}

/// The checks of a whole fabrication: every body, the union, overlap, clearance and touches.
#[derive(Clone, Debug, Serialize)]
pub struct FabricationReport {
    /// The style the bodies were built in.
    pub style: Style,
    /// The checks of each colour body and the frame (or vertex balls) and core.
    pub bodies: Vec<BodyReport>,
    /// The checks of the union of all bodies, the single-material print.
    pub union: BodyReport,
    /// Σ body volumes − union volume, mm³ (zero when colour bodies do not overlap).
    pub overlap_volume: f64,
    /// How close the map's edges come at print scale, against the tube radius.
    pub clearance: Clearance,
    /// Where the frame's tubes and balls touch as the map's edges and vertices do not.
    pub touches: FrameTouches,
    /// The sealed cavities and the escape holes drilled into them.
    pub drainage: Drainage,
    /// The smallest and the largest vertex ball radius, mm (painted balls are sized from the
    /// nearest other vertex).
    pub ball_radii: [f64; 2],
    /// Every body passed, judged walls are thick enough and the bodies do not overlap.
    pub passed: bool,
}

impl FabricationReport {
    /// Every failed check, body by body, then the overlap.
    pub fn failure_list(&self) -> Vec<Failure> {
        let mut out: Vec<Failure> = self
            .bodies
            .iter()
            .chain([&self.union])
            .flat_map(BodyReport::failures)
            .collect();
        if overlapping(self.overlap_volume, self.union.volume) {
            out.push(Failure::Overlap {
                volume: self.overlap_volume,
            });
        }
        out
    }

    /// What failed, in a line: each failing body with its failed checks (empty when passed).
    pub fn failures(&self) -> String {
        let mut out: Vec<String> = Vec::new();
        let list = self.failure_list();
        for group in list.chunk_by(|a, b| a.body() == b.body()) {
            let why: Vec<String> = group.iter().map(Failure::to_string).collect();
            out.push(match group[0].body() {
                Some(body) => format!("{body}: {}", why.join(", ")),
                None => why.join(", "),
            });
        }
        out.join("; ")
    }

    /// Checks every body of `f` and the union, with walls measured against `profile`'s limits.
    pub fn of(f: &Fabrication, profile: &Profile) -> FabricationReport {
        // Walls against the minimum wall; the frame, standing alone in the wire style, also
        // against the minimum feature (its wires' diameter).
        let min_wall = profile.limits.min_wall;
        let limit = |b: &Body| match b.role {
            Role::Frame | Role::Union if f.style == Style::Wire => {
                min_wall.max(profile.limits.min_feature)
            }
            _ => min_wall,
        };
        // Bodies are checked side by side; the union, the largest, alongside them.
        let (bodies, union) = rayon::join(
            || {
                f.bodies
                    .par_iter()
                    .map(|b| BodyReport::of(b, limit(b)))
                    .collect::<Vec<BodyReport>>()
            },
            || BodyReport::of(&f.union, limit(&f.union)),
        );
        let passed = bodies
            .iter()
            .chain([&union])
            .all(|b| b.passed() && (!b.walls_judged() || b.walls_ok()))
            && !overlapping(f.overlap_volume, union.volume);
        FabricationReport {
            style: f.style,
            bodies,
            union,
            overlap_volume: f.overlap_volume,
            clearance: f.clearance,
            touches: f.touches.clone(),
            drainage: f.drainage.clone(),
            ball_radii: f.surface.ball_range(),
            passed,
        }
    }
}

/// The checks of one mesh object a user brings (`regmap check`): the same numbers as for a
/// body, without an expected genus.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectReport {
    /// The file the object was read from.
    pub file: String,
    /// The object's name within the file.
    pub object: String,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Vertices used by its triangles.
    pub vertices: usize,
    /// "ok", or Manifold's error when the mesh is read into Manifold.
    pub manifold_status: String,
    /// Every edge in exactly two triangles.
    pub watertight: bool,
    /// Watertight, and every vertex link one cycle.
    pub two_manifold: bool,
    /// Every edge run once in each direction.
    pub oriented: bool,
    /// Edges with one incident triangle.
    pub boundary_edges: usize,
    /// Edges with more than two incident triangles.
    pub nonmanifold_edges: usize,
    /// Interior edges whose two triangles run them in the same direction.
    pub misoriented_edges: usize,
    /// Vertices whose triangles form more than one fan, or none closing up.
    pub nonmanifold_vertices: usize,
    /// Triangles with a repeated vertex or zero area.
    pub degenerate_triangles: usize,
    /// Connected components of the mesh.
    pub components: usize,
    /// The genus of each component, sorted (−1 for a component that is not closed).
    pub genus: Vec<i64>,
    /// Triangle pairs that cross or touch (pairs sharing a vertex skipped).
    pub self_intersections: usize,
    /// Wall thickness by inward rays, against `min_wall`.
    pub wall: WallThickness,
    /// Volume by the divergence theorem, in the file's units cubed.
    pub volume: f64,
    /// Surface area, in the file's units squared.
    pub area: f64,
    /// The axis-aligned bounding box, in the file's units (`None` for an empty mesh).
    pub bounding_box: Option<BoundingBox>,
    /// Closed, 2-manifold, oriented, accepted by Manifold, no crossings, walls thick enough.
    pub passed: bool,
}

impl ObjectReport {
    /// Checks one object `mesh` from `file`, measuring walls against `min_wall`.
    pub fn of(
        file: &str,
        object: &str,
        mesh: &crate::mesh::TriMesh,
        min_wall: f64,
    ) -> ObjectReport {
        let check = MeshCheck::of(mesh);
        let manifold_status = match Manifold::from_mesh(mesh) {
            Ok(_) => "ok".to_string(),
            Err(e) => e.to_string(),
        };
        let mut genus: Vec<i64> = check
            .components
            .iter()
            .map(|c| c.genus.unwrap_or(-1))
            .collect();
        genus.sort_unstable();
        let self_intersections = self_intersections(mesh);
        let wall = wall_thickness(mesh, min_wall);
        let passed = check.is_closed_manifold()
            && manifold_status == "ok"
            && self_intersections == 0
            && wall.thin_triangles == 0;
        ObjectReport {
            file: file.to_string(),
            object: object.to_string(),
            triangles: check.triangles,
            vertices: check.vertices,
            manifold_status,
            watertight: check.watertight,
            two_manifold: check.two_manifold,
            oriented: check.oriented,
            boundary_edges: check.boundary_edges,
            nonmanifold_edges: check.nonmanifold_edges,
            misoriented_edges: check.misoriented_edges,
            nonmanifold_vertices: check.nonmanifold_vertices,
            degenerate_triangles: check.degenerate_triangles,
            components: check.components.len(),
            genus,
            self_intersections,
            wall,
            volume: check.volume,
            area: check.area,
            bounding_box: check.bounding_box,
            passed,
        }
    }

    /// What is wrong, in words (empty when it passed).
    pub fn diagnosis(&self) -> Vec<String> {
        let mut d = Vec::new();
        if self.boundary_edges > 0 {
            d.push(format!(
                "not watertight: {} edges border one triangle (holes)",
                self.boundary_edges
            ));
        }
        if self.nonmanifold_edges > 0 {
            d.push(format!(
                "{} edges border more than two triangles",
                self.nonmanifold_edges
            ));
        }
        if self.misoriented_edges > 0 {
            d.push(format!(
                "{} edges between triangles facing opposite ways (flipped normals)",
                self.misoriented_edges
            ));
        }
        if self.nonmanifold_vertices > 0 {
            d.push(format!(
                "{} vertices where the surface pinches",
                self.nonmanifold_vertices
            ));
        }
        if self.watertight && self.oriented && self.volume < 0.0 {
            d.push("inside out: the volume is negative".to_string());
        }
        if self.manifold_status != "ok" {
            d.push(format!("Manifold refuses it: {}", self.manifold_status));
        }
        if self.self_intersections > 0 {
            d.push(format!(
                "{} pairs of triangles cross each other",
                self.self_intersections
            ));
        }
        if self.wall.thin_triangles > 0 {
            d.push(format!(
                "walls thinner than {} mm under {:.1} % of the surface (thinnest {:.3} mm)",
                self.wall.limit,
                100.0 * self.wall.thin_area_fraction,
                self.wall.min.unwrap_or(0.0)
            ));
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn genera_read_as_sorted_runs() {
        assert_eq!(runs(&[1, 0, 0, 2, 0, 1]), "0×3, 1×2, 2");
        assert_eq!(runs(&[25]), "25");
        assert_eq!(runs(&[]), "");
    }
}
