//! The pure-Rust backend: crate `manifold-rust`, a port of Manifold 3.5.4 (its exact boolean
//! engine, the C++ algorithm down to its symbolic perturbation).

use super::{ManifoldError, MeshGl, Op, Properties};
use glam::DVec3;
use manifold_rust::csg_tree::CsgNode;
use manifold_rust::linalg::Vec3;
use manifold_rust::manifold::Manifold;
use manifold_rust::types::{Error, MeshGL64, OpType};

/// A `manifold-rust` solid.
pub(super) struct Solid(Manifold);

/// "No normals": Manifold's normal-property index that asks for positions only.
const NO_NORMALS: i32 = -1;

impl Solid {
    pub(super) fn from_gl(gl: &MeshGl) -> Solid {
        let mesh = MeshGL64 {
            num_prop: gl.num_prop as u64,
            vert_properties: gl.vert_properties.clone(),
            tri_verts: gl.tri_verts.clone(),
            run_index: gl.run_index.clone(),
            run_original_id: gl.run_original_id.clone(),
            merge_from_vert: gl.merge_from_vert.clone(),
            merge_to_vert: gl.merge_to_vert.clone(),
            ..MeshGL64::default()
        };
        Solid(Manifold::from_mesh_gl64(&mesh))
    }

    pub(super) fn reserve_ids(n: u32) -> u32 {
        Manifold::reserve_ids(n)
    }

    pub(super) fn sphere(radius: f64, segments: u32) -> Solid {
        Solid(Manifold::sphere(radius, segments as i32))
    }

    pub(super) fn translate(&self, by: DVec3) -> Solid {
        Solid(self.0.translate(Vec3::new(by.x, by.y, by.z)))
    }

    pub(super) fn as_original(&self) -> Solid {
        Solid(self.0.as_original())
    }

    pub(super) fn original_id(&self) -> i64 {
        i64::from(self.0.original_id())
    }

    pub(super) fn status(&self) -> Result<(), ManifoldError> {
        use ManifoldError::*;
        Err(match self.0.status() {
            Error::NoError => return Ok(()),
            Error::NonFiniteVertex => NonFiniteVertex,
            Error::NotManifold => NotManifold,
            Error::VertexOutOfBounds => VertexIndexOutOfBounds,
            Error::PropertiesWrongLength => PropertiesWrongLength,
            Error::MissingPositionProperties => MissingPositionProperties,
            Error::MergeVectorsDifferentLengths => MergeVectorsDifferentLengths,
            Error::MergeIndexOutOfBounds => MergeIndexOutOfBounds,
            Error::TransformWrongLength => TransformWrongLength,
            Error::RunIndexWrongLength => RunIndexWrongLength,
            Error::FaceIdWrongLength => FaceIdWrongLength,
            Error::InvalidConstruction => InvalidConstruction,
            Error::ResultTooLarge => ResultTooLarge,
            other => Unknown(other as u32),
        })
    }

    pub(super) fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    pub(super) fn boolean(&self, other: &Solid, op: Op) -> Solid {
        Solid(match op {
            Op::Union => self.0.union(&other.0),
            Op::Difference => self.0.difference(&other.0),
            Op::Intersection => self.0.intersection(&other.0),
        })
    }

    /// The union as Manifold's CSG tree evaluates an n-ary sum: solids whose boxes do not meet
    /// are composed without a boolean, the rest unioned smallest first (the C++ BatchBoolean).
    pub(super) fn union_all<'a>(solids: impl Iterator<Item = &'a Solid>) -> Solid {
        let leaves: Vec<CsgNode> = solids
            .map(|s| CsgNode::leaf(s.0.as_impl().clone()))
            .collect();
        if leaves.is_empty() {
            return Solid(Manifold::empty());
        }
        Solid(Manifold::from_impl(
            CsgNode::op_n(OpType::Add, leaves).evaluate(),
        ))
    }

    pub(super) fn volume(&self) -> f64 {
        self.0.volume()
    }

    pub(super) fn properties(&self) -> Properties {
        let bbox = self.0.bounding_box();
        Properties {
            volume: self.0.volume(),
            surface_area: self.0.surface_area(),
            genus: i64::from(self.0.genus()),
            triangles: self.0.num_tri(),
            min: DVec3::new(bbox.min.x, bbox.min.y, bbox.min.z),
            max: DVec3::new(bbox.max.x, bbox.max.y, bbox.max.z),
        }
    }

    pub(super) fn to_gl(&self) -> MeshGl {
        let gl = self.0.get_mesh_gl64(NO_NORMALS);
        MeshGl {
            num_prop: gl.num_prop as usize,
            vert_properties: gl.vert_properties,
            tri_verts: gl.tri_verts,
            run_index: gl.run_index,
            run_original_id: gl.run_original_id,
            merge_from_vert: gl.merge_from_vert,
            merge_to_vert: gl.merge_to_vert,
        }
    }
}
