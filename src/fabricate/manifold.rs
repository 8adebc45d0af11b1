//! A small safe wrapper over Manifold's C API (crate `luacad-manifold-sys`, Manifold 3.4).
//!
//! Every C object lives in memory this module allocates with the size the C API reports; the C
//! constructors build into it (placement new), and `Drop` runs the C++ destructor
//! (`manifold_destruct_*`) and frees the memory. The only `unsafe` code of the crate is here.

use crate::fabricate::mesh::TriMesh;
use glam::DVec3;
use luacad_manifold_sys as sys;
use std::alloc::{Layout, alloc, dealloc, handle_alloc_error};
use std::ffi::c_void;
use std::ptr::NonNull;
use thiserror::Error;

/// Manifold's status codes, other than "no error".
#[derive(Debug, Error, Clone, Copy, PartialEq, Eq)]
pub enum ManifoldError {
    #[error("a vertex is not finite")]
    NonFiniteVertex,
    #[error("the mesh is not a closed 2-manifold")]
    NotManifold,
    #[error("a triangle names a vertex out of range")]
    VertexIndexOutOfBounds,
    #[error("vertex properties have the wrong length")]
    PropertiesWrongLength,
    #[error("vertex positions are missing")]
    MissingPositionProperties,
    #[error("merge vectors differ in length")]
    MergeVectorsDifferentLengths,
    #[error("a merge index is out of range")]
    MergeIndexOutOfBounds,
    #[error("a transform has the wrong length")]
    TransformWrongLength,
    #[error("the run index has the wrong length")]
    RunIndexWrongLength,
    #[error("face IDs have the wrong length")]
    FaceIdWrongLength,
    #[error("invalid construction")]
    InvalidConstruction,
    #[error("the result is too large")]
    ResultTooLarge,
    #[error("unknown Manifold status {0}")]
    Unknown(u32),
}

impl ManifoldError {
    fn from_status(status: sys::ManifoldError) -> Result<(), ManifoldError> {
        use ManifoldError::*;
        Err(match status {
            sys::ManifoldError_MANIFOLD_NO_ERROR => return Ok(()),
            sys::ManifoldError_MANIFOLD_NON_FINITE_VERTEX => NonFiniteVertex,
            sys::ManifoldError_MANIFOLD_NOT_MANIFOLD => NotManifold,
            sys::ManifoldError_MANIFOLD_VERTEX_INDEX_OUT_OF_BOUNDS => VertexIndexOutOfBounds,
            sys::ManifoldError_MANIFOLD_PROPERTIES_WRONG_LENGTH => PropertiesWrongLength,
            sys::ManifoldError_MANIFOLD_MISSING_POSITION_PROPERTIES => MissingPositionProperties,
            sys::ManifoldError_MANIFOLD_MERGE_VECTORS_DIFFERENT_LENGTHS => {
                MergeVectorsDifferentLengths
            }
            sys::ManifoldError_MANIFOLD_MERGE_INDEX_OUT_OF_BOUNDS => MergeIndexOutOfBounds,
            sys::ManifoldError_MANIFOLD_TRANSFORM_WRONG_LENGTH => TransformWrongLength,
            sys::ManifoldError_MANIFOLD_RUN_INDEX_WRONG_LENGTH => RunIndexWrongLength,
            sys::ManifoldError_MANIFOLD_FACE_ID_WRONG_LENGTH => FaceIdWrongLength,
            sys::ManifoldError_MANIFOLD_INVALID_CONSTRUCTION => InvalidConstruction,
            sys::ManifoldError_MANIFOLD_RESULT_TOO_LARGE => ResultTooLarge,
            #[allow(clippy::unnecessary_cast)] // the enum's C type differs by platform
            other => Unknown(other as u32),
        })
    }
}

/// Raw storage for one C++ object: `size` bytes, aligned for any C++ scalar.
struct Storage {
    ptr: NonNull<u8>,
    layout: Layout,
}

impl Storage {
    fn new(size: usize) -> Storage {
        let layout = Layout::from_size_align(size.max(1), 16).expect("object size fits a layout");
        // SAFETY: the layout has non-zero size (at least 1 byte).
        let raw = unsafe { alloc(layout) };
        let ptr = NonNull::new(raw).unwrap_or_else(|| handle_alloc_error(layout));
        Storage { ptr, layout }
    }

    fn as_mem(&self) -> *mut c_void {
        self.ptr.as_ptr().cast()
    }
}

