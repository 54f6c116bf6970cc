//! Slightly wrong copies of an input file, drawn from a seed (issue 12 item 3).
//!
//! A [`Mutation`] is one small edit of a shipped file, of one of the [`Kind`]s a careless user
//! makes: a number replaced by an extreme, a value scaled by 10⁶ or 10⁻⁶, a character deleted, a
//! line deleted or duplicated, the file cut short at a byte, a name string changed. Edits land in
//! what the program reads, never inside a comment (an edit there changes nothing); a Tekscan
//! export's header and data are each hit half of the time (the data rows outnumber the header
//! lines forty to one). A text mesh ([`Syntax::Mesh`]) takes the same kinds, its keywords as
//! its names; the mistakes only a mesh has are in `mutate_mesh.rs`.
//!
//! ## Randomness
//!
//! SplitMix64 (Steele, Lea & Flood, *Fast splittable pseudorandom number generators*, OOPSLA
//! 2014): `s ← s + γ` with `γ = 0x9E3779B97F4A7C15`, then the output is `s` mixed by two
//! xor-shift-multiply rounds. Mutation `i` of an input draws from its own generator, seeded from
//! the campaign seed, the input's name and `i`, so it is the same mutation whatever the campaign's
//! size or the order the cases run in.

use std::fmt;
use std::ops::Range;

/// SplitMix64: 64 bits of state, one add and two mixing rounds per output.
pub struct Rng(u64);

impl Rng {
    const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// The generator of mutation `index` of the input called `input`.
    pub fn for_case(campaign_seed: u64, input: &str, index: usize) -> Self {
        // FNV-1a of the name: a stable, dependency-free string hash
        let mut h: u64 = 0xCBF2_9CE4_8422_2325;
        for b in input.bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01B3);
        }
        let mut mix = Rng(h ^ campaign_seed.wrapping_mul(Self::GAMMA));
        let base = mix.next_u64();
        Rng(base ^ (index as u64).wrapping_mul(0xD1B5_4A32_D192_ED03))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(Self::GAMMA);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`) by multiply-and-shift; the bias is below 2⁻⁵⁰ for these `n`.
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// How the file is written, which decides where comments, strings and names are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    /// RON: `// …` and `/* … */` comments, `"…"` strings (the names), and the identifiers in a
    /// value's place (`fidelity: Fast`, `indenter: Sphere(..)`: enum variants, names too).
    Ron,
    /// Tekscan ASCII export: the `COMMENTS` header value is free text; names are the header's
    /// keys and units and the data's `Frame` / `B` words.
    Tekscan,
    /// A text mesh: `#` comments (OBJ) and `comment` lines (PLY) are skipped; names are the
    /// keywords (`v`, `f`, `facet`, `vertex`, `element`, `property`, ...).
    Mesh(MeshText),
    /// A CSV table (a gait cycle): `#` comments to the line's end; names are the header's
    /// column names; a field is the column an edit lands in.
    Csv,
}

/// The text mesh formats of [`Syntax::Mesh`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshText {
    Stl,
    Obj,
    Ply,
}

/// The kinds of mistake, as issue 12 lists them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    Extreme,
    Scale,
    DeleteChar,
    DeleteLine,
    DuplicateLine,
    Truncate,
    Rename,
    // a text mesh (`mutate_mesh.rs`)
    DropFace,
    IndexOutOfRange,
    NanCoordinate,
    ScaleAll,
    DuplicateFace,
    SwapCorners,
    ZeroAreaFace,
    NonManifoldFace,
    CountLies,
    // a binary STL (`mutate_mesh.rs`)
    ByteFlip,
    CountOverstated,
    NonFiniteFacet,
    DuplicateFacets,
    ReverseWinding,
    CollapseFacet,
    Hole,
}

