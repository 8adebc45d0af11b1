//! A decorated surface built from a map's group alone: every flag a hexagon of six mesh triangles
//! around its centre, with the map's edges along the flags' c-sides. It is the map by construction,
//! so it is the reference input for the checks (and for any consumer of decorated surfaces).

use super::SurfaceCells;
use crate::group::Group;

const A: u8 = 0;
const B: u8 = 1;
const C: u8 = 2;

/// The reference surface of a map's flag group (positions are not meaningful).
pub fn reference_surface(group: &Group) -> SurfaceCells {
    let n = group.order();
    let faces = group.generator_cosets(&[A, B]);
    let vertices = group.generator_cosets(&[B, C]);
    let edges = group.generator_cosets(&[C, A]);
    // Mesh vertices: face centres, map vertices, edge midpoints, then one per flag side, then
    // one per flag centre.
    let face_base = 0;
    let vertex_base = faces.classes;
    let edge_base = vertex_base + vertices.classes;
    let side_base = edge_base + edges.classes;
    let mut side_id = vec![[u32::MAX; 3]; n];
    let mut next = side_base as u32;
    for g in 0..n {
        for s in [A, B, C] {
            if side_id[g][s as usize] == u32::MAX {
                let h = group.right(g as u32, s) as usize;
                side_id[g][s as usize] = next;
                side_id[h][s as usize] = next;
                next += 1;
            }
        }
    }
    let centre_base = next as usize;
    let mut cells = SurfaceCells {
        vertex_count: centre_base + n,
        ..Default::default()
    };
    for (g, &[ma, mb, mc]) in side_id.iter().enumerate() {
        let m = (face_base + faces.class_of[g] as usize) as u32;
        let v = (vertex_base + vertices.class_of[g] as usize) as u32;
        let o = (edge_base + edges.class_of[g] as usize) as u32;
        let x = (centre_base + g) as u32;
        // The flag's boundary M → (side b) → N → (side c) → O → (side a) → M.
        let ring = [m, mb, v, mc, o, ma];
        let even = group.length(g as u32).is_multiple_of(2);
        for i in 0..6 {
            let (p, q) = (ring[i], ring[(i + 1) % 6]);
            cells
                .triangles
                .push(if even { [x, p, q] } else { [x, q, p] });
            cells.triangle_face.push(Some(faces.class_of[g]));
        }
    }
    let mut done = vec![false; edges.classes];
    for g in 0..n as u32 {
        let e = edges.class_of[g as usize] as usize;
        if done[e] {
            continue;
        }
        done[e] = true;
        let ga = group.right(g, A);
        let o = (edge_base + e) as u32;
        cells.edges.push(vec![
            (vertex_base + vertices.class_of[g as usize] as usize) as u32,
            side_id[g as usize][C as usize],
            o,
            side_id[ga as usize][C as usize],
            (vertex_base + vertices.class_of[ga as usize] as usize) as u32,
        ]);
    }
    cells
}
