//! VTK XML files that ParaView opens: an `UnstructuredGrid` (.vtu) of the model's hexahedra and
//! beams with point and cell data, and a collection (.pvd) that opens several of them (the modes,
//! the time steps) as one sequence.
//!
//! ASCII format (VTK file format version 0.1), `Float64` values in Rust's round-trip notation,
//! `Int64` connectivity and offsets, `UInt8` cell types. ParaView's ASCII reader cannot read NaN
//! or infinity (paraview/paraview#19042), so a non-finite value is written as 0 and counted in
//! an XML comment at the top of the file; so are arrays of the wrong length (padded with zeros or
//! cut) and cells naming a point that does not exist (left out, with their cell values).

use std::fmt::Write;

use super::csv::push_number;
use super::svg::escape;

/// VTK's cell type number of a two-node line (`VTK_LINE`).
pub const VTK_LINE: u8 = 3;
/// VTK's cell type number of an eight-node hexahedron (`VTK_HEXAHEDRON`).
pub const VTK_HEXAHEDRON: u8 = 12;

/// The corner offsets (0 or 1 along x, y, z) of `VTK_HEXAHEDRON`'s eight points in VTK's order
/// (VTK User's Guide, "Linear cell types"): the bottom quad counter-clockwise seen from above,
/// then the top quad above it.
const VTK_HEXAHEDRON_CORNERS: [[usize; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [1, 1, 0],
    [0, 1, 0],
    [0, 0, 1],
    [1, 0, 1],
    [1, 1, 1],
    [0, 1, 1],
];

/// A mesh to write: points (m) and the cells between them, hexahedra first, then lines.
#[derive(Clone, Copy, Debug)]
pub struct VtuMesh<'a> {
    /// Point positions, m.
    pub points: &'a [[f64; 3]],
    /// Solids, corners in `fem::mesh::hex_corners` order.
    pub hexes: &'a [[usize; 8]],
    /// Beams: rails, sleepers.
    pub lines: &'a [[usize; 2]],
}

/// For each of VTK's hexahedron corners, the position of the same corner in
/// `fem::mesh::hex_corners` order. The two orders agree today (so this is the identity, pinned by
/// a test); computing it keeps the files right if ours ever changes.
fn hex_permutation() -> [usize; 8] {
    let ours = crate::fem::mesh::hex_corners(|a, b, c| [a, b, c]);
    VTK_HEXAHEDRON_CORNERS.map(|corner| ours.iter().position(|&c| c == corner).unwrap_or(0))
}

/// What was written differently from what was given, reported in a comment in the file.
#[derive(Default)]
struct Repairs {
    non_finite: usize,
    notes: Vec<String>,
}

impl Repairs {
    fn number(&mut self, text: &mut String, value: f64) {
        if value.is_finite() {
            push_number(text, value);
        } else {
            self.non_finite += 1;
            text.push('0');
        }
    }
}

