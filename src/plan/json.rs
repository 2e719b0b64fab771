//! The plan as JSON (`prism info --json`, the EXR attribute `prismPlan`), written by hand: a flat object of
//! strings and arrays.

use std::fmt::Write as _;

use super::choose::{Plan, choice_name, integrator_name};
pub use crate::output::json_text::json_string;

/// `{"effects": [...], "effect_sources": {...}, "integrator": ..., "automatic_integrator": ...,
/// "integrator_chosen_by": ..., "radiance": ..., "rays": [...], "reasons": [...], "dropped": [...]}`,
/// pretty-printed, with a final newline.
#[must_use]
pub fn plan_json(plan: &Plan) -> String {
    let mut out = String::from("{\n");
    let names: Vec<String> = plan.effect_names().iter().map(|n| json_string(n)).collect();
    let _ = writeln!(out, "  \"effects\": [{}],", names.join(", "));
    out.push_str("  \"effect_sources\": {");
    for (index, effect) in plan.effects.iter().enumerate() {
        let sources: Vec<String> = effect.sources.iter().map(|s| json_string(s)).collect();
        let _ = write!(
            out,
            "{}\n    {}: [{}]",
            if index == 0 { "" } else { "," },
            json_string(effect.effect.name()),
            sources.join(", ")
        );
    }
    out.push_str(if plan.effects.is_empty() {
        "},\n"
    } else {
        "\n  },\n"
    });
    out.push_str(&summary_fields(plan, "  ", ",\n"));
    out.push_str(",\n");
    let reasons: Vec<String> = plan.reasons.iter().map(|r| json_string(r)).collect();
    let _ = writeln!(
        out,
        "  \"reasons\": [\n    {}\n  ],",
        reasons.join(",\n    ")
    );
    let dropped: Vec<String> = plan
        .dropped
        .iter()
        .map(|u| json_string(u.effect.name()))
        .collect();
    let _ = writeln!(out, "  \"dropped\": [{}]", dropped.join(", "));
    out.push_str("}\n");
    out
}

/// The plan in one line of JSON without the reasons and sources (the EXR attribute `prismPlan`).
#[must_use]
pub fn plan_summary_json(plan: &Plan) -> String {
    let dropped: Vec<String> = plan
        .dropped
        .iter()
        .map(|u| json_string(u.effect.name()))
        .collect();
    format!(
        "{{{}, \"dropped\": [{}]}}",
        summary_fields(plan, "", ", "),
        dropped.join(", ")
    )
}

fn summary_fields(plan: &Plan, indent: &str, separator: &str) -> String {
    let rays: Vec<String> = plan.rays.iter().map(|k| json_string(k.name())).collect();
    [
        format!(
            "{indent}\"integrator\": {}",
            json_string(integrator_name(plan.integrator))
        ),
        format!(
            "{indent}\"automatic_integrator\": {}",
            json_string(integrator_name(plan.automatic))
        ),
        format!(
            "{indent}\"integrator_chosen_by\": {}",
            json_string(choice_name(plan.chosen_by))
        ),
        format!(
            "{indent}\"radiance\": {}",
            json_string(plan.radiance.name())
        ),
        format!("{indent}\"rays\": [{}]", rays.join(", ")),
    ]
    .join(separator)
}
