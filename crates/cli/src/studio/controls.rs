//! The studio's controls: the fields of a scene an orthotist adjusts (per cuff its position,
//! width, wrap, facing, shell radius or standoff, foam layers' thickness and edge flare; per
//! strap its tension), read from and written into the raw scene. The values are checked by the
//! scene validator itself, after they are set, so a bad one is refused with its message.

use cuff_strap::scene::{CuffFile, SceneFile, ShapeFile};
use serde::Serialize;

/// One number input.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Control {
    /// Where it writes: `cuff.<i>.<field>`, `cuff.<i>.foam.<k>.thickness_mm`, `strap.<j>.tension_n`.
    pub key: String,
    pub label: String,
    pub unit: &'static str,
    pub step: f64,
    pub value: f64,
}

/// The controls of one cuff or strap.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Group {
    pub title: String,
    pub controls: Vec<Control>,
}

fn control(key: String, label: &str, unit: &'static str, step: f64, value: f64) -> Control {
    Control {
        key,
        label: label.to_string(),
        unit,
        step,
        value,
    }
}

/// The standoff a cuff is mounted with: a conforming shell's, or the arc's (default 0).
fn standoff_mm(c: &CuffFile) -> f64 {
    match &c.shape {
        Some(ShapeFile::Conforming { standoff_mm, .. }) => *standoff_mm,
        None => c.standoff_mm.unwrap_or(0.0),
    }
}

fn cuff_group(i: usize, c: &CuffFile) -> Group {
    let k = |f: &str| format!("cuff.{i}.{f}");
    let mut v = vec![
        control(k("axial_mm"), "position (axial)", "mm", 1.0, c.axial_mm),
        control(k("width_mm"), "width", "mm", 1.0, c.width_mm),
        control(k("wrap_angle_deg"), "wrap", "°", 1.0, c.wrap_angle_deg),
        control(
            k("facing_angle_deg"),
            "facing",
            "°",
            1.0,
            c.facing_angle_deg,
        ),
    ];
    if let Some(r) = c.shell_radius_mm {
        v.push(control(k("shell_radius_mm"), "shell radius", "mm", 0.5, r));
    }
    v.push(control(
        k("standoff_mm"),
        "standoff",
        "mm",
        0.1,
        standoff_mm(c),
    ));
    v.push(control(
        k("edge_flare_mm"),
        "edge flare radius",
        "mm",
        0.5,
        c.edge_flare_mm.unwrap_or(0.0),
    ));
    for (n, layer) in c.foam.iter().enumerate() {
        let label = match &layer.material {
            Some(m) => format!("foam {} ({m}) thickness", n + 1),
            None => format!("foam {} thickness", n + 1),
        };
        v.push(control(
            k(&format!("foam.{n}.thickness_mm")),
            &label,
            "mm",
            0.5,
            layer.thickness_mm,
        ));
    }
    Group {
        title: format!("cuff {:?}", c.name),
        controls: v,
    }
}

/// Every control of `raw`, grouped by cuff and strap.
pub(crate) fn groups(raw: &SceneFile) -> Vec<Group> {
    let mut g: Vec<Group> = raw
        .cuffs
        .iter()
        .enumerate()
        .map(|(i, c)| cuff_group(i, c))
        .collect();
    for (j, s) in raw.straps.iter().enumerate() {
        let name = s
            .name
            .clone()
            .unwrap_or_else(|| format!("strap {}", s.cuff));
        g.push(Group {
            title: format!("strap {name:?}"),
            controls: vec![control(
                format!("strap.{j}.tension_n"),
                "tension",
                "N",
                0.5,
                s.tension_n,
            )],
        });
    }
    g
}

/// `opt` set to `value`, left unset when it was unset and `value` is its default.
fn set_optional(opt: &mut Option<f64>, value: f64, default: f64) {
    if opt.is_some() || value != default {
        *opt = Some(value);
    }
}

fn unknown(key: &str) -> String {
    format!("no control {key:?}")
}

fn apply_cuff(c: &mut CuffFile, field: &[&str], key: &str, value: f64) -> Result<(), String> {
    match field {
        ["axial_mm"] => c.axial_mm = value,
        ["width_mm"] => c.width_mm = value,
        ["wrap_angle_deg"] => c.wrap_angle_deg = value,
        ["facing_angle_deg"] => c.facing_angle_deg = value,
        ["shell_radius_mm"] if c.shell_radius_mm.is_some() => c.shell_radius_mm = Some(value),
        ["edge_flare_mm"] => set_optional(&mut c.edge_flare_mm, value, 0.0),
        ["standoff_mm"] => match &mut c.shape {
            Some(ShapeFile::Conforming { standoff_mm, .. }) => *standoff_mm = value,
            None => set_optional(&mut c.standoff_mm, value, 0.0),
        },
        ["foam", n, "thickness_mm"] => {
            let layer = n
                .parse::<usize>()
                .ok()
                .and_then(|n| c.foam.get_mut(n))
                .ok_or_else(|| unknown(key))?;
            layer.thickness_mm = value;
        }
        _ => return Err(unknown(key)),
    }
    Ok(())
}

/// Write control `key`'s `value` into `raw` (unchecked: the scene validator checks it).
pub(crate) fn apply(raw: &mut SceneFile, key: &str, value: f64) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let index = |s: &str| s.parse::<usize>().map_err(|_| unknown(key));
    match parts.as_slice() {
        ["cuff", i, field @ ..] => {
            let c = raw.cuffs.get_mut(index(i)?).ok_or_else(|| unknown(key))?;
            apply_cuff(c, field, key, value)
        }
        ["strap", j, "tension_n"] => {
            let s = raw.straps.get_mut(index(j)?).ok_or_else(|| unknown(key))?;
            s.tension_n = value;
            Ok(())
        }
        _ => Err(unknown(key)),
    }
}

/// The value of control `key` in `raw`, if it has one.
pub(crate) fn value(raw: &SceneFile, key: &str) -> Option<f64> {
    groups(raw)
        .into_iter()
        .flat_map(|g| g.controls)
        .find(|c| c.key == key)
        .map(|c| c.value)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = r#"Scene(
        limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
        cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0,
                     wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                     foam: [(material: "EVA", thickness_mm: 5.0)])],
        straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 39.2)],
    )"#;

    fn raw() -> SceneFile {
        cuff_strap::scene::parse_scene(SCENE, "s.ron").expect("parses")
    }

    #[test]
    fn every_control_reads_back_what_it_wrote() {
        let mut r = raw();
        for c in groups(&raw()).into_iter().flat_map(|g| g.controls) {
            apply(&mut r, &c.key, c.value + 1.5).expect("a known control");
            assert_eq!(value(&r, &c.key), Some(c.value + 1.5), "{}", c.key);
        }
    }

    #[test]
    fn an_unset_default_stays_unset() {
        let mut r = raw();
        apply(&mut r, "cuff.0.edge_flare_mm", 0.0).expect("known");
        apply(&mut r, "cuff.0.standoff_mm", 0.0).expect("known");
        assert_eq!(r.cuffs[0].edge_flare_mm, None);
        assert_eq!(r.cuffs[0].standoff_mm, None);
    }

    #[test]
    fn unknown_keys_are_refused() {
        let mut r = raw();
        for key in [
            "cuff.1.width_mm",
            "cuff.0.colour",
            "strap.0.width_mm",
            "x",
            "cuff.0.foam.3.thickness_mm",
        ] {
            assert!(apply(&mut r, key, 1.0).is_err(), "{key}");
        }
    }
}
