//! Test support shared by the cuff-tissue test binaries: the closed-form elasticity solutions the
//! finite elements are checked against, and the annulus those tests mesh.
#![allow(dead_code)] // each test binary uses a subset

pub mod closed_form;
pub mod fe;