impl Kind {
    /// Every kind with its weight: numbers are what validation must range-check, so they get
    /// more of the draws.
    const WEIGHTED: [(Kind, usize); 7] = [
        (Kind::Extreme, 3),
        (Kind::Scale, 2),
        (Kind::DeleteChar, 1),
        (Kind::DeleteLine, 1),
        (Kind::DuplicateLine, 1),
        (Kind::Truncate, 1),
        (Kind::Rename, 1),
    ];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Extreme => "extreme number",
            Kind::Scale => "scaled number",
            Kind::DeleteChar => "character deleted",
            Kind::DeleteLine => "line deleted",
            Kind::DuplicateLine => "line duplicated",
            Kind::Truncate => "file cut short",
            Kind::Rename => "name changed",
            Kind::DropFace => "face dropped",
            Kind::IndexOutOfRange => "face index out of range",
            Kind::NanCoordinate => "coordinate nan",
            Kind::ScaleAll => "every coordinate scaled",
            Kind::DuplicateFace => "face duplicated",
            Kind::SwapCorners => "two corners of a face swapped",
            Kind::ZeroAreaFace => "zero-area face",
            Kind::NonManifoldFace => "non-manifold face added",
            Kind::CountLies => "header count lies",
            Kind::ByteFlip => "byte flipped",
            Kind::CountOverstated => "triangle count overstated",
            Kind::NonFiniteFacet => "facet coordinate non-finite or huge",
            Kind::DuplicateFacets => "facets duplicated",
            Kind::ReverseWinding => "every facet reversed",
            Kind::CollapseFacet => "facet collapsed to a point",
            Kind::Hole => "facets deleted (a hole)",
        }
    }
}

/// What replaces a number: zero, signs, the ends of f64, spellings of NaN and infinity that RON
/// and Rust's float parser accept, and integers past i64, u64 and u32.
pub const EXTREMES: [&str; 20] = [
    "0",
    "0.0",
    "-0.0",
    "-1",
    "-1.0",
    "1e308",
    "-1e308",
    "1e-308",
    "-1e-308",
    "5e-324",
    "1e309",
    "NaN",
    "inf",
    "-inf",
    "1e18",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
];

/// One mutated copy of a file and what was done to it.
pub struct Mutation {
    pub kind: Kind,
    /// 1-based line of the base file the edit touches.
    pub line: usize,
    /// The field the edit hit: the RON key before it (the line's first identifier for a line
    /// edit), the Tekscan header key, `data` for a Tekscan data row, `cut` for a truncation.
    pub field: String,
    /// What was done, with the line before and after.
    pub detail: String,
    pub bytes: Vec<u8>,
}

impl fmt::Display for Mutation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            // a binary file has no lines: the detail says where
            return write!(f, "{}: {}", self.kind.name(), self.detail);
        }
        write!(
            f,
            "{}, line {}: {}",
            self.kind.name(),
            self.line,
            self.detail
        )
    }
}

/// Where things are in a file: what the program reads (`code`), and where the names are.
struct Layout<'a> {
    text: &'a str,
    /// `true` for bytes inside a comment.
    comment: Vec<bool>,
    /// Byte ranges of names: string contents (RON) or words (Tekscan).
    names: Vec<Range<usize>>,
    /// RON: identifiers in a value's place (variant names); empty for Tekscan.
    variants: Vec<Range<usize>>,
    /// Byte ranges of number literals outside comments, strings and identifiers.
    numbers: Vec<Range<usize>>,
    /// Byte ranges of the lines (without the `\n`).
    lines: Vec<Range<usize>>,
    /// Tekscan: bytes before this are the header (RON, meshes: 0, no split).
    data_start: usize,
    syntax: Syntax,
}

