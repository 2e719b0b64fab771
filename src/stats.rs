//! `prism render --stats`: ray counts per kind, BVH nodes visited and seconds per phase, as text and as
//! JSON (`--stats-json`). Formatting only; the binary measures the phases and writes the file.

use std::fmt::Write as _;
use std::time::Duration;

use crate::integrators::{RayCounts, RayKind};
use crate::plan::json::json_string;

/// Wall-clock time of each phase of `prism render`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Reading and converting the scene file.
    pub load: Duration,
    /// Building the scene (BVH, lights) and its plan.
    pub build: Duration,
    /// The pixel loop.
    pub render: Duration,
    /// Writing the EXR.
    pub write: Duration,
}

impl PhaseTimes {
    /// The phases with their names, in order.
    #[must_use]
    pub fn phases(&self) -> [(&'static str, Duration); 4] {
        [
            ("load", self.load),
            ("build", self.build),
            ("render", self.render),
            ("write", self.write),
        ]
    }

    /// Their sum.
    #[must_use]
    pub fn total(&self) -> Duration {
        self.load + self.build + self.render + self.write
    }
}

/// What `--stats` reports.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderReport {
    /// Rays and BVH nodes.
    pub counts: RayCounts,
    /// Seconds per phase.
    pub times: PhaseTimes,
    /// The integrator that rendered (`whitted` or `path`).
    pub integrator: String,
    /// The plan in one line of JSON ([`crate::plan::plan_summary_json`]).
    pub plan_json: String,
}

/// The text `--stats` prints (several lines, each ending in a newline).
#[must_use]
pub fn stats_text(report: &RenderReport) -> String {
    let counts = &report.counts;
    let mut out = format!("stats ({}):\n  rays:", report.integrator);
    for kind in RayKind::ALL {
        let _ = write!(out, " {} {}", kind.name(), counts.get(kind));
    }
    let _ = writeln!(out, "; total {}", counts.total());
    let per_ray = if counts.total() > 0 {
        counts.bvh_nodes_visited as f64 / counts.total() as f64
    } else {
        0.0
    };
    let _ = writeln!(
        out,
        "  BVH nodes visited: {} ({per_ray:.1} per ray)",
        counts.bvh_nodes_visited
    );
    let _ = writeln!(
        out,
        "  wavelengths traced: {} (dispersive splits: {})",
        counts.wavelengths, counts.dispersive_splits
    );
    out.push_str("  seconds:");
    for (name, time) in report.times.phases() {
        let _ = write!(out, " {name} {:.3}", time.as_secs_f64());
    }
    let _ = writeln!(out, "; total {:.3}", report.times.total().as_secs_f64());
    out
}

/// `{"rays": {"primary": n, ...}, "bvh_nodes_visited": n, "wavelengths": {"traced": n,
/// "dispersive_splits": n}, "seconds": {"load": s, ...}, "integrator": ..., "plan": {...}}` with a final
/// newline.
#[must_use]
pub fn stats_json(report: &RenderReport) -> String {
    let counts = &report.counts;
    let rays: Vec<String> = RayKind::ALL
        .iter()
        .map(|&kind| format!("\"{}\": {}", kind.name(), counts.get(kind)))
        .chain(std::iter::once(format!("\"total\": {}", counts.total())))
        .collect();
    let seconds: Vec<String> = report
        .times
        .phases()
        .iter()
        .map(|(name, time)| format!("\"{name}\": {}", time.as_secs_f64()))
        .chain(std::iter::once(format!(
            "\"total\": {}",
            report.times.total().as_secs_f64()
        )))
        .collect();
    format!(
        "{{\n  \"rays\": {{{}}},\n  \"bvh_nodes_visited\": {},\n  \"wavelengths\": {{\"traced\": {}, \"dispersive_splits\": {}}},\n  \"seconds\": {{{}}},\n  \"integrator\": {},\n  \"plan\": {}\n}}\n",
        rays.join(", "),
        counts.bvh_nodes_visited,
        counts.wavelengths,
        counts.dispersive_splits,
        seconds.join(", "),
        json_string(&report.integrator),
        report.plan_json
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_lists_every_kind_and_phase() {
        let report = RenderReport {
            counts: RayCounts {
                primary: 4,
                shadow: 3,
                ..RayCounts::default()
            },
            times: PhaseTimes {
                render: Duration::from_millis(1500),
                ..PhaseTimes::default()
            },
            integrator: "whitted".to_owned(),
            plan_json: "{}".to_owned(),
        };
        let json = stats_json(&report);
        for key in [
            "\"primary\": 4",
            "\"shadow\": 3",
            "\"refracted\": 0",
            "\"path_bounces\": 0",
            "\"total\": 7",
            "\"render\": 1.5",
            "\"write\": 0",
        ] {
            assert!(json.contains(key), "{key} in {json}");
        }
        assert!(stats_text(&report).contains("shadow 3"));
    }
}
