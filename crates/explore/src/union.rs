//! Mesh union of the reconstruction and its non-design bodies (paper section 3.4.1: one solid
//! for FE), by `manifold-rust`, the pure-Rust port of E. Lalish's Manifold library (Booleans by
//! symbolic perturbation that guarantee a closed 2-manifold result).
//!
//! Why this crate: no other dependency does Booleans. Of the two pure-Rust candidates on
//! crates.io, manifold-rust 0.19.6 (Apache-2.0) and boolmesh 0.2.2 (MPL-2.0), both gave the
//! exact inclusion-exclusion identity V(a ∪ b) = V(a) + V(b) - V(a ∩ b) (relative error below
//! 1e-14) on our meshes: the plate's 72k-triangle limit surface with a wall slab (overlapping
//! and exactly coplanar) and with a copy of itself shifted by 1e-9 and 0.3 mm, the raw
//! marching-cubes cantilever with a coplanar slab and with itself shifted by a voxel.
//! manifold-rust was 25 to 35 % faster on each case (union plus intersection of the 72k plate
//! and its shifted copy 3.3 s against 5.0 s, load average 6), builds with our minimum Rust
//! version (boolmesh needs 1.88) and does not pull a second glam; its result is deterministic.

use manifold_rust::manifold::Manifold;
use manifold_rust::types::{Error, MeshGL64, OpType};
use medialcad_mesh::TriMesh;

use crate::ExploreError;

/// The union of closed, outward, manifold surfaces (named for the error message) as one closed
/// 2-manifold triangle mesh, welded and checked ([`crate::pipeline::checked_surface`]): a part
/// that intersects itself gives a union that is not manifold once welded, which is an error.
pub fn union_all(parts: &[(&str, &TriMesh)]) -> Result<TriMesh, ExploreError> {
    let solids = parts
        .iter()
        .map(|(name, mesh)| {
            let solid = Manifold::from_mesh_gl64(&to_gl(mesh));
            match solid.status() {
                Error::NoError => Ok(solid),
                status => Err(ExploreError::Input(format!("union: '{name}' is not a closed manifold solid ({status:?})"))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let union = Manifold::batch_boolean(&solids, OpType::Add);
    if union.status() != Error::NoError {
        return Err(ExploreError::Input(format!("union failed: {:?}", union.status())));
    }
    let names: Vec<&str> = parts.iter().map(|(name, _)| *name).collect();
    let (welded, _) = crate::pipeline::checked_surface(&from_gl(&union.get_mesh_gl64(-1)), &medialcad_mesh::check::RepairOptions::default())
        .map_err(|e| ExploreError::Input(format!("union of {}: {e} (does one of the parts intersect itself?)", names.join(", "))))?;
    Ok(welded)
}

fn to_gl(mesh: &TriMesh) -> MeshGL64 {
    let mut gl = MeshGL64 { num_prop: 3, ..Default::default() };
    gl.vert_properties = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
    gl.tri_verts = mesh.triangles.iter().flat_map(|t| t.map(u64::from)).collect();
    gl.merge();
    gl
}

fn from_gl(gl: &MeshGL64) -> TriMesh {
    let stride = gl.num_prop as usize;
    let positions = gl.vert_properties.chunks(stride).map(|p| glam::DVec3::new(p[0], p[1], p[2])).collect();
    let triangles = gl.tri_verts.chunks(3).map(|t| [t[0] as u32, t[1] as u32, t[2] as u32]).collect();
    TriMesh::new(positions, triangles)
}
