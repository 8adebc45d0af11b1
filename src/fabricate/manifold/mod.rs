//! Manifold's booleans behind one safe interface, on either of two backends.
//!
//! - [`Backend::Rust`] (the default): crate `manifold-rust`, a pure-Rust port of Manifold 3.5.4
//!   that passes the C++ test suite. It needs nothing at build time beyond cargo, so a fresh
//!   machine builds regmap with no cmake and no libclang.
//! - [`Backend::C`] (cargo feature `manifold-c`): Manifold's own C API through
//!   `luacad-manifold-sys` (Manifold 3.4), whose build runs CMake and bindgen. Its module,
//!   `c.rs`, holds the crate's only `unsafe` code.
//!
//! Both take and give meshes in Manifold's interchange form ([`MeshGl`], the C++ `MeshGL64`), so
//! everything above that (labels as original IDs, merging split vertices back) is written once,
//! here. The backend is chosen once per process ([`set_backend`]) before any solid is built:
//! every solid of a fabrication comes from the same backend, and a boolean of two solids of
//! different backends is a programming error.

#[cfg(feature = "manifold-c")]
mod c;
mod rust;

use crate::mesh::TriMesh;
use glam::DVec3;
use std::fmt;
use std::str::FromStr;
use std::sync::atomic::{AtomicU8, Ordering};
use thiserror::Error;

/// Manifold's status codes, other than "no error".
#[derive(Debug, Error, Clone, Copy, PartialEq, Eq)]
pub enum ManifoldError {
    /// A vertex coordinate is NaN or infinite.
    #[error("a vertex is not finite")]
    NonFiniteVertex,
    /// The mesh is open, or an edge has other than two triangles.
    #[error("the mesh is not a closed 2-manifold")]
    NotManifold,
    /// A triangle names a vertex past the end of the vertex list.
    #[error("a triangle names a vertex out of range")]
    VertexIndexOutOfBounds,
    /// The vertex property array is not a whole number of vertices.
    #[error("vertex properties have the wrong length")]
    PropertiesWrongLength,
    /// Fewer than three properties per vertex.
    #[error("vertex positions are missing")]
    MissingPositionProperties,
    /// The merge-from and merge-to lists differ in length.
    #[error("merge vectors differ in length")]
    MergeVectorsDifferentLengths,
    /// A merge entry names a vertex out of range.
    #[error("a merge index is out of range")]
    MergeIndexOutOfBounds,
    /// A run transform is not 12 numbers.
    #[error("a transform has the wrong length")]
    TransformWrongLength,
    /// The run index does not fit the triangle list.
    #[error("the run index has the wrong length")]
    RunIndexWrongLength,
    /// The face IDs are not one per triangle.
    #[error("face IDs have the wrong length")]
    FaceIdWrongLength,
    /// A constructor was given impossible parameters.
    #[error("invalid construction")]
    InvalidConstruction,
    /// The result has more triangles than Manifold indexes.
    #[error("the result is too large")]
    ResultTooLarge,
    /// A status this wrapper does not know (the backend's code for it).
    #[error("unknown Manifold status {0}")]
    Unknown(u32),
}

/// Which implementation of Manifold builds the solids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, clap::ValueEnum)]
pub enum Backend {
    /// `manifold-rust`, the pure-Rust port (always built).
    #[default]
    Rust,
    /// Manifold's C API (built with the cargo feature `manifold-c`).
    C,
}

/// A backend this binary was not built with.
#[derive(Debug, Error, Clone, Copy, PartialEq, Eq)]
#[error(
    "the {0} backend is not built in: rebuild with `--features manifold-c` (needs cmake and libclang)"
)]
pub struct BackendUnavailable(pub Backend);

impl Backend {
    /// Every backend, built in or not.
    pub const ALL: [Backend; 2] = [Backend::Rust, Backend::C];

    /// Whether this binary can build solids with this backend.
    pub fn is_available(self) -> bool {
        match self {
            Backend::Rust => true,
            Backend::C => cfg!(feature = "manifold-c"),
        }
    }

    /// The backends this binary was built with, the default first.
    pub fn available() -> Vec<Backend> {
        Backend::ALL
            .into_iter()
            .filter(|b| b.is_available())
            .collect()
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Backend::Rust => "rust",
            Backend::C => "c",
        })
    }
}

/// An unknown backend name.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("unknown Manifold backend `{0}`: expected `rust` or `c`")]
pub struct UnknownBackend(pub String);

impl FromStr for Backend {
    type Err = UnknownBackend;
    fn from_str(s: &str) -> Result<Backend, UnknownBackend> {
        match s {
            "rust" => Ok(Backend::Rust),
            "c" => Ok(Backend::C),
            other => Err(UnknownBackend(other.to_string())),
        }
    }
}

