//! The reader: text → [`TekscanRecording`], header first, then the frame blocks. Every number is
//! checked finite and inside its range (the constants in [`super`]) before it is stored, so the
//! reader returns an error, never a panic, on any mutated or truncated file.

use super::{
    PressureUnit, ReadWarning, TekscanFrame, TekscanHeader, TekscanRecording, MAX_FRAME_NUMBER,
    MAX_NOISE_THRESHOLD, MAX_SECONDS_PER_FRAME, MAX_SENSEL_AREA_MM2, MAX_SENSEL_COUNT_PER_SIDE,
    MAX_VALUE_KPA, SPACING_RANGE_MM,
};
use crate::SensorsError;

const PRESSURE_UNITS: &str = "MPa, kPa, Pa, psi, mmHg, mbar, bar, N/cm2, raw";
const LENGTH_UNITS: &str = "mm, cm, m, in, millimeters, milimeters, millimetres, inches";
const AREA_UNITS: &str = "mm2, cm2, m2, in2 (or a bare number in m²)";

/// Read a Tekscan export from bytes (invalid UTF-8, e.g. Latin-1 comments, is replaced by U+FFFD).
pub fn parse_bytes(bytes: &[u8]) -> Result<TekscanRecording, SensorsError> {
    parse(&String::from_utf8_lossy(bytes))
}

/// Read a Tekscan export from text.
pub fn parse(text: &str) -> Result<TekscanRecording, SensorsError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // (1-based line number, line without its line ending)
    let lines: Vec<(usize, &str)> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .collect();
    // A final newline leaves one empty piece; it is not a line.
    let last_line = match text.ends_with('\n') {
        true => lines.len().saturating_sub(1),
        false => lines.len(),
    };
    // `last_line` ≤ `lines.len()`: it is the length or one less.
    let lines = &lines[..last_line];

    // An unterminated, non-blank last line may have been cut short.
    let cut_off = !text.ends_with('\n') && lines.last().is_some_and(|(_, l)| !l.trim().is_empty());

    let (header, data_start) = parse_header(lines, last_line)?;
    let mut warnings = Vec::new();
    let frames = parse_frames(
        &header,
        // `data_start` = index of `ASCII_DATA` + 1 ≤ `lines.len()`.
        &lines[data_start..],
        last_line,
        cut_off,
        &mut warnings,
    )?;
    Ok(TekscanRecording {
        header,
        frames,
        warnings,
    })
}

/// Split a header line into the key as written (e.g. `COMMENTS:`) and the value.
fn split_header_line(line: &str) -> (&str, &str) {
    let line = line.trim();
    let cut = line
        .find(|c: char| c.is_whitespace() || c == ',')
        .unwrap_or(line.len());
    // `cut` is a char boundary: an index `find` returned, or the length.
    let value = line[cut..]
        .trim_start_matches(|c: char| c.is_whitespace() || c == ',')
        .trim_end_matches(|c: char| c.is_whitespace() || c == ',');
    (&line[..cut], value)
}

struct RawEntry {
    line: usize,
    value: String,
}

