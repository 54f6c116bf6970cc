//! `--fidelity Fast|Balanced|Reference` of `cuff validate` and `cuff population`: the scene's
//! resolution and the foundations' fidelity, one argument for both.

use cuff_foundation::Fidelity;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FidelityArg {
    #[value(name = "Fast")]
    Fast,
    #[value(name = "Balanced")]
    Balanced,
    #[value(name = "Reference")]
    Reference,
}

impl From<FidelityArg> for cuff_strap::scene::Resolution {
    fn from(f: FidelityArg) -> Self {
        match f {
            FidelityArg::Fast => Self::Fast,
            FidelityArg::Balanced => Self::Balanced,
            FidelityArg::Reference => Self::Reference,
        }
    }
}

impl From<FidelityArg> for Fidelity {
    fn from(f: FidelityArg) -> Self {
        match f {
            FidelityArg::Fast => Fidelity::Fast,
            FidelityArg::Balanced => Fidelity::Balanced,
            FidelityArg::Reference => Fidelity::Reference,
        }
    }
}