/// The process's backend, as `Backend as u8`.
static BACKEND: AtomicU8 = AtomicU8::new(Backend::Rust as u8);

/// Chooses the backend every solid built from now on comes from. Call it before a fabrication
/// starts, never during one (solids of two backends cannot meet in a boolean).
pub fn set_backend(backend: Backend) -> Result<(), BackendUnavailable> {
    if !backend.is_available() {
        return Err(BackendUnavailable(backend));
    }
    BACKEND.store(backend as u8, Ordering::SeqCst);
    Ok(())
}

/// The backend solids are built with now.
pub fn backend() -> Backend {
    match BACKEND.load(Ordering::SeqCst) {
        x if x == Backend::C as u8 => Backend::C,
        _ => Backend::Rust,
    }
}

/// A mesh in Manifold's interchange form (the C++ `MeshGL64`): interleaved vertex properties
/// (the first three are the position), triangles as vertex indices, runs of triangles that each
/// come from one original solid, and the vertices split for properties that are one vertex.
#[derive(Clone, Debug, Default)]
struct MeshGl {
    num_prop: usize,
    vert_properties: Vec<f64>,
    tri_verts: Vec<u64>,
    run_index: Vec<u64>,
    run_original_id: Vec<u32>,
    merge_from_vert: Vec<u64>,
    merge_to_vert: Vec<u64>,
}

impl MeshGl {
    /// A mesh's positions and triangles, with no runs (Manifold gives it one fresh ID).
    fn of_mesh(mesh: &TriMesh, triangle_order: impl Iterator<Item = usize>) -> MeshGl {
        MeshGl {
            num_prop: 3,
            vert_properties: mesh.positions.iter().flat_map(|p| p.to_array()).collect(),
            tri_verts: triangle_order
                .flat_map(|t| mesh.triangles[t].map(u64::from))
                .collect(),
            ..MeshGl::default()
        }
    }

    /// Back to a mesh, each triangle with the original ID of its run.
    fn into_mesh_out(self) -> MeshOut {
        let num_prop = self.num_prop.max(3);
        let positions = self
            .vert_properties
            .chunks_exact(num_prop)
            .map(|p| DVec3::new(p[0], p[1], p[2]))
            .collect();
        // Vertices split for properties or at run boundaries are merged back into one.
        let mut to: Vec<u32> = (0..self.vert_properties.len() / num_prop)
            .map(|v| v as u32)
            .collect();
        for (&from, &target) in self.merge_from_vert.iter().zip(&self.merge_to_vert) {
            if let Some(slot) = to.get_mut(from as usize) {
                *slot = target as u32;
            }
        }
        let triangles: Vec<[u32; 3]> = self
            .tri_verts
            .chunks_exact(3)
            .map(|t| [to[t[0] as usize], to[t[1] as usize], to[t[2] as usize]])
            .collect();
        let mut original_id = vec![u32::MAX; triangles.len()];
        let runs = &self.run_index;
        for (r, &id) in self.run_original_id.iter().enumerate() {
            let end = |k: usize| runs.get(k).map_or(triangles.len(), |&x| x as usize / 3);
            let (from, to) = (end(r).min(triangles.len()), end(r + 1).min(triangles.len()));
            original_id[from..to.max(from)].fill(id);
        }
        MeshOut {
            mesh: TriMesh::new(positions, triangles),
            original_id,
        }
    }
}

/// A boolean operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
    Union,
    Difference,
    Intersection,
}

/// One backend's solid.
#[allow(
    clippy::large_enum_variant,
    reason = "the C API's solid is a handle; boxing the default backend's would cost every solid \
              an allocation for the optional backend's sake"
)]
enum Solid {
    Rust(rust::Solid),
    #[cfg(feature = "manifold-c")]
    C(c::Solid),
}

/// Runs `$body` on the backend solid inside `$solid`, whichever backend it is.
macro_rules! on_solid {
    ($solid:expr, $s:ident => $body:expr) => {
        match $solid {
            Solid::Rust($s) => $body,
            #[cfg(feature = "manifold-c")]
            Solid::C($s) => $body,
        }
    };
}

/// Wraps the result of a backend call in the same variant it came from.
macro_rules! keep_backend {
    ($solid:expr, $s:ident => $body:expr) => {
        match $solid {
            Solid::Rust($s) => Solid::Rust($body),
            #[cfg(feature = "manifold-c")]
            Solid::C($s) => Solid::C($body),
        }
    };
}

/// An owned Manifold solid.
pub struct Manifold(Solid);

