//! VTU (VTK XML unstructured grid) export, ASCII, for ParaView.

use std::io::Write;
use std::path::Path;

use railnoise_core::c64;

use crate::error::MeshError;
use crate::mesh::Mesh;

/// A field to write, one value per node (point data) or per cell (cell data).
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum Field<'a> {
    /// Real scalar.
    Scalar(&'a [f64]),
    /// Real 3-vector.
    Vector(&'a [[f64; 3]]),
    /// Complex scalar: written as `<name>_re`, `<name>_im`, `<name>_abs`, `<name>_arg` (rad).
    ComplexScalar(&'a [c64]),
    /// Complex 3-vector: written as `<name>_re`, `<name>_im` (vectors), `<name>_abs`
    /// (vector of component magnitudes) and `<name>_arg` (vector of component phases, rad).
    ComplexVector(&'a [[c64; 3]]),
}

impl Field<'_> {
    fn len(&self) -> usize {
        match self {
            Field::Scalar(v) => v.len(),
            Field::Vector(v) => v.len(),
            Field::ComplexScalar(v) => v.len(),
            Field::ComplexVector(v) => v.len(),
        }
    }
}

/// One real array as it goes into the file.
#[derive(Debug, Clone)]
struct Array {
    name: String,
    components: usize,
    data: Vec<f64>,
}

fn expand(name: &str, f: Field<'_>) -> Vec<Array> {
    let arr = |suffix: &str, components: usize, data: Vec<f64>| Array {
        name: format!("{name}{suffix}"),
        components,
        data,
    };
    match f {
        Field::Scalar(v) => vec![arr("", 1, v.to_vec())],
        Field::Vector(v) => vec![arr("", 3, v.iter().flatten().copied().collect())],
        Field::ComplexScalar(v) => vec![
            arr("_re", 1, v.iter().map(|z| z.re).collect()),
            arr("_im", 1, v.iter().map(|z| z.im).collect()),
            arr("_abs", 1, v.iter().map(|z| z.norm()).collect()),
            arr("_arg", 1, v.iter().map(|z| z.arg()).collect()),
        ],
        Field::ComplexVector(v) => {
            let flat: Vec<c64> = v.iter().flatten().copied().collect();
            vec![
                arr("_re", 3, flat.iter().map(|z| z.re).collect()),
                arr("_im", 3, flat.iter().map(|z| z.im).collect()),
                arr("_abs", 3, flat.iter().map(|z| z.norm()).collect()),
                arr("_arg", 3, flat.iter().map(|z| z.arg()).collect()),
            ]
        }
    }
}

/// Writes a [`Mesh`] and its fields as a `.vtu` file (ASCII XML).
///
/// The cells written are the region cells in global order; a cell array
/// `region_id` (the region's id) is always added. Face sets can be written as
/// their own file through [`Mesh::face_set_mesh`].
#[derive(Debug)]
pub struct VtuWriter<'a> {
    mesh: &'a Mesh,
    point_data: Vec<Array>,
    cell_data: Vec<Array>,
}

impl<'a> VtuWriter<'a> {
    /// A writer for `mesh`.
    pub fn new(mesh: &'a Mesh) -> Self {
        VtuWriter {
            mesh,
            point_data: Vec::new(),
            cell_data: Vec::new(),
        }
    }

    /// Add point data (one value per node).
    pub fn point_field(&mut self, name: &str, field: Field<'_>) -> Result<&mut Self, MeshError> {
        check_len(name, field.len(), self.mesh.n_nodes(), "node")?;
        self.point_data.extend(expand(name, field));
        Ok(self)
    }

    /// Add cell data (one value per region cell, in global cell order).
    pub fn cell_field(&mut self, name: &str, field: Field<'_>) -> Result<&mut Self, MeshError> {
        check_len(name, field.len(), self.mesh.n_cells(), "cell")?;
        self.cell_data.extend(expand(name, field));
        Ok(self)
    }

    /// Write to a file.
    pub fn write(&self, path: &Path) -> Result<(), MeshError> {
        let file = std::fs::File::create(path).map_err(|e| MeshError::io(path, e))?;
        let mut w = std::io::BufWriter::new(file);
        self.write_to(&mut w).map_err(|e| MeshError::io(path, e))?;
        w.flush().map_err(|e| MeshError::io(path, e))
    }

    /// Write to any writer.
    pub fn write_to<W: Write>(&self, w: &mut W) -> std::io::Result<()> {
        let m = self.mesh;
        let n_cells = m.n_cells();
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        )?;
        writeln!(w, "<UnstructuredGrid>")?;
        writeln!(
            w,
            "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
            m.n_nodes(),
            n_cells
        )?;
        writeln!(w, "<Points>")?;
        writeln!(
            w,
            "<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">"
        )?;
        for p in &m.nodes {
            writeln!(w, "{} {} {}", p[0], p[1], p[2])?;
        }
        writeln!(w, "</DataArray>\n</Points>")?;
        writeln!(w, "<Cells>")?;
        writeln!(
            w,
            "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
        )?;
        for c in m.cells() {
            let perm = c.cell_type.to_vtk_permutation();
            let mut first = true;
            for i in 0..c.nodes.len() {
                let n = match perm {
                    Some(p) => c.nodes[p[i]],
                    None => c.nodes[i],
                };
                if first {
                    write!(w, "{n}")?;
                    first = false;
                } else {
                    write!(w, " {n}")?;
                }
            }
            writeln!(w)?;
        }
        writeln!(w, "</DataArray>")?;
        writeln!(
            w,
            "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
        )?;
        let mut off = 0usize;
        for c in m.cells() {
            off += c.nodes.len();
            writeln!(w, "{off}")?;
        }
        writeln!(w, "</DataArray>")?;
        writeln!(
            w,
            "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">"
        )?;
        for c in m.cells() {
            writeln!(w, "{}", c.cell_type.vtk_id())?;
        }
        writeln!(w, "</DataArray>\n</Cells>")?;
        if !self.point_data.is_empty() {
            writeln!(w, "<PointData>")?;
            for a in &self.point_data {
                write_array(w, a)?;
            }
            writeln!(w, "</PointData>")?;
        }
        writeln!(w, "<CellData>")?;
        writeln!(
            w,
            "<DataArray type=\"Int32\" Name=\"region_id\" format=\"ascii\">"
        )?;
        for c in m.cells() {
            writeln!(w, "{}", m.regions[c.region].id)?;
        }
        writeln!(w, "</DataArray>")?;
        for a in &self.cell_data {
            write_array(w, a)?;
        }
        writeln!(w, "</CellData>")?;
        writeln!(w, "</Piece>\n</UnstructuredGrid>\n</VTKFile>")?;
        Ok(())
    }
}

fn check_len(name: &str, got: usize, expected: usize, per: &str) -> Result<(), MeshError> {
    if got != expected {
        return Err(MeshError::FieldLength {
            name: name.into(),
            expected,
            got,
            per: per.into(),
        });
    }
    Ok(())
}

fn write_array<W: Write>(w: &mut W, a: &Array) -> std::io::Result<()> {
    writeln!(
        w,
        "<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">",
        xml_escape(&a.name),
        a.components
    )?;
    for row in a.data.chunks(a.components.max(1)) {
        let mut first = true;
        for v in row {
            if first {
                write!(w, "{v}")?;
                first = false;
            } else {
                write!(w, " {v}")?;
            }
        }
        writeln!(w)?;
    }
    writeln!(w, "</DataArray>")
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
