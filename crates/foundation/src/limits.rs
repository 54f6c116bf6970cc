//! Pressure limits that mean injury and comfort, and how far a pressure map is from each
//! (issue 24, item 3). Sources: `docs/sources.md` §3; what is reported where: `docs/limits.md`.
//!
//! The thresholds (skin pressure unless stated):
//!
//! ```text
//! capillary closing      p_cap  = 4.3 kPa (32 mmHg)             Landis 1930
//! cuff discomfort onset  p_dis  = 13.7 kPa                       Kermavnar et al. 2020 ¹
//! cuff pain onset        p_pain = 52.9 kPa (range 52.9–60.6)     Kermavnar et al. 2020 ¹
//! deep-tissue injury     P(t)   = 9 + 23 / (1 + exp(0.35 (t − 95))) kPa, t in minutes
//!                                                                Linder-Ganz et al. 2006
//! ```
//!
//! ¹ Values as stated in issue 24 from Kermavnar, O'Sullivan, de Eyto & O'Sullivan, Human Factors
//! 2020 62(3):475–488, for circumferential compression of the lower limbs; check against the full
//! text. The pain onset is taken at the lower end of the stated range.
//!
//! `P(t)` is the pressure–time cell-death threshold of rat skeletal muscle (Linder-Ganz,
//! Engelberg, Scheinowitz & Gefen, J Biomech 2006 39(14):2725–2732): 32 kPa tolerated for up to
//! about an hour, 9 kPa beyond about two, a sigmoid between, in the fitted form commonly quoted.
//! Check: `P(60 min) = 9 + 23 / (1 + e^−12.25) = 31.9999 kPa`, `P(120 min) = 9 + 23 / (1 +
//! e^8.75) = 9.0036 kPa`, and its midpoint `P(95 min) = 9 + 23/2 = 20.5 kPa`. It bounds the
//! pressure the *muscle* bears: compare it with the bone-surface pressure of the soft-tissue
//! rung; on the skin map it is drawn and measured as the nearest stand-in.
//!
//! Per map (cells of area `A_i`, pressure `p_i`, threshold `p*`):
//!
//! ```text
//! area above        A⁺ = Σ_{p_i > p*} A_i                (m²; strictly above, as the active
//!                                                         area counts p_i > 0)
//! share of the cuff A⁺ / Σ A_i
//! worst margin      m  = p* − max_i p_i                  (Pa; negative when exceeded)
//! ```
//!
//! No strain threshold is cited in this repository, so the tissue's largest compressive strain
//! is reported without a pass/fail band.

use cuff_geometry::cuff_grid::CellGrid;

/// Capillary closing pressure (Pa): 32 mmHg (Landis 1930; `docs/sources.md` §3).
pub const CAPILLARY_CLOSING_PA: f64 = 4.3e3;
/// Discomfort onset of a circumferential lower-limb cuff (Pa): 13.7 kPa (Kermavnar et al. 2020,
/// as stated in issue 24; check against the full text).
pub const DISCOMFORT_ONSET_PA: f64 = 13.7e3;
/// Pain onset of a circumferential lower-limb cuff (Pa): 52.9 kPa, the lower end of the stated
/// 52.9–60.6 kPa (Kermavnar et al. 2020, as stated in issue 24; check against the full text).
pub const PAIN_ONSET_PA: f64 = 52.9e3;
/// The upper end of the stated pain-onset range (Pa): 60.6 kPa.
pub const PAIN_ONSET_UPPER_PA: f64 = 60.6e3;
/// The deep-tissue-injury threshold's short-time plateau (Pa): 32 kPa (Linder-Ganz et al. 2006).
pub const DTI_SHORT_PA: f64 = 32.0e3;
/// Its long-time plateau (Pa): 9 kPa.
pub(crate) const DTI_LONG_PA: f64 = 9.0e3;
/// Its sigmoid's midpoint (s): 95 min.
pub(crate) const DTI_MIDPOINT_S: f64 = 95.0 * 60.0;
/// Its sigmoid's rate (per minute): 0.35.
pub(crate) const DTI_RATE_PER_MIN: f64 = 0.35;

/// The deep-tissue-injury pressure–time threshold `P(t)` (Pa) after `wear_time_s` of sustained
/// loading (module docs): 32 kPa for short times, 9 kPa beyond about two hours. A NaN time gives
/// the long-time plateau (the stricter one); a negative time is taken as 0.
pub fn dti_threshold_pa(wear_time_s: f64) -> f64 {
    if wear_time_s.is_nan() {
        return DTI_LONG_PA;
    }
    let t_min = wear_time_s.max(0.0) / 60.0;
    let x = DTI_RATE_PER_MIN * (t_min - DTI_MIDPOINT_S / 60.0);
    // exp overflows to +inf for long times: 23 / inf = 0, the plateau
    DTI_LONG_PA + (DTI_SHORT_PA - DTI_LONG_PA) / (1.0 + x.exp())
}

