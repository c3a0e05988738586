//! Whether a checkpoint's scene and the scene continuing it agree: their
//! resolved TOML flattened to keys, the keys a restart, a settled bed or a
//! fork may change, and every other key that differs, listed with both
//! values.

use crate::scene::Scene;

use super::*;

/// The flattened `key = value` lines of a resolved scene.
pub(super) fn flatten(text: &str) -> Vec<(String, String)> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let mut out = Vec::new();
    if let Ok(t) = text.parse::<toml::Table>() {
        walk("", &toml::Value::Table(t), &mut out);
    }
    out
}

/// Keys that a settled bed (a checkpoint before the gas starts) does not
/// depend on: a run may start its gas from it with other values.
pub(super) const SETTLED_MAY_CHANGE: [&str; 8] = [
    "gas.",
    "spray.",
    "heat.",
    "scene.gas_dt",
    "apparatus.distributor.",
    "apparatus.nozzle.flow_rate",
    "apparatus.nozzle.exit_area",
    "apparatus.nozzle.momentum_",
];

/// What a fork of a coupled checkpoint may change besides [`MAY_CHANGE`]
/// (`granflow run --restart CKPT --fork`): the models and steps of a
/// sensitivity study that leave the state's layout as it is (the DEM
/// step, the drag law and its update, the void fraction, the spray zone,
/// the nozzle momentum's spreading, the tolerances, the smoother's
/// relaxation and the coarsening of the gas's pressure solve). The DEM engine, the coupling, the spray zone, the gas's solver
/// settings and the apparatus are rebuilt from the scene at a restore, so
/// the checkpointed state continues under the new settings. A fork is a
/// new run from the same state, bit-identical to nothing.
pub const FORK_MAY_CHANGE: [&str; 12] = [
    "scene.dem_dt",
    "gas.drag",
    "gas.drag_update",
    "gas.void_fraction",
    "gas.void_fraction_spread",
    "gas.eps_min",
    "gas.pressure_tolerance",
    "gas.divergence_tolerance",
    "gas.pressure_relaxation",
    "gas.pressure_coarsening",
    "spray.",
    "apparatus.nozzle.momentum_",
];

/// The keys where two resolved scenes differ, in order, with the stored
/// and the current value (`(absent)` where a scene lacks the key). The
/// stored scene takes this build's defaults for keys it did not have (a
/// key added since takes its default, the old behaviour).
pub(super) fn changed_keys(stored: &str, current: &str) -> Vec<(String, String, String)> {
    let stored = Scene::parse(stored, "checkpoint")
        .map(|s| s.resolved_toml())
        .unwrap_or_else(|_| stored.to_string());
    let (a, b) = (flatten(&stored), flatten(current));
    let get = |v: &[(String, String)], k: &str| v.iter().find(|x| x.0 == k).map(|x| x.1.clone());
    let mut keys: Vec<&String> = a.iter().chain(b.iter()).map(|x| &x.0).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter_map(|k| {
            let (x, y) = (get(&a, k), get(&b, k));
            (x != y).then(|| {
                let absent = || "(absent)".to_string();
                (
                    k.clone(),
                    x.unwrap_or_else(absent),
                    y.unwrap_or_else(absent),
                )
            })
        })
        .collect()
}

pub(super) fn key_matches(k: &str, m: &str) -> bool {
    k == m || ((m.ends_with('.') || m.ends_with('_')) && k.starts_with(m))
}

/// The keys of `allowed` (prefixes ending in `.` or `_` match a family)
/// where two resolved scenes differ, as `key: stored -> current`.
pub(super) fn differences(stored: &str, current: &str, allowed: &[&str]) -> Vec<String> {
    changed_keys(stored, current)
        .into_iter()
        .filter(|(k, _, _)| allowed.iter().any(|m| key_matches(k, m)))
        .map(|(k, x, y)| format!("{k}: {x} -> {y}"))
        .collect()
}

/// Every key (outside [`MAY_CHANGE`], for a settled bed outside
/// [`SETTLED_MAY_CHANGE`], for a fork outside [`FORK_MAY_CHANGE`]) where
/// two resolved scenes differ, all in one message with both values.
pub(super) fn refused_differences(
    stored: &str,
    current: &str,
    settled: bool,
    fork: bool,
) -> Option<String> {
    let within = |k: &str, list: &[&str]| list.iter().any(|m| key_matches(k, m));
    // Probe zones do not act on the particles: a list of probes only may
    // be added or changed on any restart (they start there).
    let probes_only =
        |t: &str| Scene::parse(t, "checkpoint").is_ok_and(|s| s.zone.iter().all(|z| !z.deposit));
    let probes_free = probes_only(stored) && probes_only(current);
    let refused: Vec<String> = changed_keys(stored, current)
        .into_iter()
        .filter(|(k, _, _)| {
            !((k == "zone" && probes_free)
                || within(k, &MAY_CHANGE)
                || (settled && within(k, &SETTLED_MAY_CHANGE))
                || (fork && within(k, &FORK_MAY_CHANGE)))
        })
        .map(|(k, x, y)| format!("{k} = {x} (this scene: {y})"))
        .collect();
    (!refused.is_empty()).then(|| {
        format!(
            "written for a scene that differs in {} key{}: {}; `granflow run --restart CHECKPOINT` without a scene continues the checkpoint's own",
            refused.len(),
            if refused.len() == 1 { "" } else { "s" },
            refused.join("; ")
        )
    })
}