/// The text of a .vtu file of `mesh` with data at its points (vectors such as a mode shape in m,
/// and scalars) and at its cells (scalars, one per hexahedron then one per line, in the order of
/// `mesh`). The first array of each kind is the active one (`Vectors=`, `Scalars=`) that ParaView
/// colours by. Array names are taken as given (with units, e.g. `displacement_m`); an empty one
/// becomes `array_<n>`.
pub fn unstructured_grid(
    mesh: &VtuMesh,
    point_vectors: &[(&str, &[[f64; 3]])],
    point_scalars: &[(&str, &[f64])],
    cell_scalars: &[(&str, &[f64])],
) -> String {
    let point_count = mesh.points.len();
    let mut repairs = Repairs::default();
    let cells = existing_cells(mesh, &mut repairs);
    let all_cells = mesh.hexes.len() + mesh.lines.len();

    let mut body = String::with_capacity(64 * (point_count + cells.len()) + 1024);
    let _ = writeln!(body, r#"  <UnstructuredGrid>"#);
    let _ = writeln!(
        body,
        r#"    <Piece NumberOfPoints="{point_count}" NumberOfCells="{}">"#,
        cells.len()
    );
    if !point_vectors.is_empty() || !point_scalars.is_empty() {
        point_data(&mut body, point_count, point_vectors, point_scalars, &mut repairs);
    }
    if !cell_scalars.is_empty() {
        cell_data(&mut body, &cells, all_cells, cell_scalars, &mut repairs);
    }
    points(&mut body, mesh, &mut repairs);
    cell_arrays(&mut body, &cells, &mut repairs);
    let _ = writeln!(body, "    </Piece>");
    let _ = writeln!(body, "  </UnstructuredGrid>");
    let _ = writeln!(body, "</VTKFile>");

    let mut text = String::with_capacity(body.len() + 256);
    let _ = writeln!(text, r#"<?xml version="1.0"?>"#);
    if repairs.non_finite > 0 {
        repairs
            .notes
            .push(format!("{} non-finite values written as 0", repairs.non_finite));
    }
    for note in &repairs.notes {
        // "--" may not appear inside an XML comment.
        let _ = writeln!(text, "<!-- hst: {} -->", note.replace('-', "\u{2010}"));
    }
    let _ = writeln!(
        text,
        r#"<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">"#
    );
    text.push_str(&body);
    text
}

/// A cell to write: its index in mesh order (hexahedra, then lines), its points in VTK's order,
/// and its VTK type.
type Cell = (usize, Vec<usize>, u8);

/// The cells of `mesh` that name only existing points, hexahedra first; the others are left out
/// and counted in `repairs`.
fn existing_cells(mesh: &VtuMesh, repairs: &mut Repairs) -> Vec<Cell> {
    let point_count = mesh.points.len();
    let exists = |node: &usize| *node < point_count;
    let permutation = hex_permutation();
    let hexes = mesh
        .hexes
        .iter()
        .map(|hex| (permutation.map(|k| hex[k]).to_vec(), VTK_HEXAHEDRON));
    let lines = mesh.lines.iter().map(|line| (line.to_vec(), VTK_LINE));
    let all_cells = mesh.hexes.len() + mesh.lines.len();
    let cells: Vec<Cell> = hexes
        .chain(lines)
        .enumerate()
        .filter(|(_, (nodes, _))| nodes.iter().all(exists))
        .map(|(index, (nodes, kind))| (index, nodes, kind))
        .collect();
    if cells.len() < all_cells {
        repairs.notes.push(format!(
            "{} cells naming a point that does not exist left out",
            all_cells - cells.len()
        ));
    }
    cells
}

/// The name of data array `index` of its kind: `name` escaped for XML, or `array_<index>` if it is
/// empty.
fn array_name(name: &str, index: usize) -> String {
    if name.is_empty() {
        format!("array_{index}")
    } else {
        escape(name)
    }
}

/// The `PointData` element: the vectors, then the scalars, each padded with zeros or cut to
/// `point_count` values (counted in `repairs`).
fn point_data(
    body: &mut String,
    point_count: usize,
    point_vectors: &[(&str, &[[f64; 3]])],
    point_scalars: &[(&str, &[f64])],
    repairs: &mut Repairs,
) {
    let name_of = array_name;
    let mut active = String::new();
    if let Some((name, _)) = point_vectors.first() {
        let _ = write!(active, r#" Vectors="{}""#, name_of(name, 0));
    }
    if let Some((name, _)) = point_scalars.first() {
        let _ = write!(active, r#" Scalars="{}""#, name_of(name, point_vectors.len()));
    }
    let _ = writeln!(body, "      <PointData{active}>");
    for (index, (name, values)) in point_vectors.iter().enumerate() {
        let name = name_of(name, index);
        if values.len() != point_count {
            repairs.notes.push(format!(
                "point vectors {name}: {} for {point_count} points",
                values.len()
            ));
        }
        open_array(body, "Float64", &name, 3);
        for point in 0..point_count {
            let value = values.get(point).copied().unwrap_or([0.0; 3]);
            body.push_str("          ");
            for (k, component) in value.into_iter().enumerate() {
                if k > 0 {
                    body.push(' ');
                }
                repairs.number(body, component);
            }
            body.push('\n');
        }
        close_array(body);
    }
    for (index, (name, values)) in point_scalars.iter().enumerate() {
        let name = name_of(name, point_vectors.len() + index);
        if values.len() != point_count {
            repairs.notes.push(format!(
                "point scalars {name}: {} for {point_count} points",
                values.len()
            ));
        }
        open_array(body, "Float64", &name, 1);
        let values = (0..point_count).map(|point| values.get(point).copied().unwrap_or(0.0));
        write_rows(body, values, repairs);
        close_array(body);
    }
    let _ = writeln!(body, "      </PointData>");
}

/// The `CellData` element: each array's value of every cell written, padded with zeros or cut to
/// `all_cells` values given (counted in `repairs`).
fn cell_data(
    body: &mut String,
    cells: &[Cell],
    all_cells: usize,
    cell_scalars: &[(&str, &[f64])],
    repairs: &mut Repairs,
) {
    let name_of = array_name;
    let _ = writeln!(body, r#"      <CellData Scalars="{}">"#, name_of(cell_scalars[0].0, 0));
    for (index, (name, values)) in cell_scalars.iter().enumerate() {
        let name = name_of(name, index);
        if values.len() != all_cells {
            repairs
                .notes
                .push(format!("cell scalars {name}: {} for {all_cells} cells", values.len()));
        }
        open_array(body, "Float64", &name, 1);
        let values = cells
            .iter()
            .map(|(cell, _, _)| values.get(*cell).copied().unwrap_or(0.0));
        write_rows(body, values, repairs);
        close_array(body);
    }
    let _ = writeln!(body, "      </CellData>");
}

/// The `Points` element: the positions, m.
fn points(body: &mut String, mesh: &VtuMesh, repairs: &mut Repairs) {
    let _ = writeln!(body, "      <Points>");
    open_array(body, "Float64", "", 3);
    for point in mesh.points {
        body.push_str("          ");
        for (k, &component) in point.iter().enumerate() {
            if k > 0 {
                body.push(' ');
            }
            repairs.number(body, component);
        }
        body.push('\n');
    }
    close_array(body);
    let _ = writeln!(body, "      </Points>");
}

/// The `Cells` element: connectivity, offsets and types.
fn cell_arrays(body: &mut String, cells: &[Cell], repairs: &mut Repairs) {
    let _ = writeln!(body, "      <Cells>");
    open_array(body, "Int64", "connectivity", 1);
    for (_, nodes, _) in cells {
        body.push_str("          ");
        for (k, node) in nodes.iter().enumerate() {
            if k > 0 {
                body.push(' ');
            }
            let _ = write!(body, "{node}");
        }
        body.push('\n');
    }
    close_array(body);
    open_array(body, "Int64", "offsets", 1);
    let offsets = cells.iter().scan(0, |end, (_, nodes, _)| {
        *end += nodes.len();
        Some(*end as f64)
    });
    write_rows(body, offsets, repairs);
    close_array(body);
    open_array(body, "UInt8", "types", 1);
    write_rows(body, cells.iter().map(|(_, _, kind)| f64::from(*kind)), repairs);
    close_array(body);
    let _ = writeln!(body, "      </Cells>");
}

fn open_array(text: &mut String, kind: &str, name: &str, components: usize) {
    let name = if name.is_empty() {
        String::new()
    } else {
        format!(r#" Name="{name}""#)
    };
    let _ = writeln!(
        text,
        r#"        <DataArray type="{kind}"{name} NumberOfComponents="{components}" format="ascii">"#
    );
}

fn close_array(text: &mut String) {
    let _ = writeln!(text, "        </DataArray>");
}

/// Values six to a line (integers print without a decimal point).
fn write_rows(text: &mut String, values: impl Iterator<Item = f64>, repairs: &mut Repairs) {
    for (k, value) in values.enumerate() {
        text.push_str(if k == 0 {
            "          "
        } else if k % 6 == 0 {
            "\n          "
        } else {
            " "
        });
        repairs.number(text, value);
    }
    text.push('\n');
}

/// The text of a ParaView collection (.pvd) of .vtu files, each at a time step (s) or a mode
/// number, so that ParaView opens them as one sequence. File names are relative to the .pvd file;
/// a non-finite time step is replaced by the file's position in the list.
pub fn pvd_collection(files: &[(f64, &str)]) -> String {
    let mut text = String::with_capacity(128 + 80 * files.len());
    let _ = writeln!(text, r#"<?xml version="1.0"?>"#);
    let _ = writeln!(
        text,
        r#"<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">"#
    );
    let _ = writeln!(text, "  <Collection>");
    for (index, &(step, file)) in files.iter().enumerate() {
        let mut timestep = String::new();
        push_number(&mut timestep, if step.is_finite() { step } else { index as f64 });
        let _ = writeln!(
            text,
            r#"    <DataSet timestep="{timestep}" group="" part="0" file="{}"/>"#,
            escape(file)
        );
    }
    let _ = writeln!(text, "  </Collection>");
    let _ = writeln!(text, "</VTKFile>");
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::svg::xml::{Element, parse};

    fn array<'a>(root: &'a Element, name: &str) -> &'a Element {
        root.descendants("DataArray")
            .into_iter()
            .find(|a| a.attribute("Name") == Some(name))
            .unwrap_or_else(|| panic!("no array {name}"))
    }

    fn numbers(element: &Element) -> Vec<f64> {
        element
            .text
            .split_whitespace()
            .map(|word| word.parse().unwrap())
            .collect()
    }

    #[test]
    fn vtk_hexahedron_order_is_ours() {
        // VTK_HEXAHEDRON corners (VTK User's Guide, Fig. "Linear cell types") and
        // fem::mesh::hex_corners both run counter-clockwise round the bottom, then the top.
        assert_eq!(hex_permutation(), [0, 1, 2, 3, 4, 5, 6, 7]);
    }

    #[test]
    fn a_unit_cube_and_a_beam_round_trip() {
        let points: Vec<[f64; 3]> = (0..8)
            .map(|c| [(c & 1) as f64, ((c >> 1) & 1) as f64, (c >> 2) as f64])
            .collect();
        let mut points = points;
        points.push([2.0, 0.0, 0.0]);
        let hex = crate::fem::mesh::hex_corners(|a, b, c| a + 2 * b + 4 * c);
        let mesh = VtuMesh {
            points: &points,
            hexes: &[hex],
            lines: &[[1, 8]],
        };
        let shape: Vec<[f64; 3]> = points.iter().map(|p| [0.0, 0.0, 1e-3 * p[0] + 0.1]).collect();
        let temperature: Vec<f64> = (0..9).map(|k| k as f64 / 3.0).collect();
        let text = unstructured_grid(
            &mesh,
            &[("mode_shape_m", &shape)],
            &[("temperature_C", &temperature)],
            &[("part", &[1.0, 2.0][..])],
        );
        assert!(!text.contains("<!--"), "nothing repaired:\n{text}");
        let root = parse(&text).unwrap();
        assert_eq!(root.name, "VTKFile");
        assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
        let piece = &root.descendants("Piece")[0];
        assert_eq!(piece.attribute("NumberOfPoints"), Some("9"));
        assert_eq!(piece.attribute("NumberOfCells"), Some("2"));
        let connectivity = numbers(array(&root, "connectivity"));
        assert_eq!(connectivity, [0.0, 1.0, 3.0, 2.0, 4.0, 5.0, 7.0, 6.0, 1.0, 8.0]);
        // VTK's corner k of the hexahedron is at VTK's offsets for corner k.
        let read_points = numbers(&root.descendants("Points")[0].children[0]);
        for (k, corner) in VTK_HEXAHEDRON_CORNERS.iter().enumerate() {
            let node = connectivity[k] as usize;
            let at = &read_points[3 * node..3 * node + 3];
            assert_eq!(at, corner.map(|c| c as f64), "corner {k}");
        }
        assert_eq!(numbers(array(&root, "offsets")), [8.0, 10.0]);
        assert_eq!(numbers(array(&root, "types")), [12.0, 3.0]);
        let read_shape = numbers(array(&root, "mode_shape_m"));
        assert_eq!(read_shape, shape.concat(), "values round-trip exactly");
        assert_eq!(numbers(array(&root, "temperature_C")), temperature);
        assert_eq!(numbers(array(&root, "part")), [1.0, 2.0]);
        let point_data = &root.descendants("PointData")[0];
        assert_eq!(point_data.attribute("Vectors"), Some("mode_shape_m"));
        assert_eq!(point_data.attribute("Scalars"), Some("temperature_C"));
        assert_eq!(root.descendants("CellData")[0].attribute("Scalars"), Some("part"));
        assert_eq!(array(&root, "mode_shape_m").attribute("NumberOfComponents"), Some("3"));
    }

    #[test]
    fn counts_and_offsets_agree_on_a_box_of_hexahedra() {
        let mut model = crate::fem::model::Model::default();
        let solid = crate::fem::mesh::Solid {
            young: 30e9,
            poisson: 0.2,
            density: 2500.0,
        };
        crate::fem::mesh::add_box(&mut model, [0.0; 3], [4.0, 2.0, 1.0], [4, 2, 1], solid);
        let points: Vec<[f64; 3]> = model.nodes.iter().map(|n| n.x).collect();
        let hexes: Vec<[usize; 8]> = model.solids.iter().map(|e| e.nodes).collect();
        let lines: Vec<[usize; 2]> = vec![[0, 1], [1, 2]];
        let text = unstructured_grid(
            &VtuMesh {
                points: &points,
                hexes: &hexes,
                lines: &lines,
            },
            &[],
            &[],
            &[],
        );
        let root = parse(&text).unwrap();
        let cells = hexes.len() + lines.len();
        let piece = &root.descendants("Piece")[0];
        assert_eq!(piece.attribute("NumberOfCells"), Some(cells.to_string().as_str()));
        let offsets = numbers(array(&root, "offsets"));
        let types = numbers(array(&root, "types"));
        let connectivity = numbers(array(&root, "connectivity"));
        assert_eq!((offsets.len(), types.len()), (cells, cells));
        assert_eq!(*offsets.last().unwrap() as usize, connectivity.len());
        let mut start = 0.0;
        for (&end, &kind) in offsets.iter().zip(&types) {
            let expected = if kind == 12.0 { 8.0 } else { 2.0 };
            assert_eq!(end - start, expected);
            start = end;
        }
        assert!(connectivity.iter().all(|&node| (node as usize) < points.len()));
        assert!(root.descendants("PointData").is_empty() && root.descendants("CellData").is_empty());
    }

    #[test]
    fn bad_input_is_repaired_and_reported() {
        let points = [[0.0, 0.0, 0.0], [f64::NAN, 1.0, 0.0], [1.0, f64::INFINITY, 0.0]];
        let hexes = [[0, 1, 2, 0, 1, 2, 0, 99]];
        let lines = [[0, 1], [1, 2]];
        let mesh = VtuMesh {
            points: &points,
            hexes: &hexes,
            lines: &lines,
        };
        let text = unstructured_grid(
            &mesh,
            &[("u <m>", &[[1.0, 2.0, 3.0]][..])],
            &[("", &[1.0, 2.0, 3.0, 4.0][..])],
            &[("c--x", &[5.0, 6.0, f64::NAN][..])],
        );
        let root = parse(&text).unwrap_or_else(|error| panic!("{error}\n{text}"));
        assert!(!text.to_lowercase().contains("nan") && !text.contains("inf"), "{text}");
        assert_eq!(root.descendants("Piece")[0].attribute("NumberOfCells"), Some("2"));
        assert_eq!(
            numbers(array(&root, "u <m>")),
            [1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(numbers(array(&root, "array_1")), [1.0, 2.0, 3.0]);
        assert_eq!(
            numbers(array(&root, "c--x")),
            [6.0, 0.0],
            "the values of the cells kept"
        );
        let comments: Vec<&str> = text.lines().filter(|line| line.starts_with("<!--")).collect();
        let hyphen = |note: &str| format!("<!-- hst: {} -->", note.replace('-', "\u{2010}"));
        assert_eq!(
            comments,
            [
                hyphen("1 cells naming a point that does not exist left out"),
                hyphen("point vectors u &lt;m&gt;: 1 for 3 points"),
                hyphen("point scalars array_1: 4 for 3 points"),
                hyphen("3 non-finite values written as 0"),
            ]
        );
        let empty = unstructured_grid(
            &VtuMesh {
                points: &[],
                hexes: &[],
                lines: &[],
            },
            &[],
            &[],
            &[],
        );
        parse(&empty).unwrap();
    }

    #[test]
    fn a_collection_lists_its_files_in_order() {
        let text = pvd_collection(&[(1.0, "modes-01.vtu"), (2.5, "modes & more.vtu"), (f64::NAN, "x.vtu")]);
        let root = parse(&text).unwrap();
        assert_eq!(root.attribute("type"), Some("Collection"));
        let sets = root.descendants("DataSet");
        let read: Vec<(&str, &str)> = sets
            .iter()
            .map(|s| (s.attribute("timestep").unwrap(), s.attribute("file").unwrap()))
            .collect();
        assert_eq!(
            read,
            [("1", "modes-01.vtu"), ("2.5", "modes & more.vtu"), ("2", "x.vtu")]
        );
        parse(&pvd_collection(&[])).unwrap();
    }
}