/// Which limit a measure is against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// Capillary closing, 4.3 kPa.
    CapillaryClosing,
    /// Cuff discomfort onset, 13.7 kPa.
    DiscomfortOnset,
    /// Cuff pain onset, 52.9 kPa.
    PainOnset,
    /// The deep-tissue-injury threshold at the scene's wear time.
    DeepTissueInjury,
}

impl Limit {
    /// Every limit, in increasing order of the fixed thresholds (the DTI one last).
    pub const ALL: [Limit; 4] = [
        Limit::CapillaryClosing,
        Limit::DiscomfortOnset,
        Limit::PainOnset,
        Limit::DeepTissueInjury,
    ];

    /// The threshold (Pa) after `wear_time_s` (only the DTI threshold depends on it).
    pub fn threshold_pa(self, wear_time_s: f64) -> f64 {
        match self {
            Limit::CapillaryClosing => CAPILLARY_CLOSING_PA,
            Limit::DiscomfortOnset => DISCOMFORT_ONSET_PA,
            Limit::PainOnset => PAIN_ONSET_PA,
            Limit::DeepTissueInjury => dti_threshold_pa(wear_time_s),
        }
    }
}

/// One map against one threshold (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitMeasure {
    /// Which limit.
    pub limit: Limit,
    /// Its threshold \[Pa\].
    pub threshold_pa: f64,
    /// Area of the cells strictly above it \[m²\].
    pub area_above_m2: f64,
    /// That area over the whole grid's area (0 for an empty grid).
    pub area_above_fraction: f64,
    /// `threshold − peak` \[Pa\]: negative when the peak exceeds the threshold.
    pub margin_pa: f64,
}

/// One map against every [`Limit`], in [`Limit::ALL`]'s order.
#[derive(Debug, Clone, PartialEq)]
pub struct MapLimits {
    /// The wear time the DTI threshold is taken at \[s\].
    pub wear_time_s: f64,
    /// One measure per limit, in [`Limit::ALL`]'s order.
    pub measures: [LimitMeasure; 4],
}

impl MapLimits {
    /// The measure against `limit`.
    pub fn get(&self, limit: Limit) -> &LimitMeasure {
        // `measures` is built in `Limit::ALL`'s order, which is the variants' declaration
        // order, so a variant's discriminant (0..4) is its index
        &self.measures[limit as usize]
    }
}

/// One map against `threshold_pa`: area above, its share, and the worst margin. Non-finite
/// pressures count as not above and do not set the peak.
pub fn measure(
    grid: &CellGrid,
    pressures_pa: &[f64],
    limit: Limit,
    threshold_pa: f64,
) -> LimitMeasure {
    let mut total = 0.0;
    let mut above = 0.0;
    let mut peak: f64 = 0.0;
    for (c, &p) in grid.cells.iter().zip(pressures_pa) {
        total += c.area_m2;
        if p.is_finite() {
            peak = peak.max(p);
            if p > threshold_pa {
                above += c.area_m2;
            }
        }
    }
    LimitMeasure {
        limit,
        threshold_pa,
        area_above_m2: above,
        area_above_fraction: if total > 0.0 { above / total } else { 0.0 },
        margin_pa: threshold_pa - peak,
    }
}

/// One map against every limit, the DTI threshold at `wear_time_s`.
pub fn map_limits(grid: &CellGrid, pressures_pa: &[f64], wear_time_s: f64) -> MapLimits {
    MapLimits {
        wear_time_s,
        measures: Limit::ALL.map(|l| measure(grid, pressures_pa, l, l.threshold_pa(wear_time_s))),
    }
}

