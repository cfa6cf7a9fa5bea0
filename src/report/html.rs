//! Self-contained HTML pages: one file with its CSS inline and its images as
//! base64 `data:` URIs, so that it opens from disk with no network and no
//! neighbouring files. No JavaScript.
//!
//! [`Page`] builds a case page (headings, paragraphs, key–value tables,
//! images, a results table); [`index_page`] builds the index that links the
//! case pages by relative path under a pass/fail table.

use std::fmt::Write as _;
use std::path::Path;

use super::{base64, png, ReportError};

const PAGE: &str = "html page";

/// Escapes text for HTML element content and quoted attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Outcome of one replicated number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Within its bound.
    Pass,
    /// Outside its bound.
    Fail,
    /// Not evaluated (e.g. the recording it needs is absent).
    Skipped,
}

impl Status {
    fn class(self) -> &'static str {
        match self {
            Self::Pass => "pass",
            Self::Fail => "fail",
            Self::Skipped => "skipped",
        }
    }

    fn text(self) -> &'static str {
        match self {
            Self::Pass => "PASS",
            Self::Fail => "FAIL",
            Self::Skipped => "SKIPPED",
        }
    }
}

/// One row of a results table. Values are text, formatted by the caller
/// with their units (`"3.58"`, `"2.1 %"`), so this layer needs to know
/// nothing about what they measure.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultRow {
    /// Case name (`"outer race, 1 mm"`).
    pub case: String,
    /// Relative path of the case's page (`"cases/outer_1mm.html"`), making
    /// the case name a link; `None` for plain text.
    pub link: Option<String>,
    /// Figure or table of the paper the number comes from (`"Fig. 9"`).
    pub paper_figure: String,
    /// The theoretical value.
    pub theory: String,
    /// The paper's value.
    pub paper_value: String,
    /// Our value.
    pub ours: String,
    /// Our error against the reference the bound applies to.
    pub error: String,
    /// The bound the error must stay within.
    pub bound: String,
    /// The line search behind the number, for checks that search one.
    pub search: Option<SearchCells>,
    /// Pass, fail or skipped.
    pub status: Status,
    /// Why a row did not pass, in words (`"outside bound"`).
    pub why: Option<String>,
}

/// What a line search tested, as text with units: its window, the SNR it
/// measured and the SNR a line needs there to be significant.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchCells {
    /// Search window (`"±0.0229 orders"`).
    pub window: String,
    /// Measured SNR (`"59.8 dB"`).
    pub snr: String,
    /// Significance threshold (`"10.9 dB"`).
    pub threshold: String,
}

/// Level of a heading below the page title.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Heading {
    /// `<h2>`.
    Section,
    /// `<h3>`.
    Subsection,
}

/// A page under construction. Methods append in order; [`Page::render`]
/// returns the complete document.
#[derive(Debug, Clone, PartialEq)]
pub struct Page {
    title: String,
    body: String,
}

/// Inline style sheet: readable tables, status colours, images scaled to the
/// page width. System fonts only (no web fonts: no network).
const CSS: &str = "\
body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;max-width:1100px;\
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.6em;border-bottom:2px solid #ccc;padding-bottom:.3em}\
h2{font-size:1.3em;margin-top:1.6em}h3{font-size:1.1em}\
table{border-collapse:collapse;margin:1em 0}\
th,td{border:1px solid #ccc;padding:.3em .7em;text-align:left;vertical-align:top}\
th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums}\
table.kv th{width:16em}\
tr.fail td{background:#fdecea}\
td.status{font-weight:bold;text-align:center}\
td.pass{color:#1a7f37}td.fail{color:#c62828}td.skipped{color:#777}\
figure{margin:1.2em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}\
figcaption{color:#555;font-size:.9em;margin-top:.3em}\
p.summary{font-size:1.1em}footer{margin-top:3em;color:#888;font-size:.85em}";

impl Page {
    /// An empty page; `title` is both the `<title>` and the `<h1>`.
    pub fn new(title: &str) -> Self {
        Self {
            title: title.to_string(),
            body: String::new(),
        }
    }

    /// Appends a heading.
    pub fn heading(&mut self, level: Heading, text: &str) -> &mut Self {
        let tag = match level {
            Heading::Section => "h2",
            Heading::Subsection => "h3",
        };
        let _ = writeln!(self.body, "<{tag}>{}</{tag}>", escape(text));
        self
    }

    /// Appends a paragraph of plain text.
    pub fn paragraph(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
        self
    }

    /// Appends a two-column table of names and values.
    pub fn key_values(&mut self, rows: &[(&str, &str)]) -> &mut Self {
        self.body.push_str("<table class=\"kv\">\n");
        for (key, value) in rows {
            let _ = writeln!(
                self.body,
                "<tr><th>{}</th><td>{}</td></tr>",
                escape(key),
                escape(value)
            );
        }
        self.body.push_str("</table>\n");
        self
    }

    /// Appends a PNG, embedded as a base64 data URI, with `caption` as its
    /// caption and alt text.
    pub fn image_png(&mut self, caption: &str, png_bytes: &[u8]) -> &mut Self {
        let caption = escape(caption);
        let _ = writeln!(
            self.body,
            "<figure><img alt=\"{caption}\" src=\"data:image/png;base64,{}\">\
             <figcaption>{caption}</figcaption></figure>",
            base64::encode(png_bytes)
        );
        self
    }