/// A mesh read back from Manifold: positions, triangles and the original ID of each triangle
/// (the ID of the input solid it came from, carried through booleans).
#[derive(Clone, Debug, Default)]
pub struct MeshOut {
    /// The closed mesh.
    pub mesh: TriMesh,
    /// Per triangle, the original ID of the solid it came from.
    pub original_id: Vec<u32>,
}

/// The properties Manifold reports for a solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Properties {
    /// Enclosed volume.
    pub volume: f64,
    /// Surface area.
    pub surface_area: f64,
    /// Genus from the Euler characteristic (of all components together).
    pub genus: i64,
    /// Number of triangles.
    pub triangles: usize,
    /// Bounding box corner with the least coordinates.
    pub min: DVec3,
    /// Bounding box corner with the greatest coordinates.
    pub max: DVec3,
}

impl Manifold {
    fn from_gl(backend: Backend, gl: &MeshGl) -> Result<Manifold, ManifoldError> {
        let solid = match backend {
            Backend::Rust => Solid::Rust(rust::Solid::from_gl(gl)),
            #[cfg(feature = "manifold-c")]
            Backend::C => Solid::C(c::Solid::from_gl(gl)),
            #[cfg(not(feature = "manifold-c"))]
            Backend::C => panic!("{}", BackendUnavailable(backend)),
        };
        let solid = Manifold(solid);
        solid.status()?;
        Ok(solid)
    }

    /// Reserves `n` consecutive fresh original IDs of a backend; returns the first.
    fn reserve_ids(backend: Backend, n: u32) -> u32 {
        match backend {
            Backend::Rust => rust::Solid::reserve_ids(n),
            #[cfg(feature = "manifold-c")]
            Backend::C => c::Solid::reserve_ids(n),
            #[cfg(not(feature = "manifold-c"))]
            Backend::C => panic!("{}", BackendUnavailable(backend)),
        }
    }

    /// The backend this solid came from.
    pub fn backend(&self) -> Backend {
        match self.0 {
            Solid::Rust(_) => Backend::Rust,
            #[cfg(feature = "manifold-c")]
            Solid::C(_) => Backend::C,
        }
    }

