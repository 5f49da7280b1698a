//! The generated references cannot lack a doc: every config key (from the
//! JSON Schema generated from `heliswim::config`'s types and doc comments)
//! has a description, every number has a unit, and every command and flag
//! of the CLI (`heliswim schema --cli`) has a help line. The guide's
//! reference pages are rendered from the same two documents.

use serde_json::Value;
use std::process::Command;

/// Whether a property holds numbers (a number, or arrays of them).
fn numeric(p: &Value, defs: &Value) -> bool {
    if let Some(r) = p.get("$ref").and_then(Value::as_str) {
        return numeric(&defs[r.trim_start_matches("#/$defs/")], defs);
    }
    let types: Vec<&str> = match p.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(t)) => t.iter().filter_map(Value::as_str).collect(),
        _ => vec![],
    };
    types.iter().any(|t| *t == "number" || *t == "integer")
        || (types.contains(&"array") && p.get("items").is_some_and(|i| numeric(i, defs)))
}

#[test]
fn every_config_key_has_a_doc_and_every_number_a_unit() {
    let schema = heliswim::config::schema();
    let defs = &schema["$defs"];
    let mut tables = vec![("config", &schema)];
    tables.extend(
        defs.as_object()
            .unwrap()
            .iter()
            .map(|(k, v)| (k.as_str(), v)),
    );
    let mut keys = 0;
    let mut missing = Vec::new();
    for (table, t) in tables {
        let Some(props) = t.get("properties").and_then(Value::as_object) else {
            continue;
        };
        for (key, p) in props {
            keys += 1;
            let doc = p.get("description").and_then(Value::as_str).unwrap_or("");
            if doc.trim().len() < 12 {
                missing.push(format!("{table}.{key}: no description (a doc comment)"));
            }
            if numeric(p, defs) && p.get("x-unit").and_then(Value::as_str).is_none() {
                missing.push(format!("{table}.{key}: a number without x-unit"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "undocumented keys:\n{}",
        missing.join("\n")
    );
    assert!(keys > 0, "the schema has no keys");
    // Every top-level table of a preset is in the schema (it is the schema
    // the presets are read with; a renamed key would show here).
    for preset in heliswim::config::presets::all() {
        let name = preset.name;
        let text = heliswim::app::presets::show(name).unwrap();
        for line in text.lines().filter(|l| l.starts_with('[')) {
            let table = line.trim_matches(|c| c == '[' || c == ']');
            assert!(
                schema["properties"].get(table).is_some(),
                "preset {name}: [{table}] not in the schema"
            );
        }
    }
}

fn walk(cmd: &Value, path: &str, missing: &mut Vec<String>, flags: &mut usize) {
    let about = cmd["about"].as_str().unwrap_or("");
    if about.trim().is_empty() {
        missing.push(format!("{path}: no about line"));
    }
    for a in cmd["args"].as_array().unwrap() {
        *flags += 1;
        if a["help"].as_str().unwrap_or("").trim().is_empty() {
            missing.push(format!("{path} {}: no help", a["id"]));
        }
    }
    for s in cmd["subcommands"].as_array().unwrap() {
        let name = format!("{path} {}", s["name"].as_str().unwrap());
        walk(s, &name, missing, flags);
    }
}

#[test]
fn every_command_and_flag_has_a_help_line() {
    let out = Command::new(env!("CARGO_BIN_EXE_heliswim"))
        .args(["schema", "--cli"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let cli: Value = serde_json::from_slice(&out.stdout).unwrap();
    let (mut missing, mut flags) = (Vec::new(), 0);
    for s in cli["subcommands"].as_array().unwrap() {
        walk(s, s["name"].as_str().unwrap(), &mut missing, &mut flags);
    }
    assert!(missing.is_empty(), "undocumented:\n{}", missing.join("\n"));
    assert!(flags > 100, "only {flags} flags described");
}

/// What users read carries no rustdoc syntax: neither the config reference
/// (the schema's descriptions) nor any command's `--help`.
#[test]
fn help_and_config_docs_have_no_rustdoc_paths() {
    let bad = |s: &str| s.contains("crate::") || s.contains("[`");
    let schema = heliswim::config::schema().to_string();
    if let Some(i) = schema.find("crate::").or(schema.find("[`")) {
        let at: String = schema[i..].chars().take(120).collect();
        panic!("the config schema has a rustdoc link: {at}…");
    }
    let bin = env!("CARGO_BIN_EXE_heliswim");
    let help = |args: &[&str]| {
        let out = Command::new(bin).args(args).arg("--help").output().unwrap();
        String::from_utf8(out.stdout).unwrap()
    };
    let subcommands = |text: &str| -> Vec<String> {
        text.lines()
            .skip_while(|l| !l.starts_with("Commands:"))
            .skip(1)
            .take_while(|l| !l.trim().is_empty())
            .filter_map(|l| l.split_whitespace().next().map(String::from))
            .filter(|c| c != "help")
            .collect()
    };
    let top = help(&[]);
    assert!(!bad(&top), "heliswim --help: {top}");
    let commands = subcommands(&top);
    assert!(commands.len() > 20, "{commands:?}");
    let mut pages = 0;
    for c in &commands {
        let text = help(&[c]);
        let mut texts = vec![(c.clone(), text.clone())];
        for sub in subcommands(&text) {
            texts.push((format!("{c} {sub}"), help(&[c, &sub])));
        }
        for (name, text) in texts {
            pages += 1;
            let lines: Vec<&str> = text.lines().filter(|l| bad(l)).collect();
            assert!(lines.is_empty(), "heliswim {name} --help: {lines:#?}");
        }
    }
    assert!(pages > commands.len(), "subcommands' pages read too");
}
