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
}