/// The header lines up to `ASCII_DATA @@`, sorted into known keys (canonical name) and the
/// other keys (as written).
struct RawHeader {
    known: Vec<(&'static str, RawEntry)>,
    other: Vec<(String, String)>,
    /// Index into the lines, and line number, of `ASCII_DATA @@`.
    end_idx: usize,
    end_line: usize,
}

fn parse_header(
    lines: &[(usize, &str)],
    last_line: usize,
) -> Result<(TekscanHeader, usize), SensorsError> {
    let raw = collect_header(lines, last_line)?;
    let end_idx = raw.end_idx;
    Ok((header_from_entries(raw)?, end_idx + 1))
}

/// Stage 1: the header lines, each key once.
fn collect_header(lines: &[(usize, &str)], last_line: usize) -> Result<RawHeader, SensorsError> {
    let mut known: Vec<(&'static str, RawEntry)> = Vec::new();
    let mut other = Vec::new();
    let mut end = None;
    for (idx, &(line, text)) in lines.iter().enumerate() {
        if text.trim().is_empty() {
            continue;
        }
        let (raw_key, value) = split_header_line(text);
        let value = value.to_owned();
        let key = raw_key.trim_end_matches(':').to_ascii_uppercase();
        if key == "ASCII_DATA" {
            end = Some((idx, line));
            break;
        }
        let canonical = match key.as_str() {
            "ROWS" => "ROWS",
            "COLS" => "COLS",
            "ROW_SPACING" => "ROW_SPACING",
            "COL_SPACING" => "COL_SPACING",
            "SENSEL_AREA" => "SENSEL_AREA",
            "UNITS" => "UNITS",
            "SECONDS_PER_FRAME" => "SECONDS_PER_FRAME",
            "NOISE_THRESHOLD" | "NOISE_TRESHOLD" => "NOISE_THRESHOLD",
            "START_FRAME" => "START_FRAME",
            "END_FRAME" => "END_FRAME",
            "MIRROR_ROW" => "MIRROR_ROW",
            "MIRROR_COL" => "MIRROR_COL",
            _ => {
                // Kept as written (with its colon) so the writer reproduces it.
                other.push((raw_key.to_owned(), value));
                continue;
            }
        };
        if let Some((_, first)) = known.iter().find(|(k, _)| *k == canonical) {
            return Err(SensorsError::DuplicateKey {
                line,
                key: canonical.to_owned(),
                first_line: first.line,
            });
        }
        known.push((canonical, RawEntry { line, value }));
    }
    let Some((end_idx, end_line)) = end else {
        return Err(SensorsError::MissingAsciiData { line: last_line });
    };
    Ok(RawHeader {
        known,
        other,
        end_idx,
        end_line,
    })
}

/// Stage 2: every known key's value parsed and range-checked.
fn header_from_entries(raw: RawHeader) -> Result<TekscanHeader, SensorsError> {
    let RawHeader {
        known,
        other,
        end_line,
        ..
    } = raw;
    let get = |k: &str| known.iter().find(|(kk, _)| *kk == k).map(|(_, e)| e);
    let require = |k: &'static str| {
        get(k).ok_or(SensorsError::MissingKey {
            line: end_line,
            key: k,
        })
    };

    let rows = parse_count(require("ROWS")?, "ROWS")?;
    let cols = parse_count(require("COLS")?, "COLS")?;
    let row_spacing_mm = parse_length_mm(require("ROW_SPACING")?, "ROW_SPACING")?;
    let col_spacing_mm = parse_length_mm(require("COL_SPACING")?, "COL_SPACING")?;
    let sensel_area_mm2 = get("SENSEL_AREA").map(parse_area_mm2).transpose()?;
    let units = match get("UNITS") {
        None => PressureUnit::Raw,
        Some(e) => PressureUnit::parse(&e.value).ok_or_else(|| SensorsError::UnknownUnit {
            line: e.line,
            key: "UNITS".to_owned(),
            unit: e.value.clone(),
            known: PRESSURE_UNITS,
        })?,
    };
    let seconds_per_frame = get("SECONDS_PER_FRAME")
        .map(|e| {
            const EXPECTED: &str = "a number of seconds in (0, 86400]";
            parse_number(e, "SECONDS_PER_FRAME", EXPECTED).and_then(|v| {
                in_range(
                    e,
                    "SECONDS_PER_FRAME",
                    v,
                    (0.0, MAX_SECONDS_PER_FRAME),
                    EXPECTED,
                )
            })
        })
        .transpose()?;
    let noise_threshold = get("NOISE_THRESHOLD")
        .map(|e| {
            const EXPECTED: &str = "a number of raw counts in [0, 1e6]";
            parse_number(e, "NOISE_THRESHOLD", EXPECTED).and_then(|v| {
                if (0.0..=MAX_NOISE_THRESHOLD).contains(&v) {
                    Ok(v)
                } else {
                    Err(bad(e, "NOISE_THRESHOLD", EXPECTED))
                }
            })
        })
        .transpose()?;
    let start_frame = get("START_FRAME")
        .map(|e| parse_int(e, "START_FRAME"))
        .transpose()?;
    let end_frame = get("END_FRAME")
        .map(|e| parse_int(e, "END_FRAME"))
        .transpose()?;
    if let (Some(s), Some(e), Some(entry)) = (start_frame, end_frame, get("END_FRAME")) {
        if e < s {
            return Err(SensorsError::BadHeaderValue {
                line: entry.line,
                key: "END_FRAME".to_owned(),
                value: entry.value.clone(),
                expected: "an integer ≥ START_FRAME",
            });
        }
    }
    let mirror_row = get("MIRROR_ROW")
        .map(|e| parse_flag(e, "MIRROR_ROW"))
        .transpose()?
        .unwrap_or(false);
    let mirror_col = get("MIRROR_COL")
        .map(|e| parse_flag(e, "MIRROR_COL"))
        .transpose()?
        .unwrap_or(false);

    Ok(TekscanHeader {
        rows,
        cols,
        row_spacing_mm,
        col_spacing_mm,
        sensel_area_mm2,
        units,
        seconds_per_frame,
        noise_threshold,
        start_frame,
        end_frame,
        mirror_row,
        mirror_col,
        other,
    })
}

fn bad(e: &RawEntry, key: &str, expected: &'static str) -> SensorsError {
    SensorsError::BadHeaderValue {
        line: e.line,
        key: key.to_owned(),
        value: e.value.clone(),
        expected,
    }
}

fn parse_count(e: &RawEntry, key: &str) -> Result<usize, SensorsError> {
    match e.value.trim().parse::<usize>() {
        Ok(n) if n > 0 && n <= MAX_SENSEL_COUNT_PER_SIDE => Ok(n),
        _ => Err(bad(e, key, "a positive integer ≤ 4096")),
    }
}

fn parse_int(e: &RawEntry, key: &str) -> Result<i64, SensorsError> {
    e.value
        .trim()
        .parse::<i64>()
        .ok()
        .filter(|n| (-MAX_FRAME_NUMBER..=MAX_FRAME_NUMBER).contains(n))
        .ok_or_else(|| bad(e, key, "an integer within ±1000000000"))
}

fn parse_flag(e: &RawEntry, key: &str) -> Result<bool, SensorsError> {
    match e.value.trim() {
        "0" => Ok(false),
        "1" => Ok(true),
        _ => Err(bad(e, key, "0 or 1")),
    }
}

fn parse_number(e: &RawEntry, key: &str, expected: &'static str) -> Result<f64, SensorsError> {
    match e.value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad(e, key, expected)),
    }
}

