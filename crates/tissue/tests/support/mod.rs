//! Test support shared by the cuff-tissue test binaries: the closed-form elasticity solutions the
//! finite elements are checked against.
#![allow(dead_code)] // each test binary uses a subset

pub mod closed_form;