    /// The solid bounded by a closed mesh; its triangles get a fresh original ID. Manifold
    /// refuses meshes that are not closed 2-manifolds with a status, turned into an error here.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Manifold, ManifoldError> {
        Manifold::from_mesh_in(backend(), mesh)
    }

    /// [`Manifold::from_mesh`] on a backend picked explicitly, not the process's (for comparing
    /// backends). Panics when that backend is not built in.
    pub fn from_mesh_in(backend: Backend, mesh: &TriMesh) -> Result<Manifold, ManifoldError> {
        Manifold::from_gl(backend, &MeshGl::of_mesh(mesh, 0..mesh.triangles.len()))
    }

    /// The solid bounded by a closed mesh whose triangles carry labels: each distinct label gets
    /// its own fresh original ID, so that a boolean result still tells which label each of its
    /// triangles came from. Returns the solid and the (original ID, label) pairs.
    pub fn from_labelled_mesh(
        mesh: &TriMesh,
        labels: &[u32],
    ) -> Result<(Manifold, Vec<(u32, u32)>), ManifoldError> {
        Manifold::from_labelled_mesh_in(backend(), mesh, labels)
    }

    /// [`Manifold::from_labelled_mesh`] on a backend picked explicitly, not the process's (for
    /// comparing backends). Panics when that backend is not built in.
    pub fn from_labelled_mesh_in(
        backend: Backend,
        mesh: &TriMesh,
        labels: &[u32],
    ) -> Result<(Manifold, Vec<(u32, u32)>), ManifoldError> {
        assert_eq!(labels.len(), mesh.triangles.len(), "one label per triangle");
        let mut order: Vec<usize> = (0..mesh.triangles.len()).collect();
        order.sort_by_key(|&t| labels[t]);
        let mut gl = MeshGl::of_mesh(mesh, order.iter().copied());
        let mut run_labels: Vec<u32> = Vec::new();
        for (k, &t) in order.iter().enumerate() {
            if run_labels.last() != Some(&labels[t]) {
                gl.run_index.push(3 * k as u64);
                run_labels.push(labels[t]);
            }
        }
        gl.run_index.push(gl.tri_verts.len() as u64);
        let first = Manifold::reserve_ids(backend, run_labels.len() as u32);
        gl.run_original_id = (0..run_labels.len() as u32).map(|k| first + k).collect();
        let ids = gl.run_original_id.clone();
        let solid = Manifold::from_gl(backend, &gl)?;
        Ok((solid, ids.into_iter().zip(run_labels).collect()))
    }

    /// A sphere of `radius` about `centre`, with `segments` around its equator.
    pub fn sphere(centre: DVec3, radius: f64, segments: u32) -> Manifold {
        Manifold::sphere_in(backend(), centre, radius, segments)
    }

    /// [`Manifold::sphere`] on a backend picked explicitly, not the process's (for comparing
    /// backends). Panics when that backend is not built in.
    pub fn sphere_in(backend: Backend, centre: DVec3, radius: f64, segments: u32) -> Manifold {
        let ball = match backend {
            Backend::Rust => Solid::Rust(rust::Solid::sphere(radius, segments)),
            #[cfg(feature = "manifold-c")]
            Backend::C => Solid::C(c::Solid::sphere(radius, segments)),
            #[cfg(not(feature = "manifold-c"))]
            Backend::C => panic!("{}", BackendUnavailable(backend)),
        };
        Manifold(ball).translate(centre)
    }

    /// This solid moved by `by`.
    pub fn translate(&self, by: DVec3) -> Manifold {
        Manifold(keep_backend!(&self.0, s => s.translate(by)))
    }

    /// A copy with a fresh original ID for all its triangles (so a boolean result tells them
    /// apart from every other input's).
    pub fn as_original(&self) -> Manifold {
        Manifold(keep_backend!(&self.0, s => s.as_original()))
    }

    /// This solid's original ID, or `None` when it is the product of a boolean or transform.
    pub fn original_id(&self) -> Option<u32> {
        u32::try_from(on_solid!(&self.0, s => s.original_id())).ok()
    }

    /// Manifold's status for this solid: `Ok` unless its construction failed.
    pub fn status(&self) -> Result<(), ManifoldError> {
        on_solid!(&self.0, s => s.status())
    }

    /// Whether the solid has no triangles.
    pub fn is_empty(&self) -> bool {
        on_solid!(&self.0, s => s.is_empty())
    }

    fn boolean(&self, other: &Manifold, op: Op) -> Result<Manifold, ManifoldError> {
        let out = match (&self.0, &other.0) {
            (Solid::Rust(a), Solid::Rust(b)) => Solid::Rust(a.boolean(b, op)),
            #[cfg(feature = "manifold-c")]
            (Solid::C(a), Solid::C(b)) => Solid::C(a.boolean(b, op)),
            #[cfg(feature = "manifold-c")]
            _ => panic!("a boolean of solids of two backends (set_backend during a fabrication)"),
        };
        let out = Manifold(out);
        out.status()?;
        Ok(out)
    }

    /// The union of the two solids.
    pub fn union(&self, other: &Manifold) -> Result<Manifold, ManifoldError> {
        self.boolean(other, Op::Union)
    }

    /// This solid less the other.
    pub fn difference(&self, other: &Manifold) -> Result<Manifold, ManifoldError> {
        self.boolean(other, Op::Difference)
    }

    /// The common part of the two solids.
    pub fn intersection(&self, other: &Manifold) -> Result<Manifold, ManifoldError> {
        self.boolean(other, Op::Intersection)
    }

    /// The union of many solids at once (Manifold's batch boolean, much faster than folding).
    pub fn union_all(solids: &[Manifold]) -> Result<Manifold, ManifoldError> {
        let out = match solids.first().map_or_else(backend, Manifold::backend) {
            Backend::Rust => {
                Solid::Rust(rust::Solid::union_all(solids.iter().map(|m| match &m.0 {
                    Solid::Rust(s) => s,
                    #[cfg(feature = "manifold-c")]
                    Solid::C(_) => panic!("a union of solids of two backends"),
                })))
            }
            #[cfg(feature = "manifold-c")]
            Backend::C => Solid::C(c::Solid::union_all(solids.iter().map(|m| match &m.0 {
                Solid::C(s) => s,
                Solid::Rust(_) => panic!("a union of solids of two backends"),
            }))),
            #[cfg(not(feature = "manifold-c"))]
            Backend::C => unreachable!("set_backend refuses a backend that is not built in"),
        };
        let out = Manifold(out);
        out.status()?;
        Ok(out)
    }

    /// The enclosed volume.
    pub fn volume(&self) -> f64 {
        on_solid!(&self.0, s => s.volume())
    }

    /// Volume, area, genus, triangle count and bounding box.
    pub fn properties(&self) -> Properties {
        on_solid!(&self.0, s => s.properties())
    }

    /// The solid's surface as a mesh (double precision), with each triangle's original ID.
    pub fn to_mesh(&self) -> MeshOut {
        on_solid!(&self.0, s => s.to_gl()).into_mesh_out()
    }
}