/// `v` in `(lo, hi]`.
fn in_range(
    e: &RawEntry,
    key: &str,
    v: f64,
    (lo, hi): (f64, f64),
    expected: &'static str,
) -> Result<f64, SensorsError> {
    if v > lo && v <= hi {
        Ok(v)
    } else {
        Err(bad(e, key, expected))
    }
}

/// Split `"5.08 mm"` or `"5.08mm"` into the number and the (possibly empty) unit.
fn split_number_unit<'a>(
    e: &'a RawEntry,
    key: &str,
    expected: &'static str,
) -> Result<(f64, &'a str), SensorsError> {
    let v = e.value.trim();
    let cut = v
        .find(|c: char| c.is_whitespace())
        .or_else(|| {
            v.find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E')
                .filter(|&i| i > 0)
        })
        .unwrap_or(v.len());
    // `cut` is a char boundary: an index `find` returned, or the length.
    let number = v[..cut].trim();
    let unit = v[cut..].trim();
    match number.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok((x, unit)),
        _ => Err(bad(e, key, expected)),
    }
}

fn parse_length_mm(e: &RawEntry, key: &str) -> Result<f64, SensorsError> {
    const EXPECTED: &str = "a length in [0.001 mm, 1000 mm] with a unit, e.g. `5.08 mm`";
    let (x, unit) = split_number_unit(e, key, EXPECTED)?;
    let mm_per_unit = match unit.to_ascii_lowercase().as_str() {
        "" => {
            return Err(SensorsError::MissingUnit {
                line: e.line,
                key: key.to_owned(),
            })
        }
        "mm" | "millimeters" | "milimeters" | "millimetres" | "millimeter" | "millimetre" => 1.0,
        "cm" | "centimeters" | "centimetres" => 10.0,
        "m" | "meters" | "metres" => 1000.0,
        "in" | "inch" | "inches" => 25.4,
        _ => {
            return Err(SensorsError::UnknownUnit {
                line: e.line,
                key: key.to_owned(),
                unit: unit.to_owned(),
                known: LENGTH_UNITS,
            })
        }
    };
    let mm = x * mm_per_unit;
    if (SPACING_RANGE_MM[0]..=SPACING_RANGE_MM[1]).contains(&mm) {
        Ok(mm)
    } else {
        Err(bad(e, key, EXPECTED))
    }
}