impl<'a> Layout<'a> {
    fn new(text: &'a str, syntax: Syntax) -> Self {
        let mut lines = Vec::new();
        let mut start = 0;
        for (i, b) in text.bytes().enumerate() {
            if b == b'\n' {
                lines.push(start..i);
                start = i + 1;
            }
        }
        if start < text.len() {
            lines.push(start..text.len());
        }
        let (comment, names) = match syntax {
            Syntax::Ron => ron_comments_and_strings(text),
            Syntax::Tekscan => tekscan_comments_and_words(text, &lines),
            Syntax::Mesh(_) | Syntax::Csv => mesh_comments_and_words(text, &lines),
        };
        let in_string = {
            let mut v = vec![false; text.len()];
            if syntax == Syntax::Ron {
                for r in &names {
                    // the quotes too
                    v[r.start - 1..r.end + 1].fill(true);
                }
            }
            v
        };
        let numbers = numbers(text, |i| comment[i] || in_string[i]);
        let variants = match syntax {
            Syntax::Ron => value_identifiers(text, |i| comment[i] || in_string[i]),
            Syntax::Tekscan | Syntax::Mesh(_) | Syntax::Csv => Vec::new(),
        };
        let data_start = match syntax {
            Syntax::Ron | Syntax::Mesh(_) | Syntax::Csv => 0,
            Syntax::Tekscan => lines
                .iter()
                .find(|l| text[(*l).clone()].trim_start().starts_with("ASCII_DATA"))
                .map_or(text.len(), |l| l.end),
        };
        Layout {
            text,
            comment,
            names,
            variants,
            numbers,
            lines,
            data_start,
            syntax,
        }
    }

    fn line_of(&self, byte: usize) -> usize {
        self.lines
            .partition_point(|l| l.end < byte)
            .min(self.lines.len().saturating_sub(1))
    }

    /// The line holding `byte`, as it reads (for messages).
    fn line_text(&self, idx: usize) -> &str {
        self.lines.get(idx).map_or("", |r| &self.text[r.clone()])
    }

    /// The field at `byte`: the key before it on its line (`whole_line`: the line's first
    /// identifier); a Tekscan header key, or `data`.
    fn field_at(&self, byte: usize, whole_line: bool) -> String {
        let idx = self.line_of(byte);
        let line = self.lines.get(idx).cloned().unwrap_or(0..0);
        let words = |t: &str| -> Vec<String> {
            t.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .filter(|w| w.chars().next().is_some_and(|c| c.is_ascii_alphabetic()))
                .map(str::to_owned)
                .collect()
        };
        let text = &self.text[line.start..line.end];
        if matches!(self.syntax, Syntax::Mesh(_)) {
            // the line's keyword, or `data` for a PLY body line (numbers only)
            return words(text)
                .into_iter()
                .next()
                .unwrap_or_else(|| "data".into());
        }
        if self.syntax == Syntax::Csv {
            return self.csv_column(idx, byte);
        }
        if self.data_start > 0 {
            return if byte >= self.data_start {
                "data".into()
            } else {
                words(text).into_iter().next().unwrap_or_else(|| "-".into())
            };
        }
        let upto = &self.text[line.start..byte.clamp(line.start, line.end)];
        let key = upto
            .rfind(':')
            .filter(|_| !whole_line)
            .and_then(|c| words(&upto[..c]).pop());
        key.or_else(|| words(text).into_iter().next())
            .unwrap_or_else(|| "-".into())
    }

    /// CSV: the header's name of the column holding `byte` on line `idx` (`header` on the
    /// header line itself, `row` past the last column).
    fn csv_column(&self, idx: usize, byte: usize) -> String {
        let code = self.code_lines();
        let Some(&head) = code.first() else {
            return "-".into();
        };
        if idx == head {
            return "header".into();
        }
        let line = self.lines[idx].clone();
        let column = self.text[line.start..byte.clamp(line.start, line.end)]
            .matches(',')
            .count();
        self.text[self.lines[head].clone()]
            .split(',')
            .nth(column)
            .map_or_else(|| "row".into(), |h| h.trim().to_string())
    }

    /// Lines that hold something the program reads.
    fn code_lines(&self) -> Vec<usize> {
        (0..self.lines.len())
            .filter(|&i| {
                let r = self.lines[i].clone();
                self.text[r.clone()]
                    .char_indices()
                    .any(|(o, c)| !c.is_whitespace() && !self.comment[r.start + o])
            })
            .collect()
    }
}

