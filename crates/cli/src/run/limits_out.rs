//! The injury and comfort limits of `cuff_foundation::limits` as `summary.json` writes them and
//! as the text of `cuff run` prints them (`docs/limits.md`): the thresholds once per run, and
//! per cuff, for the secured state and each load case, the area above each threshold and the
//! worst margin.

use cuff_foundation::limits::{
    dti_threshold_pa, Limit, LimitMeasure, MapLimits, CAPILLARY_CLOSING_PA, DISCOMFORT_ONSET_PA,
    PAIN_ONSET_PA, PAIN_ONSET_UPPER_PA,
};
use serde::Serialize;

/// Pa → kPa by division, so that the stated thresholds print as written (13.7, not
/// 13.700000000000001).
fn kpa(pa: f64) -> f64 {
    pa / 1e3
}

/// The thresholds a run is measured against (kPa), and the wear time the deep-tissue one is for.
#[derive(Debug, Serialize)]
pub struct LimitsSummary {
    /// How long the cuff is worn without relief (the scene's `wear_time_h`).
    pub wear_time_h: f64,
    /// Capillary closing, 32 mmHg (Landis 1930).
    pub capillary_closing_kpa: f64,
    /// Cuff discomfort onset (Kermavnar et al. 2020, as stated in issue 24).
    pub discomfort_onset_kpa: f64,
    /// Cuff pain onset, the lower end of the stated range.
    pub pain_onset_kpa: f64,
    /// The upper end of the stated pain-onset range.
    pub pain_onset_upper_kpa: f64,
    /// The deep-tissue-injury threshold at the wear time (Linder-Ganz et al. 2006).
    pub dti_threshold_kpa: f64,
}

impl LimitsSummary {
    /// The thresholds at `wear_time_s`.
    pub fn at(wear_time_s: f64) -> LimitsSummary {
        LimitsSummary {
            wear_time_h: wear_time_s / 3600.0,
            capillary_closing_kpa: kpa(CAPILLARY_CLOSING_PA),
            discomfort_onset_kpa: kpa(DISCOMFORT_ONSET_PA),
            pain_onset_kpa: kpa(PAIN_ONSET_PA),
            pain_onset_upper_kpa: kpa(PAIN_ONSET_UPPER_PA),
            dti_threshold_kpa: kpa(dti_threshold_pa(wear_time_s)),
        }
    }
}

/// One map against one threshold.
#[derive(Debug, Serialize)]
pub struct MeasureSummary {
    pub threshold_kpa: f64,
    /// Area of the cells strictly above the threshold (mm²).
    pub area_above_mm2: f64,
    /// That area as a share of the cuff's whole foam surface (%).
    pub area_above_pct: f64,
    /// Threshold less the map's peak (kPa): negative when the peak exceeds it.
    pub margin_kpa: f64,
}

impl From<&LimitMeasure> for MeasureSummary {
    fn from(m: &LimitMeasure) -> MeasureSummary {
        MeasureSummary {
            threshold_kpa: kpa(m.threshold_pa),
            area_above_mm2: m.area_above_m2 * 1e6,
            area_above_pct: 100.0 * m.area_above_fraction,
            margin_kpa: kpa(m.margin_pa),
        }
    }
}

/// One cuff's map against every limit.
#[derive(Debug, Serialize)]
pub struct CuffLimitsSummary {
    pub capillary_closing: MeasureSummary,
    pub discomfort_onset: MeasureSummary,
    pub pain_onset: MeasureSummary,
    /// Against the deep-tissue-injury threshold at the wear time (the skin's pressure as the
    /// stand-in for the muscle's; on the soft-tissue rung see `deep_tissue.dti_margin_kpa`).
    pub deep_tissue_injury: MeasureSummary,
}