fn parse_area_mm2(e: &RawEntry) -> Result<f64, SensorsError> {
    let key = "SENSEL_AREA";
    const EXPECTED: &str = "a positive area ≤ 1 m² (10⁶ mm²), e.g. `0.258 cm2`";
    let (x, unit) = split_number_unit(e, key, EXPECTED)?;
    let unit: String = unit
        .to_ascii_lowercase()
        .chars()
        .filter(|c| !matches!(c, '^' | ' '))
        .collect();
    let mm2_per_unit = match unit.as_str() {
        // A bare number is in m² (seen as e.g. `1.2e-05`).
        "" | "m2" | "m²" | "sqm" => 1e6,
        "mm2" | "mm²" | "sqmm" => 1.0,
        "cm2" | "cm²" | "sqcm" => 100.0,
        "in2" | "in²" | "sqin" => 645.16,
        _ => {
            return Err(SensorsError::UnknownUnit {
                line: e.line,
                key: key.to_owned(),
                unit,
                known: AREA_UNITS,
            })
        }
    };
    let mm2 = x * mm2_per_unit;
    if mm2 > 0.0 && mm2 <= MAX_SENSEL_AREA_MM2 {
        Ok(mm2)
    } else {
        Err(bad(e, key, EXPECTED))
    }
}

fn is_frame_line(t: &str) -> bool {
    t.get(..5).is_some_and(|w| w.eq_ignore_ascii_case("frame"))
}

fn is_end_marker(t: &str) -> bool {
    t.trim_end_matches(',') == "@@"
}

fn parse_frames(
    header: &TekscanHeader,
    lines: &[(usize, &str)],
    last_line: usize,
    cut_off: bool,
    warnings: &mut Vec<ReadWarning>,
) -> Result<Vec<TekscanFrame>, SensorsError> {
    let scale = header.units.kpa_per_unit().unwrap_or(1.0);
    let mut frames: Vec<TekscanFrame> = Vec::new();
    let mut i = 0;
    let mut end_line = None;
    while i < lines.len() {
        // In bounds: the loop condition.
        let (line, raw) = lines[i];
        let t = raw.trim();
        if t.is_empty() {
            i += 1;
            continue;
        }
        if is_end_marker(t) {
            end_line = Some(line);
            i += 1;
            break;
        }
        if !is_frame_line(t) {
            let hint = if frames.is_empty() {
                ""
            } else {
                " (a data row here means the previous frame has more rows than ROWS)"
            };
            return Err(SensorsError::UnexpectedLine {
                line,
                text: t.to_owned(),
                hint,
            });
        }
        let (number, extra_fields) = parse_frame_header(line, t)?;
        let frame_line = line;
        i += 1;
        // Reserve no more rows than the lines left could hold (a mutated header may claim
        // ROWS × COLS = 4096² sensels).
        let mut values = Vec::with_capacity(header.rows.min(lines.len() - i) * header.cols);
        for r in 0..header.rows {
            let truncated = |line| SensorsError::TruncatedFrame {
                line,
                frame_line,
                frame: number,
                expected: header.rows,
                found: r,
            };
            // The end of the file counts as the line after the last one.
            let Some(&(l, text)) = lines.get(i) else {
                return Err(truncated(last_line + 1));
            };
            let t = text.trim();
            if t.is_empty() || is_frame_line(t) || is_end_marker(t) {
                return Err(truncated(l));
            }
            parse_row(l, text, number, header.cols, scale, &mut values)?;
            i += 1;
        }
        frames.push(TekscanFrame {
            number,
            time_s: None,
            extra_fields,
            values,
        });
    }
    if frames.is_empty() {
        return Err(SensorsError::NoFrameBlock {
            line: end_line.unwrap_or(last_line),
        });
    }
    // Only reached with lines left over when the loop stopped at the closing `@@`.
    // `i` ≤ `lines.len()`: it only steps past a line it has read.
    if let Some(&(line, _)) = lines[i..].iter().find(|(_, raw)| !raw.trim().is_empty()) {
        warnings.push(ReadWarning::TrailingContent { line });
    }
    check_frame_count(header, frames.len(), end_line, last_line, cut_off, warnings)?;
    set_frame_times(header, &mut frames);
    Ok(frames)
}

