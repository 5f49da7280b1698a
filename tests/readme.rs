//! The README's tables are produced by commands, not typed: this test runs
//! the commands that print them (`heliswim validate`, `heliswim validate
//! --refinement`, through the library) and checks that every row of each
//! table stands in the README, to the printed precision (all columns but the
//! timing).

use heliswim::app::{self, Silent};

/// A table row without its last cell (seconds): `| a | b | … |`.
fn without_timing(line: &str) -> Option<String> {
    let t = line.trim_end().strip_suffix('|')?;
    let cut = t.rfind('|')?;
    Some(format!("{}|", &t[..cut]))
}

fn check(table: &str, readme: &str, what: &str) {
    let rows: Vec<String> = table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| body |") && !l.starts_with("| case |"))
        .filter_map(without_timing)
        .collect();
    assert!(!rows.is_empty(), "{what}: no rows");
    for r in rows {
        assert!(
            readme.lines().any(|l| l.starts_with(&r)),
            "{what}: the README lacks the row\n{r}\n(regenerate it with the command)"
        );
    }
}

#[test]
#[ignore = "slow tier (scripts/test-all runs it): every validation case, ~4 minutes"]
fn readme_tables_are_the_commands_output() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    check(
        &app::validate::refinement(&Silent).unwrap().human(),
        &readme,
        "refinement study",
    );
    check(
        &app::validate::validate(&Default::default(), &Silent)
            .unwrap()
            .human(),
        &readme,
        "validation",
    );
}
