//! README.md and docs/comparison.md carry the comparison's summary (its
//! tables and ranking sentences) exactly as `sph-sim paper summary`
//! computes it now: the sentences cannot drift from the figures.

use sph_design::robustness::{comparison_summary, embedded_summary};
use sph_tests::read_repo as file;

#[test]
fn readme_and_comparison_doc_carry_the_current_summary() {
    let now = comparison_summary().unwrap();
    for rel in ["README.md", "docs/comparison.md"] {
        let text = file(rel);
        let carried = embedded_summary(&text)
            .unwrap_or_else(|| panic!("{rel}: no comparison summary markers"));
        assert_eq!(
            carried.trim(),
            now.trim(),
            "{rel} is stale: replace its summary with `sph-sim paper summary`"
        );
    }
}

#[test]
fn the_summary_ranks_by_its_own_table() {
    // Each ranking sentence lists the schemes in the order of its column.
    let s = comparison_summary().unwrap();
    let mut checked = 0;
    for block in s.split("**").filter(|b| b.contains("| scheme |")) {
        let rows: Vec<Vec<&str>> = block
            .lines()
            .filter(|l| {
                l.starts_with("| ") && !l.starts_with("| scheme") && !l.contains("(other root)")
            })
            .map(|l| l.trim_matches('|').split(" | ").map(str::trim).collect())
            .collect();
        let line = block
            .lines()
            .find(|l| l.starts_with("- Fig. 5 peak, rad: "))
            .unwrap();
        let mut by_peak: Vec<(&str, f64)> = rows
            .iter()
            .map(|r| (r[0], r[4].parse::<f64>().unwrap()))
            .collect();
        by_peak.sort_by(|a, b| a.1.total_cmp(&b.1));
        let expect: Vec<String> = by_peak
            .iter()
            .map(|(n, v)| format!("{} {v:.2}", n.to_uppercase()))
            .collect();
        assert_eq!(
            line.trim_start_matches("- Fig. 5 peak, rad: ")
                .trim_end_matches('.'),
            expect.join(" < ")
        );
        checked += 1;
    }
    assert_eq!(checked, 3);
}
