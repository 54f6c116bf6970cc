//! The writer: [`TekscanRecording`] → `.asf` text.

use std::fmt::Write as _;

use super::TekscanRecording;

/// Write a recording in the `.asf` layout: header (known keys in the new-layout order, then the
/// other keys in their order), `ASCII_DATA @@`, `Frame N` blocks separated by blank lines,
/// closing `@@`. Values are written in the header's unit with Rust's shortest round-trip
/// formatting, so kPa recordings read back bit for bit. Lines end with `\n`.
pub fn write(recording: &TekscanRecording) -> String {
    let h = &recording.header;
    let mut s = String::new();
    // `fmt::Write` for String never fails; the results are ignored deliberately.
    let _ = writeln!(s, "ROWS {}", h.rows);
    let _ = writeln!(s, "COLS {}", h.cols);
    let _ = writeln!(s, "ROW_SPACING {} mm", h.row_spacing_mm);
    let _ = writeln!(s, "COL_SPACING {} mm", h.col_spacing_mm);
    if let Some(a) = h.sensel_area_mm2 {
        let _ = writeln!(s, "SENSEL_AREA {a} mm2");
    }
    if let Some(n) = h.noise_threshold {
        let _ = writeln!(s, "NOISE_THRESHOLD {n}");
    }
    if let Some(spf) = h.seconds_per_frame {
        let _ = writeln!(s, "SECONDS_PER_FRAME {spf}");
    }
    if let Some(v) = h.start_frame {
        let _ = writeln!(s, "START_FRAME {v}");
    }
    if let Some(v) = h.end_frame {
        let _ = writeln!(s, "END_FRAME {v}");
    }
    let _ = writeln!(s, "UNITS {}", h.units.as_str());
    let _ = writeln!(s, "MIRROR_ROW {}", u8::from(h.mirror_row));
    let _ = writeln!(s, "MIRROR_COL {}", u8::from(h.mirror_col));
    for (k, v) in &h.other {
        if v.is_empty() {
            let _ = writeln!(s, "{k}");
        } else {
            let _ = writeln!(s, "{k} {v}");
        }
    }
    let _ = writeln!(s, "ASCII_DATA @@");
    let per_unit = h.units.kpa_per_unit().unwrap_or(1.0);
    for f in &recording.frames {
        let _ = write!(s, "Frame {}", f.number);
        for x in &f.extra_fields {
            let _ = write!(s, ",{x}");
        }
        s.push('\n');
        for row in f.values.chunks(h.cols.max(1)) {
            for (c, v) in row.iter().enumerate() {
                if c > 0 {
                    s.push(',');
                }
                match v {
                    None => s.push('B'),
                    Some(p) => {
                        let _ = write!(s, "{}", p / per_unit);
                    }
                }
            }
            s.push('\n');
        }
        s.push('\n');
    }
    s.push_str("@@\n");
    s
}