/// Comment bytes and string contents of RON text.
fn ron_comments_and_strings(text: &str) -> (Vec<bool>, Vec<Range<usize>>) {
    let b = text.as_bytes();
    let mut comment = vec![false; b.len()];
    let mut strings = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            let end = text[i..].find('\n').map_or(b.len(), |o| i + o);
            comment[i..end].fill(true);
            i = end;
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            let end = text[i + 2..].find("*/").map_or(b.len(), |o| i + 2 + o + 2);
            comment[i..end].fill(true);
            i = end;
        } else if b[i] == b'"' {
            let start = i + 1;
            let mut j = start;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            let end = j.min(b.len());
            strings.push(start..end);
            i = end + 1;
        } else {
            i += 1;
        }
    }
    (comment, strings)
}

/// The `COMMENTS` value is free text; every other word of letters is a name.
fn tekscan_comments_and_words(
    text: &str,
    lines: &[Range<usize>],
) -> (Vec<bool>, Vec<Range<usize>>) {
    let mut comment = vec![false; text.len()];
    for l in lines {
        let t = &text[l.clone()];
        if t.trim_start().to_ascii_uppercase().starts_with("COMMENTS") {
            let key_end = l.start + t.find(|c: char| c.is_whitespace()).unwrap_or(t.len());
            comment[key_end..l.end].fill(true);
        }
    }
    let words = words_outside(text, &comment);
    (comment, words)
}

/// A text mesh's comments (`#` to the line's end; a PLY `comment` line after its key) and its
/// words of letters (the keywords).
fn mesh_comments_and_words(text: &str, lines: &[Range<usize>]) -> (Vec<bool>, Vec<Range<usize>>) {
    let mut comment = vec![false; text.len()];
    for l in lines {
        let t = &text[l.clone()];
        if let Some(hash) = t.find('#') {
            comment[l.start + hash..l.end].fill(true);
        } else if let Some(rest) = t.trim_start().strip_prefix("comment") {
            comment[l.end - rest.len()..l.end].fill(true);
        }
    }
    let words = words_outside(text, &comment);
    (comment, words)
}

/// Words of letters (with digits and `_` after the first) outside the comment bytes.
fn words_outside(text: &str, comment: &[bool]) -> Vec<Range<usize>> {
    let b = text.as_bytes();
    let mut words = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_alphabetic() && (i == 0 || !is_word_byte(b[i - 1]));
        if starts && !comment[i] {
            let end = (i..b.len())
                .find(|&j| !is_word_byte(b[j]))
                .unwrap_or(b.len());
            words.push(i..end);
            i = end;
        } else {
            i += 1;
        }
    }
    words
}

/// Identifiers right after a `:` (the value of a field): `Fast`, `Sphere`, `Auto`.
fn value_identifiers(text: &str, skip: impl Fn(usize) -> bool) -> Vec<Range<usize>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    for (i, &c) in b.iter().enumerate() {
        if c != b':' || skip(i) {
            continue;
        }
        let start = (i + 1..b.len())
            .find(|&j| !b[j].is_ascii_whitespace())
            .unwrap_or(b.len());
        if start < b.len() && b[start].is_ascii_alphabetic() && !skip(start) {
            let end = (start..b.len())
                .find(|&j| !is_word_byte(b[j]))
                .unwrap_or(b.len());
            out.push(start..end);
        }
    }
    out
}

fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// Number literals (`-12`, `0.508`, `1e-3`) not inside skipped bytes nor glued to a word.
fn numbers(text: &str, skip: impl Fn(usize) -> bool) -> Vec<Range<usize>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let glued = i > 0 && (is_word_byte(b[i - 1]) || b[i - 1] == b'.');
        let signed = (b[i] == b'-' || b[i] == b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit);
        if skip(i) || glued || !(b[i].is_ascii_digit() || signed) {
            i += 1;
            continue;
        }
        let start = i;
        i += usize::from(signed);
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
            i += 1;
        }
        if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
            let mut j = i + 1;
            if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
                j += 1;
            }
            if j < b.len() && b[j].is_ascii_digit() {
                while j < b.len() && b[j].is_ascii_digit() {
                    j += 1;
                }
                i = j;
            }
        }
        // `9811E` in a sensor type: a number glued to letters is part of a word
        if i < b.len() && is_word_byte(b[i]) {
            while i < b.len() && is_word_byte(b[i]) {
                i += 1;
            }
            continue;
        }
        out.push(start..i);
    }
    out
}

