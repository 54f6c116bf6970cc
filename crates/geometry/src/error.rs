//! The geometry crate's one error type.

/// What can go wrong when building geometry from (already validated) parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A limb needs at least one cross-section station.
    #[error("the limb has no cross-section stations: give at least one")]
    NoStations,
    /// Stations must be strictly increasing along the axis.
    #[error(
        "limb stations must be in strictly increasing axial order (station {index} at {z_m} m)"
    )]
    StationOrder { index: usize, z_m: f64 },
    /// A length that must be positive was not.
    #[error("{what} must be positive and finite, got {value}")]
    NonPositive { what: &'static str, value: f64 },
    /// A grid needs at least one cell each way.
    #[error("a cell grid needs at least one cell around the arc and along the axis (got {n_arc} x {n_axial})")]
    EmptyGrid { n_arc: usize, n_axial: usize },
    /// A solid's wrap angle must lie strictly between 0 and a full turn.
    #[error("the wrap angle must lie in (0, 2π) rad, i.e. (0, 360)°, got {wrap_rad} rad")]
    WrapOutOfRange { wrap_rad: f64 },
    /// A value that must be a finite number was not.
    #[error("{what} must be finite, got {value}")]
    NotFinite { what: &'static str, value: f64 },
    /// A solid between two concentric radii needs `0 < inner < outer`.
    #[error("the inner radius ({inner_m} m) must be positive and smaller than the outer radius ({outer_m} m): check the shell radius against the foam thickness")]
    RadiiOrder { inner_m: f64, outer_m: f64 },
    /// The edge flare (fillet) radius must fit inside the shell's section.
    #[error("the edge flare radius must lie in [0, {max_m}) m (below the shell thickness and half the cuff width), got {flare_m} m")]
    FlareOutOfRange { flare_m: f64, max_m: f64 },
    /// The chord tolerance asked for more segments than a mesh may have.
    #[error("a chord tolerance of {tolerance_m} m needs {segments} segments (at most {max} allowed): use a coarser tolerance")]
    MeshTooFine {
        tolerance_m: f64,
        segments: f64,
        max: usize,
    },
    /// Encoding a mesh as STL failed.
    #[error("cannot encode the mesh as STL: {message}")]
    StlWrite { message: String },
    /// A feature of a printable solid is below the smallest printable size.
    #[error("{what} is {value_m} m, under the smallest printable feature ({min_m} m)")]
    TooSmall {
        what: &'static str,
        value_m: f64,
        min_m: f64,
    },
}
