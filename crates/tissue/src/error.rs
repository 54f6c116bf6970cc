//! The crate's one error.

use thiserror::Error;

/// What can go wrong building or solving a tissue cross-section.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TissueError {
    /// A value outside its valid range.
    #[error("{field} = {value}: {valid}")]
    InvalidField {
        /// The field, as the caller names it.
        field: String,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// Outlines that cannot bound a tissue region (a bone outside the skin, bones touching).
    #[error("tissue cross-section: {0}")]
    Geometry(OutlineProblem),
    /// The mesher gave no usable mesh.
    #[error("tissue mesh: {0}")]
    Mesh(MeshProblem),
    /// The stiffness of one axial wavenumber could not be factorised.
    #[error("tissue stiffness at axial wavenumber {wavenumber_per_m} 1/m: {fault}")]
    Factorisation {
        /// The axial wavenumber `k` \[1/m\].
        wavenumber_per_m: f64,
        /// What the factoriser met.
        fault: FactorFault,
    },
}

/// Why the skin and bone outlines cannot bound a tissue region. Bones are numbered as given,
/// from 0.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OutlineProblem {
    /// No bone: the tissue is bonded to at least one.
    #[error("a tissue section needs at least one bone (the tissue is bonded to it)")]
    NoBone,
    /// The skin outline has a non-positive or non-finite size.
    #[error("the skin outline has a non-positive or non-finite size")]
    SkinMalformed,
    /// A bone outline has a non-positive or non-finite size.
    #[error("bone {bone}: non-positive or non-finite size")]
    BoneMalformed {
        /// The bone.
        bone: usize,
    },
    /// A bone is thinner than the mesh takes.
    #[error("bone {bone}: its section's radius (of the circle of its perimeter) is {:.3} mm, under the {:.1} mm the tissue mesh takes", radius_m * 1e3, min_radius_m * 1e3)]
    BoneTooThin {
        /// The bone.
        bone: usize,
        /// The radius of the circle of its perimeter \[m\].
        radius_m: f64,
        /// The smallest radius the mesh takes \[m\].
        min_radius_m: f64,
    },
    /// A bone reaches outside the skin.
    #[error("bone {bone} reaches outside the skin")]
    BoneOutsideSkin {
        /// The bone.
        bone: usize,
    },
    /// A bone comes closer to the skin than the thinnest tissue the mesh takes.
    #[error("bone {bone} is {:.2} mm from the skin: at least {:.2} mm of tissue is needed", gap_m * 1e3, min_gap_m * 1e3)]
    BoneNearSkin {
        /// The bone.
        bone: usize,
        /// Its distance from the skin \[m\].
        gap_m: f64,
        /// The thinnest tissue the mesh takes \[m\].
        min_gap_m: f64,
    },
    /// Two bones touch or overlap.
    #[error("bones {first} and {second} touch or overlap ({:.2} mm apart)", gap_m * 1e3)]
    BonesTouch {
        /// The bone given first.
        first: usize,
        /// The bone given later.
        second: usize,
        /// Their distance \[m\].
        gap_m: f64,
    },
}

/// Why the mesher or the assembly gave no usable mesh.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MeshProblem {
    /// The triangulation refused a point (`spade`'s reason).
    #[error("{0:?}")]
    Insertion(spade::InsertionError),
    /// An outline's sampled edge crosses an edge already in the mesh (an outline that crosses
    /// itself or another between its samples): the section is not a set of simple, disjoint
    /// loops at this spacing.
    #[error(
        "the outline edge from ({:.2}, {:.2}) mm crosses another outline edge: the section's \
         outlines are not simple, disjoint loops at this spacing",
        from_m[0] * 1e3, from_m[1] * 1e3
    )]
    OutlinesCross {
        /// The start of the edge that could not be added (m, section frame).
        from_m: [f64; 2],
    },
    /// The refinement stopped at its cap of added points.
    #[error("the refinement stopped at {max_points} added points; use a coarser mesh")]
    RefinementStopped {
        /// The cap of added (Steiner) points.
        max_points: usize,
    },
    /// Every node is on a bone: nothing is free to move.
    #[error("every node is on a bone")]
    AllFixed,
    /// The sparse stiffness could not be built (`faer`'s reason).
    #[error("{0:?}")]
    Assembly(faer::sparse::CreationError),
    /// The symbolic factorisation could not be made (`faer`'s reason).
    #[error("{0:?}")]
    Symbolic(faer::sparse::FaerError),
}

/// What the numeric Cholesky factorisation met (`faer`'s reason, in its words).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum FactorFault {
    /// A pivot was not positive: the stiffness is not positive definite.
    #[error("NonPositivePivot {{ index: {index} }}")]
    NonPositivePivot {
        /// The pivot's index (in the AMD ordering).
        index: usize,
    },
}

impl From<faer::linalg::solvers::LltError> for FactorFault {
    fn from(e: faer::linalg::solvers::LltError) -> Self {
        match e {
            faer::linalg::solvers::LltError::NonPositivePivot { index } => {
                FactorFault::NonPositivePivot { index }
            }
        }
    }
}

pub(crate) fn invalid(field: &str, value: f64, valid: &str) -> TissueError {
    TissueError::InvalidField {
        field: field.into(),
        value,
        valid: valid.into(),
    }
}