/// The number literals a mutation may hit, in order (for the campaign's own tests).
pub fn number_tokens(text: &str, syntax: Syntax) -> Vec<&str> {
    Layout::new(text, syntax)
        .numbers
        .into_iter()
        .map(|r| &text[r])
        .collect()
}

/// The names a mutation may change, in order.
pub fn name_tokens(text: &str, syntax: Syntax) -> Vec<&str> {
    let l = Layout::new(text, syntax);
    l.names
        .into_iter()
        .chain(l.variants)
        .map(|r| &text[r])
        .collect()
}

/// Draw mutations of `base` until one changes the file (a few kinds can be no-ops, e.g. `0`
/// scaled by 10⁶).
pub fn mutate(base: &str, syntax: Syntax, rng: &mut Rng) -> Mutation {
    let layout = Layout::new(base, syntax);
    let total: usize = Kind::WEIGHTED.iter().map(|(_, w)| w).sum();
    for _ in 0..64 {
        let mut roll = rng.below(total);
        let mut kind = Kind::Extreme;
        for (k, w) in Kind::WEIGHTED {
            if roll < w {
                kind = k;
                break;
            }
            roll -= w;
        }
        // Tekscan: header or data, half the time each
        let header = syntax == Syntax::Tekscan && rng.below(2) == 0;
        let region = |r: &Range<usize>| match syntax {
            Syntax::Ron | Syntax::Mesh(_) | Syntax::Csv => true,
            Syntax::Tekscan => (r.start < layout.data_start) == header,
        };
        if let Some(m) = apply(&layout, kind, &region, rng) {
            if m.bytes != base.as_bytes() {
                return m;
            }
        }
    }
    panic!("no mutation of this input changes it: is the base file empty?")
}

/// Pick among candidates in the region, else among all of them.
fn choose<T: Clone>(all: &[T], in_region: impl Fn(&T) -> bool, rng: &mut Rng) -> Option<T> {
    let some: Vec<T> = all.iter().filter(|c| in_region(c)).cloned().collect();
    let pool = if some.is_empty() { all.to_vec() } else { some };
    (!pool.is_empty()).then(|| rng.pick(&pool).clone())
}

fn apply(
    l: &Layout<'_>,
    kind: Kind,
    region: &dyn Fn(&Range<usize>) -> bool,
    rng: &mut Rng,
) -> Option<Mutation> {
    let text = l.text;
    match kind {
        Kind::Extreme => {
            let r = choose(&l.numbers, |r| region(r), rng)?;
            let new = rng.pick(&EXTREMES).to_string();
            Some(replace(l, kind, r, &new))
        }
        Kind::Scale => {
            let r = choose(&l.numbers, |r| region(r), rng)?;
            let factor_up = rng.below(2) == 0;
            let new = scaled(&text[r.clone()], factor_up)?;
            Some(replace(l, kind, r, &new))
        }
        Kind::Rename => {
            // strings three times in four when the file has both kinds of name
            let strings = l.variants.is_empty() || !l.names.is_empty() && rng.below(4) != 0;
            let class = if strings { &l.names } else { &l.variants };
            let r = choose(class, |r| region(r), rng)?;
            let new = renamed(&text[r.clone()], class, text, rng);
            Some(replace(l, kind, r, &new))
        }
        Kind::DeleteChar => {
            // not in a comment, nor indentation (both readers skip it: a no-op)
            let mut indent = true;
            let starts: Vec<usize> = text
                .char_indices()
                .filter(|&(i, c)| {
                    indent = (indent || c == '\n') && c.is_whitespace();
                    !(l.comment[i] || indent && c != '\n')
                })
                .map(|(i, _)| i)
                .collect();
            let at = choose(&starts, |&i| region(&(i..i + 1)), rng)?;
            let len = text[at..].chars().next().map_or(1, char::len_utf8);
            Some(replace(l, kind, at..at + len, ""))
        }
        Kind::DeleteLine | Kind::DuplicateLine => {
            let idx = choose(&l.code_lines(), |&i| region(&l.lines[i]), rng)?;
            let r = l.lines[idx].clone();
            let whole = r.start..(r.end + 1).min(text.len());
            let mut bytes = text.as_bytes().to_vec();
            let verb = if kind == Kind::DeleteLine {
                bytes.drain(whole);
                "deleted"
            } else {
                let copy = format!("{}\n", &text[r.clone()]);
                bytes.splice(r.start..r.start, copy.bytes());
                "duplicated"
            };
            Some(Mutation {
                kind,
                line: idx + 1,
                field: l.field_at(r.start, true),
                detail: format!("{verb} `{}`", shown(&text[r])),
                bytes,
            })
        }
        Kind::Truncate => {
            let bytes: Vec<usize> = (0..text.len()).collect();
            let at = choose(&bytes, |&i| region(&(i..i + 1)), rng)?;
            let idx = l.line_of(at);
            let line_start = l.lines.get(idx).map_or(0, |r| r.start);
            let kept = String::from_utf8_lossy(&text.as_bytes()[line_start..at]).into_owned();
            Some(Mutation {
                kind,
                line: idx + 1,
                field: "cut".into(),
                detail: format!(
                    "cut at byte {at} of {}: the last line reads `{}`",
                    text.len(),
                    shown(&kept)
                ),
                bytes: text.as_bytes()[..at].to_vec(),
            })
        }
        // the mesh kinds are drawn by `mutate_mesh.rs`, never here
        _ => None,
    }
}

