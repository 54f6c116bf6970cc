//! What two or more commands share, below every command (nothing here names one): files written
//! atomically (`output`), the plotting primitives (`plot`), the units shown to people (`units`),
//! a status in words (`status`), the `--threads` pool (`threads`), reading a scene with the
//! files beside it (`scan`), and the securing history and spring curves (`curves`, written by
//! `cuff run` and `cuff optimise`).

pub(crate) mod curves;
pub(crate) mod fidelity;
pub(crate) mod output;
pub(crate) mod plot;
pub(crate) mod scan;
pub(crate) mod status;
pub(crate) mod stl;
pub(crate) mod threads;
pub(crate) mod units;
