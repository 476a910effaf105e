//! Trilinear Hex8 element stiffness of an axis-aligned cube (the element of Liu & Tovar 2014,
//! top3d), integrated with 2x2x2 Gauss quadrature: K_e = sum_q w_q det J B^T D B.

use medialcad_fem::Material;

use crate::TopoptError;

/// Corner offsets (in element units) of the Hex8 nodes in local order: the bottom face z = 0
/// counter-clockwise seen from +z, then the top face z = 1 (the marching-cubes corner order).
pub use medialcad_mesh::contour::CORNERS;

/// The 24 x 24 stiffness of a unit cube with E = 1 (dofs 3 a + {x, y, z} of local node a, as in
/// top3d's `lk_H8`); the element of edge h and modulus E has stiffness E h times this matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Hex8Stiffness(pub [[f64; 24]; 24]);

impl Hex8Stiffness {
    /// Integrates the unit-cube stiffness for Poisson's ratio `nu` (-1 < nu < 0.5) with the
    /// 2x2x2 Gauss rule, exact for the trilinear element on a cube.
    pub fn unit_cube(nu: f64) -> Result<Hex8Stiffness, TopoptError> {
        let d = Material::new(1.0, nu)?.d_matrix();
        let g = 0.5 / 3f64.sqrt();
        let points = [0.5 - g, 0.5 + g];
        let mut k = [[0.0; 24]; 24];
        for &x in &points {
            for &y in &points {
                for &z in &points {
                    let b = strain_displacement([x, y, z]);
                    let db: Vec<[f64; 24]> =
                        (0..6).map(|r| std::array::from_fn(|c| (0..6).map(|s| d[r][s] * b[s][c]).sum())).collect();
                    for (i, row) in k.iter_mut().enumerate() {
                        for (j, kij) in row.iter_mut().enumerate() {
                            // Weight 1/8 per point on the unit cube (det J = 1).
                            *kij += 0.125 * (0..6).map(|r| b[r][i] * db[r][j]).sum::<f64>();
                        }
                    }
                }
            }
        }
        Ok(Hex8Stiffness(k))
    }
}

/// Gradients of the trilinear shape functions N_a = prod_k (c_k p_k + (1 - c_k)(1 - p_k)) at the
/// point `p` of the unit cube.
pub fn shape_gradients(p: [f64; 3]) -> [[f64; 3]; 8] {
    std::array::from_fn(|a| {
        let f: [f64; 3] = std::array::from_fn(|k| if CORNERS[a][k] == 1 { p[k] } else { 1.0 - p[k] });
        let s: [f64; 3] = std::array::from_fn(|k| if CORNERS[a][k] == 1 { 1.0 } else { -1.0 });
        [s[0] * f[1] * f[2], f[0] * s[1] * f[2], f[0] * f[1] * s[2]]
    })
}

/// The 6 x 24 strain-displacement matrix B at `p` in Voigt order xx, yy, zz, yz, xz, xy with
/// engineering shear strains (the order of `Material::d_matrix`).
fn strain_displacement(p: [f64; 3]) -> [[f64; 24]; 6] {
    let grads = shape_gradients(p);
    let mut b = [[0.0; 24]; 6];
    for (a, g) in grads.iter().enumerate() {
        let c = 3 * a;
        b[0][c] = g[0];
        b[1][c + 1] = g[1];
        b[2][c + 2] = g[2];
        b[3][c + 1] = g[2];
        b[3][c + 2] = g[1];
        b[4][c] = g[2];
        b[4][c + 2] = g[0];
        b[5][c] = g[1];
        b[5][c + 1] = g[0];
    }
    b
}