/// The closing `@@` and the frame count against START_FRAME/END_FRAME: warnings, or an error
/// when the file looks cut short (see the module docs).
fn check_frame_count(
    header: &TekscanHeader,
    found: usize,
    end_line: Option<usize>,
    last_line: usize,
    cut_off: bool,
    warnings: &mut Vec<ReadWarning>,
) -> Result<(), SensorsError> {
    let promised = match (header.start_frame, header.end_frame) {
        (Some(s), Some(e)) => usize::try_from(e - s + 1).ok(),
        _ => None,
    };
    match end_line {
        Some(line) => {
            if let Some(expected) = promised.filter(|&p| p != found) {
                warnings.push(ReadWarning::FrameCountMismatch {
                    line,
                    expected,
                    found,
                });
            }
        }
        None => {
            if cut_off {
                return Err(SensorsError::CutOffLine { line: last_line });
            }
            if let Some(expected) = promised.filter(|&p| p > found) {
                return Err(SensorsError::Truncated {
                    line: last_line,
                    expected,
                    found,
                });
            }
            warnings.push(ReadWarning::MissingEndMarker { line: last_line });
            if let Some(expected) = promised.filter(|&p| p != found) {
                warnings.push(ReadWarning::FrameCountMismatch {
                    line: last_line,
                    expected,
                    found,
                });
            }
        }
    }
    Ok(())
}

/// Frame times: the elapsed-time field when numeric, else from SECONDS_PER_FRAME.
fn set_frame_times(header: &TekscanHeader, frames: &mut [TekscanFrame]) {
    // Frame times: elapsed-time field if numeric, else from SECONDS_PER_FRAME.
    let first = header
        .start_frame
        .unwrap_or_else(|| frames.first().map_or(0, |f| f.number));
    for f in frames.iter_mut() {
        let elapsed = f
            .extra_fields
            .first()
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|v| v.is_finite());
        f.time_s = elapsed.or_else(|| {
            header
                .seconds_per_frame
                .map(|spf| (f.number - first) as f64 * spf)
        });
    }
}

fn parse_frame_header(line: usize, t: &str) -> Result<(i64, Vec<String>), SensorsError> {
    // `is_frame_line` checked that `t[..5]` exists, so 5 is a char boundary.
    let mut fields = t[5..].split(',');
    let number = fields
        .next()
        .map(str::trim)
        .and_then(|n| n.parse::<i64>().ok())
        .filter(|n| (-MAX_FRAME_NUMBER..=MAX_FRAME_NUMBER).contains(n))
        .ok_or_else(|| SensorsError::BadFrameHeader {
            line,
            text: t.to_owned(),
            max: MAX_FRAME_NUMBER,
        })?;
    let mut extra: Vec<String> = fields.map(|f| f.trim().to_owned()).collect();
    while extra.last().is_some_and(|f| f.is_empty()) {
        extra.pop();
    }
    Ok((number, extra))
}

fn parse_row(
    line: usize,
    text: &str,
    frame: i64,
    cols: usize,
    scale: f64,
    out: &mut Vec<Option<f64>>,
) -> Result<(), SensorsError> {
    let mut fields: Vec<&str> = text.split(',').map(str::trim).collect();
    // CSV padding: drop empty fields past COLS.
    while fields.len() > cols && fields.last().is_some_and(|f| f.is_empty()) {
        fields.pop();
    }
    if fields.len() != cols {
        return Err(SensorsError::WrongColumnCount {
            line,
            frame,
            expected: cols,
            found: fields.len(),
        });
    }
    for (c, f) in fields.iter().enumerate() {
        if f.eq_ignore_ascii_case("b") {
            out.push(None);
            continue;
        }
        let bad = |reason| SensorsError::BadValue {
            line,
            column: c + 1,
            frame,
            text: (*f).to_owned(),
            reason,
        };
        let v: f64 = f.parse().map_err(|_| bad("not a number (or `B`)"))?;
        if !v.is_finite() {
            return Err(bad("not finite"));
        }
        if v < 0.0 {
            return Err(bad("negative"));
        }
        let value = v * scale;
        if value > MAX_VALUE_KPA {
            return Err(bad("beyond the accepted range of 10⁶ kPa (1 GPa)"));
        }
        out.push(Some(value));
    }
    Ok(())
}