impl From<&MapLimits> for CuffLimitsSummary {
    fn from(l: &MapLimits) -> CuffLimitsSummary {
        CuffLimitsSummary {
            capillary_closing: l.get(Limit::CapillaryClosing).into(),
            discomfort_onset: l.get(Limit::DiscomfortOnset).into(),
            pain_onset: l.get(Limit::PainOnset).into(),
            deep_tissue_injury: l.get(Limit::DeepTissueInjury).into(),
        }
    }
}

impl CuffLimitsSummary {
    /// The measures in [`Limit::ALL`]'s order.
    fn all(&self) -> [&MeasureSummary; 4] {
        [
            &self.capillary_closing,
            &self.discomfort_onset,
            &self.pain_onset,
            &self.deep_tissue_injury,
        ]
    }
}

/// A margin for the table: `+3.7` within, `-5.7!` exceeded.
fn margin_text(m: &MeasureSummary) -> String {
    if m.margin_kpa < 0.0 {
        format!("{:+.1}!", m.margin_kpa)
    } else {
        format!("{:+.1}", m.margin_kpa)
    }
}

/// One row of the limits table: the area above each threshold (% of the cuff) and the worst
/// margin to each (kPa).
fn row(o: &mut String, label: &str, cuff: &str, w: usize, l: &CuffLimitsSummary) {
    use std::fmt::Write;
    let _ = write!(o, "{label:<34} {cuff:<w$}");
    for m in l.all() {
        let _ = write!(o, " {:>7.1}% {:>8}", m.area_above_pct, margin_text(m));
    }
    let _ = writeln!(o);
}

/// One row of the limits table: `(state label, cuff name, its measures)`; the label is empty on
/// a state's later cuffs.
pub type Row<'a> = (&'a str, &'a str, &'a CuffLimitsSummary);

/// A soft-tissue cuff's deep-tissue answers against the DTI threshold (kPa).
pub struct DeepRow<'a> {
    pub cuff: &'a str,
    pub bone_pressure_kpa: f64,
    pub dti_threshold_kpa: f64,
    pub dti_margin_kpa: f64,
    pub max_compressive_strain: f64,
}

/// The text section: the thresholds `t`, then one row per cuff and state (the area above each
/// threshold and the margin to it; `!` marks an exceeded threshold), then the deep-tissue lines.
pub fn render_text(
    o: &mut String,
    t: &LimitsSummary,
    rows: &[Row<'_>],
    deep: &[DeepRow<'_>],
    w: usize,
) {
    use std::fmt::Write;
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "limits (wear time {:.1} h): capillary closing {:.1} kPa, discomfort onset {:.1} kPa, pain onset {:.1}–{:.1} kPa, deep-tissue injury {:.1} kPa at {:.1} h",
        t.wear_time_h,
        t.capillary_closing_kpa,
        t.discomfort_onset_kpa,
        t.pain_onset_kpa,
        t.pain_onset_upper_kpa,
        t.dti_threshold_kpa,
        t.wear_time_h
    );
    let _ = writeln!(
        o,
        "{:<34} {:<w$} {:>17} {:>17} {:>17} {:>17}",
        "state (area above, margin kPa)",
        "cuff",
        format!(">{:.1} kPa", t.capillary_closing_kpa),
        format!(">{:.1} discomfort", t.discomfort_onset_kpa),
        format!(">{:.1} pain", t.pain_onset_kpa),
        format!(">{:.1} DTI", t.dti_threshold_kpa),
    );
    for (label, cuff, l) in rows {
        row(o, label, cuff, w, l);
    }
    for d in deep {
        let _ = writeln!(
            o,
            "{}: bone-surface pressure {:.2} kPa against the deep-tissue-injury threshold {:.1} kPa at {:.1} h: margin {:+.2} kPa{}; largest compressive tissue strain {:.1} % (no strain threshold is cited: no pass/fail band)",
            d.cuff,
            d.bone_pressure_kpa,
            d.dti_threshold_kpa,
            t.wear_time_h,
            d.dti_margin_kpa,
            if d.dti_margin_kpa < 0.0 { " — EXCEEDED" } else { "" },
            100.0 * d.max_compressive_strain
        );
    }
}