/// The deep-tissue margin (Pa): the DTI threshold after `wear_time_s` less the bone-surface
/// pressure; negative when the bone's pressure exceeds it.
pub fn dti_margin_pa(bone_pressure_pa: f64, wear_time_s: f64) -> f64 {
    dti_threshold_pa(wear_time_s) - bone_pressure_pa
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuff_geometry::cuff_grid::CuffSurface;
    use cuff_geometry::math::Vec2;

    const MIN: f64 = 60.0;

    #[test]
    fn dti_threshold_has_its_plateaus_and_midpoint() {
        // P(95 min) = 9 + 23/2 exactly
        assert!((dti_threshold_pa(95.0 * MIN) - 20.5e3).abs() < 1e-9);
        // P(60) = 31.9999 kPa, P(120) = 9.0036 kPa (module docs)
        assert!((dti_threshold_pa(60.0 * MIN) - 32.0e3).abs() < 0.5);
        assert!((dti_threshold_pa(120.0 * MIN) - 9.0e3).abs() < 4.0);
        // the plateaus: short times 32 kPa, long times 9 kPa, never outside them
        assert!((dti_threshold_pa(0.0) - 32.0e3).abs() < 1e-6);
        assert_eq!(dti_threshold_pa(1e9), DTI_LONG_PA);
        assert_eq!(dti_threshold_pa(f64::INFINITY), DTI_LONG_PA);
        assert_eq!(dti_threshold_pa(f64::NAN), DTI_LONG_PA);
        assert!((dti_threshold_pa(-5.0) - dti_threshold_pa(0.0)).abs() < 1e-12);
        let mut last = f64::INFINITY;
        for k in 0..=600 {
            let p = dti_threshold_pa(f64::from(k) * MIN);
            assert!(
                (DTI_LONG_PA..=DTI_SHORT_PA).contains(&p) && p <= last,
                "t {k} min"
            );
            last = p;
        }
    }

    /// 4 arc × 2 axial cells of equal area on a 0.4 rad arc.
    fn grid() -> CellGrid {
        let s = CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: 0.1,
            facing_rad: 0.0,
            wrap_rad: 0.4,
            z_centre_m: 0.0,
            width_m: 0.02,
        };
        s.grid(4, 2).expect("grid")
    }

    #[test]
    fn area_above_a_threshold_is_the_sum_of_the_cells_above_it() {
        let g = grid();
        let a: Vec<f64> = g.cells.iter().map(|c| c.area_m2).collect();
        let total: f64 = a.iter().sum();
        // 0, 4.3 (not above: strictly), 5, 14, 60, 3, 13.7 (not above), 20 kPa
        let p = [0.0, 4.3e3, 5e3, 14e3, 60e3, 3e3, 13.7e3, 20e3];
        let m = map_limits(&g, &p, 3600.0);
        let cap = m.get(Limit::CapillaryClosing);
        assert_eq!(cap.area_above_m2, a[2] + a[3] + a[4] + a[6] + a[7]);
        assert_eq!(cap.area_above_fraction, cap.area_above_m2 / total);
        let dis = m.get(Limit::DiscomfortOnset);
        assert_eq!(dis.area_above_m2, a[3] + a[4] + a[7]);
        let pain = m.get(Limit::PainOnset);
        assert_eq!(pain.area_above_m2, a[4]);
        // DTI at 1 h: 31.9999 kPa, only the 60 kPa cell
        let dti = m.get(Limit::DeepTissueInjury);
        assert_eq!(dti.area_above_m2, a[4]);
        assert_eq!(dti.threshold_pa, dti_threshold_pa(3600.0));
        // nothing presses: no area, margin = threshold
        let none = map_limits(&g, &[0.0; 8], 3600.0);
        assert_eq!(none.get(Limit::PainOnset).area_above_m2, 0.0);
        assert_eq!(none.get(Limit::PainOnset).margin_pa, PAIN_ONSET_PA);
    }

    #[test]
    fn worst_margin_is_negative_only_when_the_peak_exceeds_the_threshold() {
        let g = grid();
        let p = [0.0, 4.3e3, 5e3, 14e3, 60e3, 3e3, 13.7e3, 20e3];
        let m = map_limits(&g, &p, 3600.0);
        // peak 60 kPa: above 4.3, 13.7, 52.9 and the DTI threshold
        for l in Limit::ALL {
            let x = m.get(l);
            assert!(x.margin_pa < 0.0, "{l:?}");
            assert_eq!(x.margin_pa, x.threshold_pa - 60e3);
        }
        // peak 10 kPa: below discomfort (+3.7 kPa), above capillary (−5.7 kPa)
        let low = map_limits(&g, &[10e3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 3600.0);
        assert!((low.get(Limit::DiscomfortOnset).margin_pa - 3.7e3).abs() < 1e-9);
        assert!((low.get(Limit::CapillaryClosing).margin_pa + 5.7e3).abs() < 1e-9);
        // a bone pressure of 20.7 kPa after 1 h is within the 32 kPa threshold, after 3 h not
        assert!(dti_margin_pa(20.7e3, 3600.0) > 0.0);
        assert!(dti_margin_pa(20.7e3, 3.0 * 3600.0) < 0.0);
        // a NaN pressure does not poison the measures
        let nan = map_limits(&g, &[f64::NAN, 5e3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 3600.0);
        let cap = nan.get(Limit::CapillaryClosing);
        assert!(cap.margin_pa.is_finite() && cap.area_above_m2 == g.cells[1].area_m2);
    }
}
