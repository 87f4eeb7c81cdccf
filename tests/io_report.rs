//! `sphmoments reproduce`: the report exists as Markdown and as a self-contained HTML page whose
//! embedded figures are byte-for-byte the PNG files; its ParaView files match its CSV files.

mod io_util;

use base64::Engine;
use io_util::*;
use sphmoments::report::{Section, markdown_to_html};

#[test]
fn reproduce_writes_a_self_contained_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = run_ok(&["reproduce", "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("report.html") && stdout.contains("total time:"),
        "{stdout}"
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("](grids_det_err.png)"));
    assert!(md.contains("Criterion-driven refinement of the bursting dam (reduced size)"));
    assert!(md.contains("](adaptivity/adaptivity_pareto.png)"));
    // every image is embedded; the embedded bytes are the PNG written next to it
    let srcs: Vec<&str> = html.split("<img ").skip(1).collect();
    assert_eq!(srcs.len(), md.matches("![").count());
    let png = std::fs::read(out.join("grids_det_err.png")).unwrap();
    let mut found = false;
    for img in srcs {
        let src = img
            .split("src=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        let data = src
            .strip_prefix("data:image/png;base64,")
            .expect("embedded PNG");
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(data)
            .unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        found |= bytes == png;
    }
    assert!(found, "grids_det_err.png is embedded");
    // one table row per grid, in Markdown and HTML
    assert_eq!(md.matches("| cartesian_2d |").count(), 1);
    assert!(html.contains("<td>cartesian_3d</td>"));
    if python_ready() {
        for g in ["cartesian_2d", "jittered_2d", "cartesian_3d"] {
            let csv = out.join(format!("moments_{g}.csv"));
            let vtu = out.join(format!("moments_{g}.vtu"));
            python(
                "check_vtu.py",
                &[csv.to_str().unwrap(), vtu.to_str().unwrap()],
            );
        }
    }
}

#[test]
fn markdown_tables_code_and_lists_become_html() {
    let html = markdown_to_html(
        "Intro with `a<b` and **bold**.\n\n| a | b |\n|---|---|\n| 1 | 2 |\n| 3 | 4 |\n\n```\nx < y\n```\n- one\n- two\n",
    );
    assert!(
        html.contains("<p>Intro with <code>a&lt;b</code> and <strong>bold</strong>.</p>"),
        "{html}"
    );
    assert_eq!(html.matches("<tr>").count(), 3);
    assert_eq!(html.matches("<th>").count(), 2);
    assert!(html.contains("<td>4</td>"));
    assert!(html.contains("<pre>x &lt; y</pre>"));
    assert_eq!(html.matches("<li>").count(), 2);
}

#[test]
fn a_missing_figure_is_an_error_and_leaves_no_report() {
    let dir = tempfile::tempdir().unwrap();
    let s = Section::with_markdown("A", "text").figure("missing.png", "none");
    let err = sphmoments::report::write(dir.path(), "t", &[s]).unwrap_err();
    assert!(err.to_string().contains("missing.png"));
    assert!(!dir.path().join("report.html").exists());
    assert!(!dir.path().join("report.md").exists());
}

/// The `id="…"` of every `<hN …>` tag of `html`, with N; panics on a heading without one.
fn heading_ids(html: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for part in html.split("<h").skip(1) {
        let Some(level) = part.chars().next().and_then(|c| c.to_digit(10)) else {
            continue; // <head>, <html>
        };
        let tag = &part[..part.find('>').unwrap()];
        let id = tag
            .split("id=\"")
            .nth(1)
            .unwrap_or_else(|| panic!("heading without an id: <h{tag}>"))
            .split('"')
            .next()
            .unwrap();
        out.push((level as usize, id.to_string()));
    }
    out
}

#[test]
fn report_html_has_a_contents_linking_every_section_heading() {
    let dir = tempfile::tempdir().unwrap();
    let sections = [
        Section::with_markdown("Kernels & moments", "### Wendland C2\n\ntext\n\n### Cubic"),
        Section::with_markdown("Kernels & moments", "#### Deep\n\n## Odd level"),
        Section::new("Figs. 1–4 (λ_min)"),
    ];
    let (_, html_path) = sphmoments::report::write(dir.path(), "A report", &sections).unwrap();
    let html = std::fs::read_to_string(html_path).unwrap();
    let headings = heading_ids(&html);
    // the title, three sections, four headings inside them: every one has an id, all distinct
    assert_eq!(headings.len(), 1 + 3 + 4, "{html}");
    let ids: std::collections::BTreeSet<&str> = headings.iter().map(|h| h.1.as_str()).collect();
    assert_eq!(ids.len(), headings.len(), "ids repeat: {headings:?}");
    // the contents come before the first section and link to each heading below the title
    let nav_end = html.find("</nav>").expect("a table of contents");
    assert!(nav_end < html.find("<section>").unwrap());
    let nav = &html[html.find("<nav").unwrap()..nav_end];
    let links: Vec<&str> = nav
        .split("href=\"#")
        .skip(1)
        .map(|l| l.split('"').next().unwrap())
        .collect();
    let below_title: Vec<&str> = headings
        .iter()
        .filter(|h| h.0 >= 2)
        .map(|h| h.1.as_str())
        .collect();
    assert_eq!(links, below_title, "{nav}");
    // every section's <h2> is linked, in order, with its title as the link text
    assert_eq!(nav.matches("Kernels &amp; moments</a>").count(), 2);
    assert!(nav.contains("Figs. 1–4 (λ_min)</a>"), "{nav}");
    // the lists are balanced
    assert_eq!(nav.matches("<ul>").count(), nav.matches("</ul>").count());
    assert_eq!(nav.matches("<li>").count(), nav.matches("</li>").count());
}
