//! Self-contained report pages: a case page with an embedded chart and an
//! index linking it, written atomically; nothing on either page reaches for
//! the network or a neighbouring file.
//!
//! Set `AXLEBOX_REPORT_GALLERY=/some/dir` to also write the pages there.

use axlebox::report::html::{self, Heading, Page, ResultRow, Status};
use axlebox::report::{self, Frame, LinesChart, Series, Stroke};

fn row(case: &str, link: Option<&str>, status: Status) -> ResultRow {
    ResultRow {
        case: case.into(),
        link: link.map(str::to_string),
        paper_figure: "Fig. 9 <b>".into(),
        theory: "3.58".into(),
        paper_value: "3.6".into(),
        ours: "3.57".into(),
        error: "0.3 %".into(),
        bound: "≤ 2 %".into(),
        search: None,
        status,
        why: None,
    }
}

/// Every `src=` and `href=` on the page: embedded data, or a relative link.
fn assert_self_contained(page: &str) {
    assert!(!page.contains("<script"), "JavaScript on the page");
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "network URL"
    );
    assert!(
        !page.contains("@import") && !page.contains("url("),
        "external CSS"
    );
    for src in page.split("src=\"").skip(1) {
        assert!(
            src.starts_with("data:image/png;base64,"),
            "external image: {}",
            &src[..40.min(src.len())]
        );
    }
}

fn chart() -> Vec<u8> {
    let x: Vec<f64> = (0..100).map(f64::from).collect();
    let y: Vec<f64> = x.iter().map(|v| (v * 0.1).sin()).collect();
    let params = LinesChart {
        frame: Frame::new("sine", "time, s", "value, 1").with_size(600, 300),
        ..LinesChart::default()
    };
    let series = [Series {
        name: "sin",
        x: &x,
        y: &y,
        stroke: Stroke::Solid,
    }];
    report::lines(&params, &series).unwrap()
}

#[test]
fn case_page_and_index_are_self_contained() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::env::var_os("AXLEBOX_REPORT_GALLERY")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| dir.path().to_path_buf());
    std::fs::create_dir_all(out.join("cases")).unwrap();

    let rows = [
        row(
            "outer race & <1 mm>",
            Some("cases/outer 1mm.html"),
            Status::Pass,
        ),
        row("inner race", None, Status::Fail),
        row("recorded run", None, Status::Skipped),
    ];
    let png = chart();
    let mut case = Page::new("Outer race, 1 mm");
    case.heading(Heading::Section, "Set-up")
        .key_values(&[("bearing", "NU 130 <preset>"), ("speed", "1500 rpm")])
        .paragraph("Ratio of \"ours\" to the paper's value & its bound.")
        .heading(Heading::Subsection, "Speed")
        .image_png("Speed profile", &png)
        .results(&rows[..1])
        .unwrap();
    let case_html = case.render();
    assert_self_contained(&case_html);
    assert!(case_html.contains("NU 130 &lt;preset&gt;"));
    assert!(case_html.contains("&quot;ours&quot; to the paper&#39;s value &amp; its bound"));
    // "iVBORw0KGgo" is the base64 of the 8-byte PNG signature.
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(case_html.contains("src=\"data:image/png;base64,iVBORw0KGgo"));

    let index = html::index_page("Replication", "All cases.", &rows).unwrap();
    assert_self_contained(&index);
    assert!(index.contains("<a href=\"cases/outer%201mm.html\">outer race &amp; &lt;1 mm&gt;</a>"));
    assert!(index.contains("<b>1</b> passed, <b>1</b> failed, <b>1</b> skipped of 3."));
    assert_eq!(index.matches("<tr class=\"fail\">").count(), 1);
    assert_eq!(index.matches("Fig. 9 &lt;b&gt;").count(), 3);

    html::write_html(&out.join("cases").join("outer 1mm.html"), &case_html).unwrap();
    html::write_html(&out.join("index.html"), &index).unwrap();
    let names: Vec<_> = std::fs::read_dir(out.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(
        names.iter().all(|n| !n.to_string_lossy().ends_with(".tmp")),
        "{names:?}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("index.html")).unwrap(),
        index
    );
}

#[test]
fn absolute_links_are_refused_with_the_row() {
    let rows = [
        row("a", Some("cases/a.html"), Status::Pass),
        row("b", Some("/tmp/b.html"), Status::Pass),
    ];
    let err = html::index_page("t", "", &rows).unwrap_err().to_string();
    assert!(err.contains("results[1].link (/tmp/b.html)"), "{err}");
}

#[test]
fn write_into_a_missing_directory_names_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no such dir").join("index.html");
    let err = html::write_html(&path, "<p>x</p>").unwrap_err().to_string();
    assert!(err.contains("no such dir/index.html"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
