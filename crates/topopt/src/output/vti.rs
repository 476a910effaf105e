//! The density field as VTK ImageData (XML `.vti`, ascii): one cell per element, cell order x
//! fastest, for ParaView; written atomically.

use std::fmt::Write as _;
use std::path::Path;

use medialcad_mesh::atomic::write_atomic;

use crate::grid::Grid;
use crate::TopoptError;

/// Writes the cell fields `(name, values per element in top3d order)` of the grid to `path`.
pub fn write_vti(path: &Path, grid: &Grid, fields: &[(&str, &[f64])]) -> Result<(), TopoptError> {
    let (o, h) = (grid.origin, grid.h);
    let extent = format!("0 {} 0 {} 0 {}", grid.nelx, grid.nely, grid.nelz);
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(s, "<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">");
    let _ = writeln!(
        s,
        "  <ImageData WholeExtent=\"{extent}\" Origin=\"{:e} {:e} {:e}\" Spacing=\"{h:e} {h:e} {h:e}\">",
        o.x, o.y, o.z
    );
    let _ = writeln!(s, "    <Piece Extent=\"{extent}\">");
    let first = fields.first().map_or("", |f| f.0);
    let _ = writeln!(s, "      <CellData Scalars=\"{first}\">");
    for (name, values) in fields {
        let _ = writeln!(s, "        <DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">");
        for iz in 0..grid.nelz {
            for iy in 0..grid.nely {
                let row: Vec<String> = (0..grid.nelx).map(|ix| format!("{}", values[grid.element([ix, iy, iz])])).collect();
                let _ = writeln!(s, "          {}", row.join(" "));
            }
        }
        let _ = writeln!(s, "        </DataArray>");
    }
    let _ = writeln!(s, "      </CellData>");
    let _ = writeln!(s, "    </Piece>");
    let _ = writeln!(s, "  </ImageData>");
    let _ = writeln!(s, "</VTKFile>");
    write_atomic(path, |w| w.write_all(s.as_bytes()))
        .map_err(|source| TopoptError::Write { path: path.to_path_buf(), source })
}
