//! The geometry crate's one error type.

/// What can go wrong when building geometry from (already validated) parameters. Every variant
/// carries the offending value and what it should have been.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A limb needs at least one cross-section station.
    #[error("the limb has no cross-section stations: give at least one")]
    NoStations,
    /// Stations must be strictly increasing along the axis, at least
    /// [`MIN_LIMB_FEATURE_M`](crate::limb::MIN_LIMB_FEATURE_M) apart.
    #[error(
        "limb stations must be in strictly increasing axial order, at least {} m apart (station {index} at {} m, the one before at {} m)", num(*.min_spacing_m), num(*.z_m), num(*.previous_z_m)
    )]
    StationOrder {
        /// Index of the offending station.
        index: usize,
        /// Its axial position (m).
        z_m: f64,
        /// The axial position of the station before it (m).
        previous_z_m: f64,
        /// The smallest spacing accepted (m).
        min_spacing_m: f64,
    },
    /// A limb dimension is not finite or lies outside the range a limb can have.
    #[error("{what} of limb station {index} is {} m: it must be finite and within [{}, {}] m", num(*.value_m), num(*.min_m), num(*.max_m))]
    StationOutOfRange {
        /// Which dimension (`"semi-axis a"`, `"semi-axis b"`, `"axial position"`).
        what: &'static str,
        /// Index of the offending station.
        index: usize,
        /// The value given (m).
        value_m: f64,
        /// Smallest accepted value (m).
        min_m: f64,
        /// Largest accepted value (m).
        max_m: f64,
    },
    /// A length is not finite or lies outside its accepted range.
    #[error("{what} is {} m: it must be finite and within [{}, {}] m", num(*.value_m), num(*.min_m), num(*.max_m))]
    LengthOutOfRange {
        /// Which length.
        what: &'static str,
        /// The value given (m).
        value_m: f64,
        /// Smallest accepted value (m).
        min_m: f64,
        /// Largest accepted value (m).
        max_m: f64,
    },
    /// A length that must be positive was not.
    #[error("{what} must be positive and finite, got {}", num(*.value))]
    NonPositive {
        /// Which quantity.
        what: &'static str,
        /// The value given (SI).
        value: f64,
    },
    /// A grid needs at least one cell each way.
    #[error("a cell grid needs at least one cell around the arc and along the axis (got {n_arc} x {n_axial})")]
    EmptyGrid {
        /// Cells around the arc.
        n_arc: usize,
        /// Cells along the axis.
        n_axial: usize,
    },
    /// A grid may not have more than [`MAX_CELLS`](crate::cuff_grid::MAX_CELLS) cells.
    #[error("a cell grid of {n_arc} x {n_axial} cells is more than the {max} allowed: use a coarser resolution")]
    GridTooLarge {
        /// Cells around the arc.
        n_arc: usize,
        /// Cells along the axis.
        n_axial: usize,
        /// The most cells allowed.
        max: usize,
    },
    /// A solid's wrap angle must lie strictly between 0 and a full turn.
    #[error("the wrap angle must lie in (0, 2π) rad, i.e. (0, 360)°, got {} rad", num(*.wrap_rad))]
    WrapOutOfRange {
        /// The wrap angle given (rad).
        wrap_rad: f64,
    },
    /// A value that must be a finite number was not.
    #[error("{what} must be finite, got {}", num(*.value))]
    NotFinite {
        /// Which quantity.
        what: &'static str,
        /// The value given (SI).
        value: f64,
    },
    /// A solid between two concentric radii needs `0 < inner < outer`.
    #[error("the inner radius ({} m) must be positive and smaller than the outer radius ({} m): check the shell radius against the foam thickness", num(*.inner_m), num(*.outer_m))]
    RadiiOrder {
        /// The inner radius given (m).
        inner_m: f64,
        /// The outer radius given (m).
        outer_m: f64,
    },
    /// The edge flare (fillet) radius must fit inside the shell's section.
    #[error("the edge flare radius must lie in [0, {}) m (below the shell thickness and half the cuff width), got {} m", num(*.max_m), num(*.flare_m))]
    FlareOutOfRange {
        /// The flare radius given (m).
        flare_m: f64,
        /// The bound it must stay below (m).
        max_m: f64,
    },
    /// The chord tolerance asked for more segments than a mesh may have.
    #[error("a chord tolerance of {} m needs {} segments (at most {max} allowed): use a coarser tolerance", num(*.tolerance_m), num(*.segments))]
    MeshTooFine {
        /// The chord tolerance given (m).
        tolerance_m: f64,
        /// The segments (or vertices) it would need.
        segments: f64,
        /// The most allowed.
        max: usize,
    },
    /// Encoding a mesh as STL failed.
    #[error("cannot encode the mesh as STL: {message}")]
    StlWrite {
        /// The encoder's message.
        message: String,
    },
    /// A feature of a printable solid is below the smallest printable size.
    #[error("{what} is {} m, under the smallest printable feature ({} m)", num(*.value_m), num(*.min_m))]
    TooSmall {
        /// Which feature.
        what: &'static str,
        /// Its size (m).
        value_m: f64,
        /// The smallest printable feature (m).
        min_m: f64,
    },
    /// A mesh file could not be parsed.
    #[error("cannot read the {format} mesh{}: {message}", at_line(*.line))]
    MeshParse {
        /// The file format.
        format: crate::mesh::MeshFormat,
        /// The line (1-based) where the parser stopped, when it says.
        line: Option<usize>,
        /// What the parser said.
        message: String,
    },
    /// A mesh vertex has a coordinate that is not a finite number.
    #[error("vertex {vertex} of the {format} mesh has a coordinate that is not a finite number: the file is damaged")]
    MeshNotFinite {
        /// The file format.
        format: crate::mesh::MeshFormat,
        /// Index (0-based) of the vertex, in the order the file gives them.
        vertex: usize,
    },
    /// A face names a vertex the file does not have.
    #[error("face {face} of the {format} mesh uses vertex {index}, but the file has {vertices} vertices")]
    MeshIndexOutOfRange {
        /// The file format.
        format: crate::mesh::MeshFormat,
        /// Index (0-based) of the face.
        face: usize,
        /// The vertex index it gives.
        index: i64,
        /// How many vertices the file has.
        vertices: usize,
    },
    /// A mesh has no triangle (none in the file, or none left after dropping degenerate ones).
    #[error("the {format} mesh has no usable triangle: {why}")]
    MeshEmpty {
        /// The file format.
        format: crate::mesh::MeshFormat,
        /// Why (`"the file holds none"`, `"all are degenerate"`).
        why: &'static str,
    },
    /// A mesh has more triangles than a scan may have.
    #[error(
        "the mesh has {triangles} triangles (about {} MB to load), more than the {max} allowed (about {} MB): decimate the scan",
        crate::mesh::scan_memory_estimate_mb(*.triangles),
        crate::mesh::scan_memory_estimate_mb(*.max)
    )]
    MeshTooLarge {
        /// Triangles in the file.
        triangles: usize,
        /// The most allowed.
        max: usize,
    },
    /// A limb mesh's size says its units are not the ones given.
    #[error("the limb mesh read in {given} is {} m across, but a limb is {} to {} m long: {}", num(*.extent_m), num(*.min_m), num(*.max_m), units_hint(.fits))]
    MeshUnits {
        /// The largest side of the mesh's bounding box, read in the given units (m).
        extent_m: f64,
        /// The units the mesh was read in.
        given: crate::mesh::LengthUnit,
        /// The units in which its size is a limb's (empty if none).
        fits: Vec<crate::mesh::LengthUnit>,
        /// The shortest limb accepted (m).
        min_m: f64,
        /// The longest limb accepted (m).
        max_m: f64,
    },
    /// The skin of a scan has no limb axis to fit.
    #[error("cannot fit a limb axis to the skin of the scan: {why}; give the axis by `Landmarks`")]
    SkinDegenerate {
        /// What is wrong with the skin.
        why: &'static str,
    },
    /// The axis landmarks are too close to define an axis.
    #[error("the distal and proximal landmarks are {} m apart: they must be at least {} m apart (a limb segment's length)", num(*.distance_m), num(*.min_m))]
    LandmarksTooClose {
        /// Their distance (m).
        distance_m: f64,
        /// The smallest distance accepted (m).
        min_m: f64,
    },
    /// The anterior direction is (nearly) along the limb axis, so it gives no direction around it.
    #[error("the anterior direction ({}, {}, {}) is {}° from the limb axis: it must be at least {}° from it (give a direction across the limb)", num(.anterior[0]), num(.anterior[1]), num(.anterior[2]), num(*.angle_deg), num(*.min_deg))]
    AnteriorAlongAxis {
        /// The anterior direction given (scan coordinates).
        anterior: [f64; 3],
        /// Its angle to the axis (degrees; NaN if it is zero or not finite).
        angle_deg: f64,
        /// The smallest angle accepted (degrees).
        min_deg: f64,
    },
    /// A crop along the limb axis keeps none of the skin.
    #[error("the crop from {} m to {} m along the limb axis keeps none of the skin, which spans {} m to {} m from the frame's origin", num(*.from_m), num(*.to_m), num(*.skin_from_m), num(*.skin_to_m))]
    CropEmpty {
        /// The crop's start (m from the origin along `z`).
        from_m: f64,
        /// The crop's end (m).
        to_m: f64,
        /// The lowest skin triangle centroid (m).
        skin_from_m: f64,
        /// The highest skin triangle centroid (m).
        skin_to_m: f64,
    },
    /// The skin is not star-shaped about the segment axis at a place: a ray from the axis
    /// enters the skin, or leaves it and meets it again, so `r(θ, z)` is not one radius.
    #[error("the skin is not star-shaped about the limb axis at height {:.1} mm, angle {:.1}°: {why} (crop the scan to the segment, or give the axis by `Landmarks`)", .z_m * 1e3, .theta_deg)]
    ScanNotStarShaped {
        /// Height along the segment axis (m, in the limb's `z`).
        z_m: f64,
        /// Angle round the axis from anterior (`x`) toward `y` (degrees).
        theta_deg: f64,
        /// What the ray found.
        why: String,
    },
    /// A hole of the scan (no skin along rays from the axis) is too large to bridge where a
    /// cuff lies on it.
    #[error("the scan has a hole of {:.1} mm under the cuff, at heights {:.1} to {:.1} mm and angles {:.0}° to {:.0}° (holes up to {:.1} mm are bridged): rescan that area or move the cuff", .size_m * 1e3, .z_from_m * 1e3, .z_to_m * 1e3, .theta_from_deg, .theta_to_deg, .max_bridge_m * 1e3)]
    ScanHoleUnderCuff {
        /// The hole's size: the larger of its arc length and its axial extent (m).
        size_m: f64,
        /// Its lowest height (m).
        z_from_m: f64,
        /// Its highest height (m).
        z_to_m: f64,
        /// Its first angle (degrees, counter-clockwise from anterior).
        theta_from_deg: f64,
        /// Its last angle (degrees).
        theta_to_deg: f64,
        /// The largest hole bridged (m).
        max_bridge_m: f64,
    },
    /// A scan's ray-cast index could not be built.
    #[error("the scanned skin cannot be indexed for ray casts: {why}")]
    ScanIndex {
        /// What the mesh library reported.
        why: String,
    },
    /// A surface patch needs at least two samples each way.
    #[error("a surface patch needs at least 2 samples around the arc (u) and 2 along the axis (v), got {n_u} x {n_v}")]
    PatchSamples {
        /// Samples around the arc.
        n_u: usize,
        /// Samples along the axis.
        n_v: usize,
    },
    /// A surface patch may not have more than
    /// [`MAX_PATCH_SAMPLES`](crate::freeform_solid::MAX_PATCH_SAMPLES) samples.
    #[error("a surface patch of {n_u} x {n_v} samples is more than the {max} allowed: sample it more coarsely")]
    PatchTooLarge {
        /// Samples around the arc.
        n_u: usize,
        /// Samples along the axis.
        n_v: usize,
        /// The most samples allowed.
        max: usize,
    },
    /// A surface patch's point or normal list does not have `n_u · n_v` entries.
    #[error("the surface patch has {len} {what}, but {n_u} x {n_v} samples need {}", .n_u * .n_v)]
    PatchLength {
        /// Which list (`"points"`, `"normals"`).
        what: &'static str,
        /// Its length.
        len: usize,
        /// Samples around the arc.
        n_u: usize,
        /// Samples along the axis.
        n_v: usize,
    },
    /// A surface patch's point or normal has a coordinate that is not a finite number.
    #[error("the {what} of the surface patch at sample u = {u}, v = {v} has a coordinate that is not a finite number")]
    PatchNotFinite {
        /// Which (`"point"`, `"normal"`).
        what: &'static str,
        /// Sample index around the arc.
        u: usize,
        /// Sample index along the axis.
        v: usize,
    },
    /// A surface patch's normal is not a unit vector.
    #[error("the normal of the surface patch at sample u = {u}, v = {v} has length {}: it must be a unit vector (within {})", num(*.length), num(*.tolerance))]
    PatchNormalNotUnit {
        /// Sample index around the arc.
        u: usize,
        /// Sample index along the axis.
        v: usize,
        /// Its length.
        length: f64,
        /// The accepted deviation from 1.
        tolerance: f64,
    },
    /// A quad of a surface patch has no area, or is turned over against the patch's first quad
    /// (its normals point to the other side of the surface).
    #[error("the surface patch's quad between samples u = {u}..{}, v = {v}..{} is degenerate or turned over (its normals point to the other side of the surface than at u = 0, v = 0): check the samples there", .u + 1, .v + 1)]
    PatchDegenerate {
        /// Sample index around the arc of the quad's first corner.
        u: usize,
        /// Sample index along the axis of the quad's first corner.
        v: usize,
    },
    /// The two offsets of a solid are not `0 ≤ inner < outer`, at least the smallest printable
    /// feature apart.
    #[error("the offsets of a solid must be finite with 0 ≤ inner < outer and at least {} m apart, got inner {} m, outer {} m", num(*.min_m), num(*.inner_m), num(*.outer_m))]
    OffsetOrder {
        /// The inner offset given (m).
        inner_m: f64,
        /// The outer offset given (m).
        outer_m: f64,
        /// The smallest thickness accepted (m).
        min_m: f64,
    },
    /// Offsetting the surface folds it: neighbouring offset points cross.
    #[error("offsetting the surface by {} to {} m folds it at the quad between samples u = {u}..{}, v = {v}..{}: from an offset of {} m on, neighbouring offset points cross (the offset exceeds the surface's radius of curvature there); make the layer thinner or smooth the surface there", num(*.inner_m), num(*.outer_m), .u + 1, .v + 1, num(*.fold_m))]
    OffsetFolds {
        /// Sample index around the arc of the quad's first corner.
        u: usize,
        /// Sample index along the axis of the quad's first corner.
        v: usize,
        /// The inner offset asked for (m).
        inner_m: f64,
        /// The outer offset asked for (m).
        outer_m: f64,
        /// The offset from which the quad is folded (m).
        fold_m: f64,
    },
    /// A side wall of an offset solid has a triangle with (nearly) no area.
    #[error("the side wall of the offset solid at boundary sample u = {u}, v = {v} has a triangle of {} m², under the smallest printable {} m²: check the patch's edge there", num(*.area_m2), num(*.min_m2))]
    SideWallDegenerate {
        /// Sample index around the arc.
        u: usize,
        /// Sample index along the axis.
        v: usize,
        /// The triangle's area (m²).
        area_m2: f64,
        /// The smallest area accepted (m²).
        min_m2: f64,
    },
}

/// ` at line N` when the line is known.
fn at_line(line: Option<usize>) -> String {
    line.map(|l| format!(" at line {l}")).unwrap_or_default()
}

/// What to tell a user whose mesh has a size no limb has.
fn units_hint(fits: &[crate::mesh::LengthUnit]) -> String {
    match fits {
        [] => "no unit makes it a limb: check the file".to_owned(),
        [one] => format!("set `units: {one}`"),
        many => {
            let names: Vec<String> = many.iter().map(|u| format!("`units: {u}`")).collect();
            format!("set one of {}", names.join(", "))
        }
    }
}

/// A number for a message: plain when it reads well (`0.038`, `400`), in exponent form when it
/// is very large or very small (`1e305`, `1e-6`) so the message stays one readable line.
fn num(x: f64) -> String {
    let ax = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&ax) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