impl Drop for Storage {
    fn drop(&mut self) {
        // SAFETY: `ptr` came from `alloc` with exactly this layout and is freed once, here; the
        // owner has already run the C++ destructor of whatever was built in it.
        unsafe { dealloc(self.ptr.as_ptr(), self.layout) }
    }
}

/// An owned Manifold solid.
pub struct Manifold {
    ptr: *mut sys::ManifoldManifold,
    _storage: Storage,
}

// SAFETY: a Manifold owns its C++ object and the storage it lives in, and nothing else refers to
// them; Manifold's C++ solids are values (their shared state is reference-counted atomically)
// with no tie to the thread that built them, so the owner may move to another thread. Not Sync:
// two threads never use one handle at once.
unsafe impl Send for Manifold {}

impl Drop for Manifold {
    fn drop(&mut self) {
        // SAFETY: `ptr` points at a Manifold constructed in `_storage` by a C API constructor
        // and not yet destroyed; the storage itself is freed after this, by its own Drop.
        unsafe { sys::manifold_destruct_manifold(self.ptr) }
    }
}

/// A mesh read back from Manifold: positions, triangles and the original ID of each triangle
/// (the ID of the input solid it came from, carried through booleans).
#[derive(Clone, Debug, Default)]
pub struct MeshOut {
    pub mesh: TriMesh,
    pub original_id: Vec<u32>,
}

/// The properties Manifold reports for a solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Properties {
    pub volume: f64,
    pub surface_area: f64,
    pub genus: i64,
    pub triangles: usize,
    pub min: DVec3,
    pub max: DVec3,
}

impl Manifold {
    /// Builds a solid in fresh storage with one of the C API's constructors.
    ///
    /// # Safety
    /// `build` must construct a Manifold in the memory it is given (as every `manifold_*`
    /// function taking `void* mem` and returning `ManifoldManifold*` does) and return it.
    unsafe fn build(build: impl FnOnce(*mut c_void) -> *mut sys::ManifoldManifold) -> Manifold {
        // SAFETY: the size is a plain query without preconditions.
        let storage = Storage::new(unsafe { sys::manifold_manifold_size() });
        let ptr = build(storage.as_mem());
        Manifold {
            ptr,
            _storage: storage,
        }
    }