/// The file with `range` replaced by `new`, described by its line before and after.
fn replace(l: &Layout<'_>, kind: Kind, range: Range<usize>, new: &str) -> Mutation {
    let text = l.text;
    let idx = l.line_of(range.start);
    let line = l.lines[idx].clone();
    let before = l.line_text(idx);
    let mut bytes = Vec::with_capacity(text.len() + new.len());
    bytes.extend_from_slice(&text.as_bytes()[..range.start]);
    bytes.extend_from_slice(new.as_bytes());
    bytes.extend_from_slice(&text.as_bytes()[range.end..]);
    // the mutated line: from the line's start to the next line end after the edit
    let edit_end = range.start + new.len();
    let after_end = bytes[edit_end..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |o| edit_end + o);
    let after = String::from_utf8_lossy(&bytes[line.start..after_end]).into_owned();
    Mutation {
        kind,
        line: idx + 1,
        field: l.field_at(range.start, false),
        detail: format!("`{}` → `{}`", shown(before), shown(&after)),
        bytes,
    }
}

/// `token` × 10⁶ or × 10⁻⁶, written as the file would: integers stay integers.
fn scaled(token: &str, up: bool) -> Option<String> {
    let integer = !token.contains(['.', 'e', 'E']);
    if integer {
        let v: i128 = token.parse().ok()?;
        return Some(if up { v * 1_000_000 } else { v / 1_000_000 }.to_string());
    }
    let v: f64 = token.parse().ok()?;
    Some(format!("{:?}", if up { v * 1e6 } else { v * 1e-6 }))
}

/// A changed name: a typo, a case change, empty, another name of the file, or `NaN`.
fn renamed(name: &str, class: &[Range<usize>], text: &str, rng: &mut Rng) -> String {
    match rng.below(6) {
        0 => format!("{name}x"),
        1 => {
            let mut s = name.to_string();
            s.pop();
            s
        }
        2 => {
            let up = name.to_uppercase();
            if up == name {
                name.to_lowercase()
            } else {
                up
            }
        }
        3 => String::new(),
        4 => {
            let others: Vec<&str> = class
                .iter()
                .map(|r| &text[r.clone()])
                .filter(|s| *s != name)
                .collect();
            if others.is_empty() {
                format!("{name}{name}")
            } else {
                rng.pick(&others).to_string()
            }
        }
        _ => "NaN".to_string(),
    }
}

/// A line for a message: trimmed, at most 160 characters.
pub fn shown(s: &str) -> String {
    let t = s.trim();
    if t.chars().count() > 160 {
        let cut: String = t.chars().take(157).collect();
        format!("{cut}...")
    } else {
        t.to_string()
    }
}