    /// Appends a results table (case, paper figure, theory, paper's value,
    /// ours, error, bound, search window, SNR, significance threshold,
    /// status and why), failing rows highlighted. Fails if a row's link is
    /// not a relative path.
    pub fn results(&mut self, rows: &[ResultRow]) -> Result<&mut Self, ReportError> {
        let mut table = String::from(
            "<table class=\"results\">\n<tr><th>case</th><th>paper figure</th><th>theory</th>\
             <th>paper's value</th><th>ours</th><th>error</th><th>bound</th>\
             <th>search window</th><th>SNR</th><th>significant above</th><th>status</th></tr>\n",
        );
        for (i, row) in rows.iter().enumerate() {
            let case = match &row.link {
                Some(link) => {
                    let href = relative_href(link).map_err(|rule| {
                        ReportError::invalid(PAGE, format!("results[{i}].link ({link})"), rule)
                    })?;
                    format!("<a href=\"{href}\">{}</a>", escape(&row.case))
                }
                None => escape(&row.case),
            };
            let class = row.status.class();
            let dash = "—".to_string();
            let (window, snr, threshold) = match &row.search {
                Some(s) => (&s.window, &s.snr, &s.threshold),
                None => (&dash, &dash, &dash),
            };
            let status = match &row.why {
                Some(why) => format!("{}: {}", row.status.text(), escape(why)),
                None => row.status.text().to_string(),
            };
            let _ = writeln!(
                table,
                "<tr class=\"{class}\"><td>{case}</td><td>{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td><td class=\"status {class}\">{status}</td></tr>",
                escape(&row.paper_figure),
                escape(&row.theory),
                escape(&row.paper_value),
                escape(&row.ours),
                escape(&row.error),
                escape(&row.bound),
                escape(window),
                escape(snr),
                escape(threshold),
            );
        }
        table.push_str("</table>\n");
        self.body.push_str(&table);
        Ok(self)
    }

    /// Appends a one-line count of passed, failed and skipped rows.
    pub fn summary(&mut self, rows: &[ResultRow]) -> &mut Self {
        let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
        let _ = writeln!(
            self.body,
            "<p class=\"summary\"><b>{}</b> passed, <b>{}</b> failed, <b>{}</b> skipped \
             of {}.</p>",
            count(Status::Pass),
            count(Status::Fail),
            count(Status::Skipped),
            rows.len()
        );
        self
    }

    /// The complete, self-contained document.
    pub fn render(&self) -> String {
        let title = escape(&self.title);
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{title}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{title}</h1>\n\
             {}<footer>Generated by axlebox {}.</footer>\n</body>\n</html>\n",
            self.body,
            env!("CARGO_PKG_VERSION")
        )
    }
}

/// The index page: a title, an introduction, a summary line and the results
/// table whose case names link to the case pages (relative paths).
pub fn index_page(title: &str, intro: &str, rows: &[ResultRow]) -> Result<String, ReportError> {
    let mut page = Page::new(title);
    page.paragraph(intro).summary(rows).results(rows)?;
    Ok(page.render())
}

/// Writes a page atomically (see [`super::write_png`]).
pub fn write_html(path: &Path, html: &str) -> Result<(), ReportError> {
    png::write_png(path, html.as_bytes())
}

/// Checks that `path` is relative (a page that links elsewhere must still
/// work when the report directory is moved) and percent-encodes it for an
/// `href`: every byte outside RFC 3986's unreserved set and `/`.
fn relative_href(path: &str) -> Result<String, &'static str> {
    if path.is_empty() {
        return Err("must not be empty");
    }
    if path.starts_with('/') || path.contains('\\') {
        return Err("must be a relative path with '/' separators");
    }
    if path.contains(':') {
        return Err("must be a relative path, not a URL or drive path (no ':')");
    }
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_the_five_special_characters() {
        assert_eq!(
            escape(r#"<a href="x">Tom & 'Jerry'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; &#39;Jerry&#39;&lt;/a&gt;"
        );
        assert_eq!(escape("2×BPFO, m/s² ≤ 5 %"), "2×BPFO, m/s² ≤ 5 %");
        // Escaping is not idempotent by design: an existing entity is text.
        assert_eq!(escape("&amp;"), "&amp;amp;");
    }

    #[test]
    fn embedded_image_round_trips() {
        let png_bytes: Vec<u8> = (0..=255u8).rev().chain(0..7).collect();
        let mut page = Page::new("t");
        page.image_png("a <b> caption", &png_bytes);
        let html = page.render();
        let start = html.find("base64,").unwrap() + "base64,".len();
        let end = start + html[start..].find('"').unwrap();
        assert_eq!(base64::tests::decode(&html[start..end]), png_bytes);
        assert!(html.contains("alt=\"a &lt;b&gt; caption\""));
    }

    #[test]
    fn hrefs_are_relative_and_encoded() {
        assert_eq!(
            relative_href("cases/fig 9.html").unwrap(),
            "cases/fig%209.html"
        );
        assert_eq!(relative_href("a\"b.html").unwrap(), "a%22b.html");
        assert_eq!(relative_href("é.html").unwrap(), "%C3%A9.html");
        for bad in [
            "",
            "/etc/x.html",
            "http://x/y.html",
            "C:/x.html",
            "a\\b.html",
        ] {
            assert!(relative_href(bad).is_err(), "{bad:?} accepted");
        }
    }
}
