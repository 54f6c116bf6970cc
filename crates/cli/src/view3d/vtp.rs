//! The painted limb as a VTK XML PolyData file (`.vtp`, ParaView and VTK read it): the skin
//! triangles, points in mm in the limb frame, and two point arrays, `pressure_kpa` and `cuff`.
//!
//! The format (VTK file formats, "XML File Formats", PolyData): one `<Piece>` with
//! `NumberOfPoints` and `NumberOfPolys`; `<Points>` holds one 3-component array; `<Polys>` holds
//! `connectivity` (the corners of every polygon in turn) and `offsets` (the end of each polygon
//! in `connectivity`); `<PointData>` holds one value per point per array. All arrays are ASCII.

use super::paint::VertexPressure;
use super::surface::LimbMesh;
use std::fmt::Write as _;

/// Text safe inside an XML comment (which must not hold `--`).
fn comment_safe(text: &str) -> String {
    let mut s = text.replace("--", "- -");
    while s.contains("--") {
        s = s.replace("--", "- -");
    }
    s.trim_end_matches('-').to_string()
}

/// Write `value` with `DECIMALS` digits after the point, by integer arithmetic (the float
/// formatter's exact-precision path costs several times as much for these 10⁵ numbers).
fn push_fixed<const DECIMALS: u32>(s: &mut String, value: f64) {
    let scale = 10_i64.pow(DECIMALS);
    // |value| is a limb coordinate in mm or a pressure in kPa: far below 9·10¹⁸ / scale
    let n = (value * scale as f64).round() as i64;
    let sign = if n < 0 { "-" } else { "" };
    let (whole, frac) = (n.abs() / scale, n.abs() % scale);
    let _ = write!(s, "{sign}{whole}.{frac:0width$}", width = DECIMALS as usize);
}

/// Write `items` as ASCII, `per_line` to a line, each by `write_item` (straight into `s`: a
/// painted limb has some 10⁵ numbers).
fn push_values<T>(
    s: &mut String,
    items: impl Iterator<Item = T>,
    per_line: usize,
    mut write_item: impl FnMut(&mut String, T),
) {
    for (k, v) in items.enumerate() {
        s.push_str(if k % per_line == 0 {
            "\n          "
        } else {
            " "
        });
        write_item(s, v);
    }
    s.push_str("\n        ");
}

/// The `.vtp` text of `mesh` painted with `field`; `scene` and `cuff_names` (indexed by the
/// `cuff` array) go into a comment for the reader.
pub(crate) fn vtp_text(
    mesh: &LimbMesh,
    field: &VertexPressure,
    scene: &str,
    cuff_names: &[String],
) -> String {
    let (n_points, n_polys) = (mesh.vertices_m.len(), mesh.triangles.len());
    let mut s = String::with_capacity(64 * n_points + 40 * n_polys);
    s.push_str("<?xml version=\"1.0\"?>\n");
    let legend: Vec<String> = cuff_names
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{i} = {n}"))
        .collect();
    let _ = writeln!(
        s,
        "<!-- cuff: {}: the limb's skin painted with the secured contact pressure.\n     \
         Points in mm, limb segment frame (x anterior, z along the limb axis, proximal +).\n     \
         pressure_kpa: contact pressure (kPa), 0 where no cuff presses.\n     \
         cuff: the cuff whose foam lies over the point ({}), -1 where none does. -->",
        comment_safe(scene),
        comment_safe(&legend.join(", "))
    );
    s.push_str(
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
    );
    s.push_str("  <PolyData>\n");
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n_points}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"{n_polys}\">"
    );
    s.push_str("      <PointData Scalars=\"pressure_kpa\">\n");
    s.push_str("        <DataArray type=\"Float64\" Name=\"pressure_kpa\" format=\"ascii\">");
    push_values(&mut s, field.pressure_pa.iter(), 10, |s, &p| {
        // most of the skin is untouched: a bare 0 keeps the file small
        if p == 0.0 {
            s.push('0');
        } else if !p.is_finite() {
            // never hidden as a number (the solver's outputs carry no NaN; this would be a bug)
            s.push_str("nan");
        } else {
            push_fixed::<6>(s, p * 1e-3);
        }
    });
    s.push_str("</DataArray>\n");
    s.push_str("        <DataArray type=\"Int32\" Name=\"cuff\" format=\"ascii\">");
    push_values(&mut s, field.cuff.iter(), 30, |s, c| {
        let _ = write!(s, "{c}");
    });
    s.push_str("</DataArray>\n      </PointData>\n");
    s.push_str("      <Points>\n");
    s.push_str(
        "        <DataArray type=\"Float64\" Name=\"position_mm\" NumberOfComponents=\"3\" format=\"ascii\">",
    );
    push_values(&mut s, mesh.vertices_m.iter(), 4, |s, p| {
        push_fixed::<4>(s, p.x * 1e3);
        s.push(' ');
        push_fixed::<4>(s, p.y * 1e3);
        s.push(' ');
        push_fixed::<4>(s, p.z * 1e3);
    });
    s.push_str("</DataArray>\n      </Points>\n");
    s.push_str("      <Polys>\n");
    s.push_str("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">");
    push_values(&mut s, mesh.triangles.iter(), 6, |s, t| {
        let _ = write!(s, "{} {} {}", t[0], t[1], t[2]);
    });
    s.push_str("</DataArray>\n");
    s.push_str("        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">");
    push_values(&mut s, (1..=n_polys).map(|k| 3 * k), 20, |s, k| {
        let _ = write!(s, "{k}");
    });
    s.push_str("</DataArray>\n      </Polys>\n");
    s.push_str("    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_point_numbers_read_back() {
        for v in [0.0, 1.5, -0.00004, -12.34567, 60.370909, 1e4 / 3.0] {
            let mut s = String::new();
            push_fixed::<4>(&mut s, v);
            let back: f64 = s.parse().expect("a number");
            assert!((back - v).abs() <= 0.5e-4 + 1e-12, "{v} -> {s}");
            assert_eq!(s, format!("{v:.4}").replace("-0.0000", "0.0000"), "{v}");
        }
    }

    #[test]
    fn comments_never_hold_a_double_hyphen() {
        for t in ["a--b", "a---b", "a----", "-", "x->y"] {
            let c = comment_safe(t);
            assert!(!c.contains("--") && !c.ends_with('-'), "{t:?} -> {c:?}");
        }
    }
}
