//! The checks of every body as numbers: Manifold status, watertight, 2-manifold, oriented,
//! genus of each component against the expected one, volume, area, bounding box.

use crate::fabricate::bodies::{Body, Fabrication, Role};
use crate::fabricate::manifold::Manifold;
use crate::fabricate::mesh::{BoundingBox, MeshCheck};
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct BodyReport {
    pub name: String,
    pub role: Role,
    pub colour: String,
    pub triangles: usize,
    pub vertices: usize,
    /// "ok", or Manifold's error when the exported mesh is read back into Manifold.
    pub manifold_status: String,
    pub watertight: bool,
    pub two_manifold: bool,
    pub oriented: bool,
    pub boundary_edges: usize,
    pub nonmanifold_edges: usize,
    pub misoriented_edges: usize,
    pub nonmanifold_vertices: usize,
    pub degenerate_triangles: usize,
    pub components: usize,
    /// Genus of each component, sorted (−1 for a component that is not closed).
    pub genus_measured: Vec<i64>,
    pub genus_expected: Vec<i64>,
    pub genus_ok: bool,
    /// mm³, from the mesh (divergence theorem) and from Manifold.
    pub volume: f64,
    pub manifold_volume: f64,
    /// mm².
    pub area: f64,
    pub bounding_box: Option<BoundingBox>,
}

impl BodyReport {
    pub fn of(body: &Body) -> BodyReport {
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
            colour: body.colour.hex(),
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
            genus_ok: genus_measured == genus_expected,
            genus_measured,
            genus_expected,
            volume: check.volume,
            manifold_volume: body.manifold_volume,
            area: check.area,
            bounding_box: check.bounding_box,
        }
    }

    /// Every check passed (degenerate slivers from booleans are reported, not failed).
    pub fn passed(&self) -> bool {
        self.manifold_status == "ok"
            && self.watertight
            && self.two_manifold
            && self.oriented
            && self.genus_ok
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct FabricationReport {
    pub style: String,
    pub bodies: Vec<BodyReport>,
    pub union: BodyReport,
    /// Σ body volumes − union volume, mm³ (zero when colour bodies do not overlap).
    pub overlap_volume: f64,
    pub passed: bool,
}

impl FabricationReport {
    pub fn of(f: &Fabrication) -> FabricationReport {
        let bodies: Vec<BodyReport> = f.bodies.iter().map(BodyReport::of).collect();
        let union = BodyReport::of(&f.union);
        let tolerance = 1e-6 * union.volume.abs().max(1.0);
        let passed = bodies.iter().all(BodyReport::passed)
            && union.passed()
            && f.overlap_volume.abs() <= tolerance;
        FabricationReport {
            style: f.style.to_string(),
            bodies,
            union,
            overlap_volume: f.overlap_volume,
            passed,
        }
    }
}
