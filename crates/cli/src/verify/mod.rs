//! The commands that check the models: `cuff validate` (the model ladder against Hertz, the
//! thesis' Table 8.1 and the finite-element cases, `validate`), `cuff indent` (one indentation
//! experiment, `indent`) and `cuff bench` (speed against accuracy, `bench`).

pub(crate) mod bench;
pub(crate) mod indent;
pub(crate) mod validate;
