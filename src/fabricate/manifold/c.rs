//! The C backend: Manifold's own C API (crate `luacad-manifold-sys`, Manifold 3.4), built with
//! the cargo feature `manifold-c`.
//!
//! Every C object lives in memory this module allocates with the size the C API reports; the C
//! constructors build into it (placement new), and `Drop` runs the C++ destructor
//! (`manifold_destruct_*`) and frees the memory. The crate's only `unsafe` code is here.

use super::{ManifoldError, MeshGl, Op, Properties};
use glam::DVec3;
use luacad_manifold_sys as sys;
use std::alloc::{Layout, alloc, dealloc, handle_alloc_error};
use std::ffi::c_void;
use std::ptr::NonNull;

/// Manifold's C status as this wrapper's error.
fn from_status(status: sys::ManifoldError) -> Result<(), ManifoldError> {
    use ManifoldError::*;
    Err(match status {
        sys::ManifoldError_MANIFOLD_NO_ERROR => return Ok(()),
        sys::ManifoldError_MANIFOLD_NON_FINITE_VERTEX => NonFiniteVertex,
        sys::ManifoldError_MANIFOLD_NOT_MANIFOLD => NotManifold,
        sys::ManifoldError_MANIFOLD_VERTEX_INDEX_OUT_OF_BOUNDS => VertexIndexOutOfBounds,
        sys::ManifoldError_MANIFOLD_PROPERTIES_WRONG_LENGTH => PropertiesWrongLength,
        sys::ManifoldError_MANIFOLD_MISSING_POSITION_PROPERTIES => MissingPositionProperties,
        sys::ManifoldError_MANIFOLD_MERGE_VECTORS_DIFFERENT_LENGTHS => MergeVectorsDifferentLengths,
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

/// An owned solid of Manifold's C API.
pub(super) struct Solid {
    ptr: *mut sys::ManifoldManifold,
    _storage: Storage,
}

// SAFETY: a Manifold owns its C++ object and the storage it lives in, and nothing else refers to
// them; Manifold's C++ solids are values (their shared state is reference-counted atomically)
// with no tie to the thread that built them, so the owner may move to another thread. Not Sync:
// two threads never use one handle at once.
unsafe impl Send for Solid {}

impl Drop for Solid {
    fn drop(&mut self) {
        // SAFETY: `ptr` points at a Manifold constructed in `_storage` by a C API constructor
        // and not yet destroyed; the storage itself is freed after this, by its own Drop.
        unsafe { sys::manifold_destruct_manifold(self.ptr) }
    }
}

impl Solid {
    /// Builds a solid in fresh storage with one of the C API's constructors.
    ///
    /// # Safety
    /// `build` must construct a Manifold in the memory it is given (as every `manifold_*`
    /// function taking `void* mem` and returning `ManifoldManifold*` does) and return it.
    unsafe fn build(build: impl FnOnce(*mut c_void) -> *mut sys::ManifoldManifold) -> Solid {
        // SAFETY: the size is a plain query without preconditions.
        let storage = Storage::new(unsafe { sys::manifold_manifold_size() });
        let ptr = build(storage.as_mem());
        Solid {
            ptr,
            _storage: storage,
        }
    }

    pub(super) fn from_gl(gl: &MeshGl) -> Solid {
        let mut props = gl.vert_properties.clone();
        let mut tris = gl.tri_verts.clone();
        let (n_verts, n_tris) = (props.len() / gl.num_prop, tris.len() / 3);
        // SAFETY: the size is a plain query without preconditions.
        let mesh_storage = Storage::new(unsafe { sys::manifold_meshgl64_size() });
        let gl_ptr = if gl.run_index.is_empty() {
            // SAFETY: `props` holds n_verts·num_prop doubles and `tris` n_tris·3 indices, both
            // live for the call (the C side copies them); the MeshGL64 is built into
            // `mesh_storage`.
            unsafe {
                sys::manifold_meshgl64(
                    mesh_storage.as_mem(),
                    props.as_mut_ptr(),
                    n_verts,
                    gl.num_prop,
                    tris.as_mut_ptr(),
                    n_tris,
                )
            }
        } else {
            let mut run_index = gl.run_index.clone();
            let mut ids = gl.run_original_id.clone();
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
            // SAFETY: every array pointer is valid for the length passed with it and lives
            // across the call (the C side copies them); null pointers mark the options not
            // given.
            unsafe {
                sys::manifold_meshgl64_w_options(
                    mesh_storage.as_mem(),
                    props.as_mut_ptr(),
                    n_verts,
                    gl.num_prop,
                    tris.as_mut_ptr(),
                    n_tris,
                    &mut options,
                )
            }
        };
        // SAFETY: `manifold_of_meshgl64` constructs a Manifold in the given memory from a live
        // MeshGL64, which is destroyed right after (before its storage is freed at scope end).
        unsafe {
            let solid = Solid::build(|mem| sys::manifold_of_meshgl64(mem, gl_ptr));
            sys::manifold_destruct_meshgl64(gl_ptr);
            solid
        }
    }

    pub(super) fn reserve_ids(n: u32) -> u32 {
        // SAFETY: a plain call reserving IDs, without preconditions.
        unsafe { sys::manifold_reserve_ids(n) }
    }

    pub(super) fn sphere(radius: f64, segments: u32) -> Solid {
        // SAFETY: `manifold_sphere` constructs into the given memory; plain values otherwise.
        unsafe { Solid::build(|mem| sys::manifold_sphere(mem, radius, segments as i32)) }
    }

    pub(super) fn translate(&self, by: DVec3) -> Solid {
        // SAFETY: `self.ptr` is a live Manifold; the result is constructed in new storage.
        unsafe { Solid::build(|mem| sys::manifold_translate(mem, self.ptr, by.x, by.y, by.z)) }
    }

    pub(super) fn as_original(&self) -> Solid {
        // SAFETY: `self.ptr` is a live Manifold; the result is constructed in new storage.
        unsafe { Solid::build(|mem| sys::manifold_as_original(mem, self.ptr)) }
    }

    pub(super) fn original_id(&self) -> i64 {
        // SAFETY: `self.ptr` is a live Manifold.
        i64::from(unsafe { sys::manifold_original_id(self.ptr) })
    }

    pub(super) fn status(&self) -> Result<(), ManifoldError> {
        // SAFETY: `self.ptr` is a live Manifold.
        from_status(unsafe { sys::manifold_status(self.ptr) })
    }

    pub(super) fn is_empty(&self) -> bool {
        // SAFETY: `self.ptr` is a live Manifold.
        unsafe { sys::manifold_is_empty(self.ptr) != 0 }
    }

    pub(super) fn boolean(&self, other: &Solid, op: Op) -> Solid {
        let op = match op {
            Op::Union => sys::ManifoldOpType_MANIFOLD_ADD,
            Op::Difference => sys::ManifoldOpType_MANIFOLD_SUBTRACT,
            Op::Intersection => sys::ManifoldOpType_MANIFOLD_INTERSECT,
        };
        // SAFETY: both pointers are live Manifolds; the result is constructed in new storage.
        unsafe { Solid::build(|mem| sys::manifold_boolean(mem, self.ptr, other.ptr, op)) }
    }

    /// Manifold's batch boolean over all the solids.
    pub(super) fn union_all<'a>(solids: impl Iterator<Item = &'a Solid>) -> Solid {
        let solids: Vec<&Solid> = solids.collect();
        // SAFETY: the size is a plain query without preconditions.
        let storage = Storage::new(unsafe { sys::manifold_manifold_vec_size() });
        // SAFETY: the vector is constructed in `storage` (empty, then filled by push_back, which
        // copies each live Manifold), used for the batch boolean, and destroyed before `storage`
        // is freed at scope end.
        unsafe {
            let vec = sys::manifold_manifold_vec(storage.as_mem(), 0);
            sys::manifold_manifold_vec_reserve(vec, solids.len());
            for s in solids {
                sys::manifold_manifold_vec_push_back(vec, s.ptr);
            }
            let out = Solid::build(|mem| {
                sys::manifold_batch_boolean(mem, vec, sys::ManifoldOpType_MANIFOLD_ADD)
            });
            sys::manifold_destruct_manifold_vec(vec);
            out
        }
    }

    pub(super) fn volume(&self) -> f64 {
        // SAFETY: `self.ptr` is a live Manifold.
        unsafe { sys::manifold_volume(self.ptr) }
    }

    pub(super) fn properties(&self) -> Properties {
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

    pub(super) fn to_gl(&self) -> MeshGl {
        // SAFETY: `self.ptr` is a live Manifold; the MeshGL64 is constructed in `storage`, each
        // array is copied into a Rust buffer of exactly the length the C API reports, and the
        // mesh is destroyed before its storage is freed.
        unsafe {
            let storage = Storage::new(sys::manifold_meshgl64_size());
            let gl = sys::manifold_get_meshgl64(storage.as_mem(), self.ptr);
            let num_prop = sys::manifold_meshgl64_num_prop(gl);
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
            MeshGl {
                num_prop: num_prop as usize,
                vert_properties: props,
                tri_verts: tris,
                run_index: runs,
                run_original_id: ids,
                merge_from_vert: merge_from,
                merge_to_vert: merge_to,
            }
        }
    }
}