    /// The solid bounded by a closed mesh; its triangles get a fresh original ID. Manifold
    /// refuses meshes that are not closed 2-manifolds with a status, turned into an error here.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Manifold, ManifoldError> {
        let mut props: Vec<f64> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        let mut tris: Vec<u64> = mesh
            .triangles
            .iter()
            .flat_map(|t| t.map(u64::from))
            .collect();
        // SAFETY: the size is a plain query without preconditions.
        let mesh_storage = Storage::new(unsafe { sys::manifold_meshgl64_size() });
        // SAFETY: `props` holds n_verts·3 doubles and `tris` n_tris·3 indices, both live for the
        // call (the C side copies them); the MeshGL64 is built into `mesh_storage`.
        let gl = unsafe {
            sys::manifold_meshgl64(
                mesh_storage.as_mem(),
                props.as_mut_ptr(),
                mesh.positions.len(),
                3,
                tris.as_mut_ptr(),
                mesh.triangles.len(),
            )
        };
        // SAFETY: `manifold_of_meshgl64` constructs a Manifold in the given memory from a live
        // MeshGL64, which is destroyed right after (before its storage is freed at scope end).
        let solid = unsafe {
            let solid = Manifold::build(|mem| sys::manifold_of_meshgl64(mem, gl));
            sys::manifold_destruct_meshgl64(gl);
            solid
        };
        solid.status()?;
        Ok(solid)
    }

    /// The solid bounded by a closed mesh whose triangles carry labels: each distinct label gets
    /// its own fresh original ID, so that a boolean result still tells which label each of its
    /// triangles came from. Returns the solid and the (original ID, label) pairs.
    pub fn from_labelled_mesh(
        mesh: &TriMesh,
        labels: &[u32],
    ) -> Result<(Manifold, Vec<(u32, u32)>), ManifoldError> {
        assert_eq!(labels.len(), mesh.triangles.len(), "one label per triangle");
        let mut order: Vec<usize> = (0..mesh.triangles.len()).collect();
        order.sort_by_key(|&t| labels[t]);
        let mut props: Vec<f64> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
        let mut tris: Vec<u64> = order
            .iter()
            .flat_map(|&t| mesh.triangles[t].map(u64::from))
            .collect();
        let mut run_index: Vec<u64> = Vec::new();
        let mut run_labels: Vec<u32> = Vec::new();
        for (k, &t) in order.iter().enumerate() {
            if run_labels.last() != Some(&labels[t]) {
                run_index.push(3 * k as u64);
                run_labels.push(labels[t]);
            }
        }
        run_index.push(tris.len() as u64);
        // SAFETY: a plain call reserving IDs, without preconditions.
        let first = unsafe { sys::manifold_reserve_ids(run_labels.len() as u32) };
        let mut ids: Vec<u32> = (0..run_labels.len() as u32).map(|k| first + k).collect();
        let mut options = sys::ManifoldMeshGL64Options {
            run_indices: run_index.as_mut_ptr(),
            run_indices_length: run_index.len(),
            run_original_ids: ids.as_mut_ptr(),
            run_original_ids_length: ids.len(),
            merge_from_vert: std::ptr::null_mut(),
            merge_to_vert: std::ptr::null_mut(),
            merge_verts_length: 0,
            halfedge_tangents: std::ptr::null_mut(),
        };
        // SAFETY: a plain size query.
        let mesh_storage = Storage::new(unsafe { sys::manifold_meshgl64_size() });
        // SAFETY: every array pointer is valid for the length passed with it and lives across
        // the call (the C side copies them); null pointers mark the options not given.
        let gl = unsafe {
            sys::manifold_meshgl64_w_options(
                mesh_storage.as_mem(),
                props.as_mut_ptr(),
                mesh.positions.len(),
                3,
                tris.as_mut_ptr(),
                mesh.triangles.len(),
                &mut options,
            )
        };
        // SAFETY: as in `from_mesh`: a Manifold built from a live MeshGL64, which is then
        // destroyed before its storage is freed.
        let solid = unsafe {
            let solid = Manifold::build(|mem| sys::manifold_of_meshgl64(mem, gl));
            sys::manifold_destruct_meshgl64(gl);
            solid
        };
        solid.status()?;
        Ok((solid, ids.into_iter().zip(run_labels).collect()))
    }

    /// A sphere of `radius` about `centre`, with `segments` around its equator.
    pub fn sphere(centre: DVec3, radius: f64, segments: u32) -> Manifold {
        // SAFETY: `manifold_sphere` constructs into the given memory; plain values otherwise.
        let ball =
            unsafe { Manifold::build(|mem| sys::manifold_sphere(mem, radius, segments as i32)) };
        ball.translate(centre)
    }

    pub fn translate(&self, by: DVec3) -> Manifold {
        // SAFETY: `self.ptr` is a live Manifold; the result is constructed in new storage.
        unsafe { Manifold::build(|mem| sys::manifold_translate(mem, self.ptr, by.x, by.y, by.z)) }
    }

    /// A copy with a fresh original ID for all its triangles (so a boolean result tells them
    /// apart from every other input's).
    pub fn as_original(&self) -> Manifold {
        // SAFETY: `self.ptr` is a live Manifold; the result is constructed in new storage.
        unsafe { Manifold::build(|mem| sys::manifold_as_original(mem, self.ptr)) }
    }

    /// This solid's original ID, or `None` when it is the product of a boolean or transform.
    pub fn original_id(&self) -> Option<u32> {
        // SAFETY: `self.ptr` is a live Manifold.
        let id = unsafe { sys::manifold_original_id(self.ptr) };
        u32::try_from(id).ok()
    }

    pub fn status(&self) -> Result<(), ManifoldError> {
        // SAFETY: `self.ptr` is a live Manifold.
        ManifoldError::from_status(unsafe { sys::manifold_status(self.ptr) })
    }

    pub fn is_empty(&self) -> bool {
        // SAFETY: `self.ptr` is a live Manifold.
        unsafe { sys::manifold_is_empty(self.ptr) != 0 }
    }

    fn boolean(
        &self,
        other: &Manifold,
        op: sys::ManifoldOpType,
    ) -> Result<Manifold, ManifoldError> {
        // SAFETY: both pointers are live Manifolds; the result is constructed in new storage.
        let out =
            unsafe { Manifold::build(|mem| sys::manifold_boolean(mem, self.ptr, other.ptr, op)) };
        out.status()?;
        Ok(out)
    }

    pub fn union(&self, other: &Manifold) -> Result<Manifold, ManifoldError> {
        self.boolean(other, sys::ManifoldOpType_MANIFOLD_ADD)
    }

    pub fn difference(&self, other: &Manifold) -> Result<Manifold, ManifoldError> {
        self.boolean(other, sys::ManifoldOpType_MANIFOLD_SUBTRACT)
    }

    pub fn intersection(&self, other: &Manifold) -> Result<Manifold, ManifoldError> {
        self.boolean(other, sys::ManifoldOpType_MANIFOLD_INTERSECT)
    }

    /// The union of many solids at once (Manifold's batch boolean, much faster than folding).
    pub fn union_all(solids: &[Manifold]) -> Result<Manifold, ManifoldError> {
        // SAFETY: the size is a plain query without preconditions.
        let storage = Storage::new(unsafe { sys::manifold_manifold_vec_size() });
        // SAFETY: the vector is constructed in `storage` (empty, then filled by push_back, which
        // copies each live Manifold), used for the batch boolean, and destroyed before `storage`
        // is freed at scope end.
        let out = unsafe {
            let vec = sys::manifold_manifold_vec(storage.as_mem(), 0);
            sys::manifold_manifold_vec_reserve(vec, solids.len());
            for s in solids {
                sys::manifold_manifold_vec_push_back(vec, s.ptr);
            }
            let out = Manifold::build(|mem| {
                sys::manifold_batch_boolean(mem, vec, sys::ManifoldOpType_MANIFOLD_ADD)
            });
            sys::manifold_destruct_manifold_vec(vec);
            out
        };
        out.status()?;
        Ok(out)
    }

    pub fn volume(&self) -> f64 {
        // SAFETY: `self.ptr` is a live Manifold.
        unsafe { sys::manifold_volume(self.ptr) }
    }

    pub fn properties(&self) -> Properties {
        // SAFETY: `self.ptr` is a live Manifold; the box is constructed in `storage`, read, and
        // destroyed before the storage is freed.
        unsafe {
            let storage = Storage::new(sys::manifold_box_size());
            let bbox = sys::manifold_bounding_box(storage.as_mem(), self.ptr);
            let (lo, hi) = (sys::manifold_box_min(bbox), sys::manifold_box_max(bbox));
            sys::manifold_destruct_box(bbox);
            Properties {
                volume: sys::manifold_volume(self.ptr),
                surface_area: sys::manifold_surface_area(self.ptr),
                genus: sys::manifold_genus(self.ptr) as i64,
                triangles: sys::manifold_num_tri(self.ptr),
                min: DVec3::new(lo.x, lo.y, lo.z),
                max: DVec3::new(hi.x, hi.y, hi.z),
            }
        }
    }

    /// The solid's surface as a mesh (double precision), with each triangle's original ID.
    pub fn to_mesh(&self) -> MeshOut {
        // SAFETY: `self.ptr` is a live Manifold; the MeshGL64 is constructed in `storage`, each
        // array is copied into a Rust buffer of exactly the length the C API reports, and the
        // mesh is destroyed before its storage is freed.
        unsafe {
            let storage = Storage::new(sys::manifold_meshgl64_size());
            let gl = sys::manifold_get_meshgl64(storage.as_mem(), self.ptr);
            let num_prop = sys::manifold_meshgl64_num_prop(gl).max(3);
            let mut props = vec![0f64; sys::manifold_meshgl64_vert_properties_length(gl)];
            sys::manifold_meshgl64_vert_properties(props.as_mut_ptr().cast(), gl);
            let mut tris = vec![0u64; sys::manifold_meshgl64_tri_length(gl)];
            sys::manifold_meshgl64_tri_verts(tris.as_mut_ptr().cast(), gl);
            let mut runs = vec![0u64; sys::manifold_meshgl64_run_index_length(gl)];
            sys::manifold_meshgl64_run_index(runs.as_mut_ptr().cast(), gl);
            let mut ids = vec![0u32; sys::manifold_meshgl64_run_original_id_length(gl)];
            sys::manifold_meshgl64_run_original_id(ids.as_mut_ptr().cast(), gl);
            let merges = sys::manifold_meshgl64_merge_length(gl);
            let mut merge_from = vec![0u64; merges];
            let mut merge_to = vec![0u64; merges];
            sys::manifold_meshgl64_merge_from_vert(merge_from.as_mut_ptr().cast(), gl);
            sys::manifold_meshgl64_merge_to_vert(merge_to.as_mut_ptr().cast(), gl);
            sys::manifold_destruct_meshgl64(gl);

            let positions = props
                .chunks_exact(num_prop)
                .map(|p| DVec3::new(p[0], p[1], p[2]))
                .collect();
            // Vertices split for properties or at run boundaries are merged back into one.
            let mut to: Vec<u32> = (0..props.len() / num_prop).map(|v| v as u32).collect();
            for (&from, &target) in merge_from.iter().zip(&merge_to) {
                if let Some(slot) = to.get_mut(from as usize) {
                    *slot = target as u32;
                }
            }
            let triangles: Vec<[u32; 3]> = tris
                .chunks_exact(3)
                .map(|t| [to[t[0] as usize], to[t[1] as usize], to[t[2] as usize]])
                .collect();
            let mut original_id = vec![u32::MAX; triangles.len()];
            for (r, &id) in ids.iter().enumerate() {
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
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube_mesh(lo: f64, hi: f64) -> TriMesh {
        TriMesh::cuboid(DVec3::splat(lo), DVec3::splat(hi))
    }

    #[test]
    fn booleans_of_two_cubes() {
        let a = Manifold::from_mesh(&cube_mesh(0.0, 2.0)).unwrap();
        let b = Manifold::from_mesh(&cube_mesh(1.0, 3.0)).unwrap();
        assert!((a.volume() - 8.0).abs() < 1e-9);
        assert!((a.union(&b).unwrap().volume() - 15.0).abs() < 1e-9);
        assert!((a.difference(&b).unwrap().volume() - 7.0).abs() < 1e-9);
        assert!((a.intersection(&b).unwrap().volume() - 1.0).abs() < 1e-9);
        let p = a.properties();
        assert_eq!(p.genus, 0);
        assert!((p.surface_area - 24.0).abs() < 1e-9);
        assert_eq!(p.max, DVec3::splat(2.0));
    }

    #[test]
    fn original_ids_survive_a_union() {
        let a = Manifold::from_mesh(&cube_mesh(0.0, 2.0))
            .unwrap()
            .as_original();
        let b = Manifold::from_mesh(&cube_mesh(1.0, 3.0))
            .unwrap()
            .as_original();
        let (ia, ib) = (a.original_id().unwrap(), b.original_id().unwrap());
        assert_ne!(ia, ib);
        let u = Manifold::union_all(&[a, b]).unwrap();
        assert_eq!(u.original_id(), None);
        let out = u.to_mesh();
        assert!(out.mesh.check().is_closed_manifold());
        let ids: std::collections::BTreeSet<u32> = out.original_id.iter().copied().collect();
        assert_eq!(ids, [ia, ib].into_iter().collect());
        // The triangles of each input bound (with the others') the union; those of a alone
        // include a's three faces at the origin, area 12 minus the overlap-free parts.
        let area_a = out.mesh.submesh(|t| out.original_id[t] == ia).area();
        assert!((area_a - (24.0 - 3.0)).abs() < 1e-9, "{area_a}");
    }

    #[test]
    fn labels_become_original_ids_that_survive_a_difference() {
        let cube = cube_mesh(0.0, 2.0);
        let labels: Vec<u32> = (0..12).map(|t| (t / 2 % 2) as u32 + 7).collect();
        let (a, ids) = Manifold::from_labelled_mesh(&cube, &labels).unwrap();
        assert_eq!(ids.iter().map(|p| p.1).collect::<Vec<_>>(), vec![7, 8]);
        let b = Manifold::from_mesh(&cube_mesh(1.0, 3.0))
            .unwrap()
            .as_original();
        let out = a.difference(&b).unwrap().to_mesh();
        let label = |id: u32| ids.iter().find(|p| p.0 == id).map(|p| p.1);
        let from_a: f64 = out
            .mesh
            .submesh(|t| label(out.original_id[t]).is_some())
            .area();
        assert!((from_a - 21.0).abs() < 1e-9, "{from_a}");
        assert!(
            out.original_id
                .iter()
                .all(|&id| label(id).is_some() || id == b.original_id().unwrap())
        );
    }

    #[test]
    fn open_meshes_are_refused_with_a_status() {
        let mut m = cube_mesh(0.0, 1.0);
        m.triangles.pop();
        assert_eq!(
            Manifold::from_mesh(&m).err(),
            Some(ManifoldError::NotManifold)
        );
        let mut m = cube_mesh(0.0, 1.0);
        m.positions[0].x = f64::NAN;
        assert_eq!(
            Manifold::from_mesh(&m).err(),
            Some(ManifoldError::NonFiniteVertex)
        );
    }

    #[test]
    fn spheres_are_closed_and_round() {
        let s = Manifold::sphere(DVec3::new(1.0, 2.0, 3.0), 2.0, 48);
        let p = s.properties();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 8.0;
        assert!((p.volume - exact).abs() / exact < 0.02, "{}", p.volume);
        assert!((p.min - DVec3::new(-1.0, 0.0, 1.0)).length() < 1e-9);
        assert!(s.to_mesh().mesh.check().is_closed_manifold());
    }
}
