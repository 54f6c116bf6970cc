//! Units shown to people. SI inside; these are the only conversions on the way out.

pub const KPA_PER_MMHG: f64 = 0.133_322_4;

pub fn kpa(pa: f64) -> f64 {
    pa * 1e-3
}
pub fn mm(m: f64) -> f64 {
    m * 1e3
}
pub fn mmhg(pa: f64) -> f64 {
    pa * 1e-3 / KPA_PER_MMHG
}
