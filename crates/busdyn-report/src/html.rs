//! The pieces of a self-contained HTML5 page: escaping, tables, inline SVG figures (their ids
//! made unique within the page), the style sheet (screen and A4 print) and a UTC date without
//! a time-zone database.

use std::fmt::Write;

use crate::figures::NamedFigure;

/// `s` with `& < > "` escaped, safe in text and in quoted attributes.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// A table with an id, a caption, a header row and body rows of already-formatted cells
/// (escaped here). Cells that parse as numbers are right-aligned by the style sheet's `num`.
pub fn table(id: &str, caption: &str, head: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<table id=\"{}\">\n<caption>{}</caption>\n<thead><tr>",
        escape(id),
        escape(caption)
    );
    for h in head {
        let _ = write!(s, "<th>{}</th>", escape(h));
    }
    s.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        s.push_str("<tr>");
        for (k, c) in r.iter().enumerate() {
            let numeric = k > 0 && looks_numeric(c);
            let class = if numeric { " class=\"num\"" } else { "" };
            let tag = if k == 0 { "th" } else { "td" };
            let _ = write!(s, "<{tag}{class}>{}</{tag}>", escape(c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody>\n</table>\n");
    s
}

fn looks_numeric(c: &str) -> bool {
    let t = c
        .trim()
        .trim_end_matches('%')
        .trim()
        .replace('\u{2212}', "-");
    !t.is_empty() && t.parse::<f64>().is_ok()
}

/// A figure inline: its SVG (XML ids prefixed with `fig-STEM-` so that clip paths and
/// gradients of different figures cannot collide in one page) and a caption naming the
/// paper's figure.
pub fn figure(f: &NamedFigure) -> String {
    let prefix = format!("fig-{}-", f.stem);
    let svg = f
        .figure
        .svg()
        .replace("id=\"", &format!("id=\"{prefix}"))
        .replace("url(#", &format!("url(#{prefix}"));
    let paper = f
        .paper_figure
        .map(|p| {
            format!(
                " <span class=\"paper\">[reproduces the paper's {}]</span>",
                escape(p)
            )
        })
        .unwrap_or_default();
    format!(
        "<figure id=\"{id}\">\n{svg}<figcaption><code>{stem}</code>: {cap}{paper}</figcaption>\n</figure>\n",
        id = escape(&format!("figure-{}", f.stem)),
        stem = escape(&f.stem),
        cap = escape(&f.caption),
    )
}

/// The page's style sheet: readable on screen, A4 with page breaks outside figures and tables
/// in print.
pub const STYLE: &str = r#"
:root { color-scheme: light; }
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #222; max-width: 960px;
       margin: 1.5em auto; padding: 0 1em; line-height: 1.4; font-size: 15px; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.3em; border-bottom: 1px solid #ccc; margin-top: 1.8em; }
h3 { font-size: 1.1em; margin-top: 1.2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
caption { text-align: left; font-weight: bold; padding-bottom: 0.3em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; vertical-align: top; }
thead th { background: #f0f0f0; }
tbody th { text-align: left; font-weight: normal; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1em 0; }
figure svg { max-width: 100%; height: auto; display: block; }
figcaption { font-size: 0.85em; color: #444; }
.paper { color: #555; }
.warning { background: #fff4e5; border-left: 4px solid #d55e00; padding: 0.3em 0.6em; margin: 0.3em 0; }
.note { color: #555; font-size: 0.9em; }
nav ol { columns: 2; font-size: 0.9em; }
code { font-size: 0.9em; }
@page { size: A4; margin: 15mm 12mm; }
@media print {
  body { max-width: none; margin: 0; padding: 0; font-size: 10pt; }
  nav { display: none; }
  h2 { break-after: avoid; page-break-after: avoid; }
  h3 { break-after: avoid; page-break-after: avoid; }
  figure, table { break-inside: avoid; page-break-inside: avoid; }
  figure svg { width: 100%; }
  a { color: inherit; text-decoration: none; }
}
"#;

/// `secs` since 1970-01-01 UTC as `YYYY-MM-DD HH:MM UTC` (the civil-from-days algorithm of
/// H. Hinnant, "chrono-Compatible Low-Level Date Algorithms").
pub fn utc_date(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        (rem % 3600) / 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_match_known_instants() {
        // date -u -d @0 / @951782400 (leap day 2000) / @1797638400 (GNU date).
        assert_eq!(utc_date(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc_date(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc_date(1_797_638_400 + 3_660), "2026-12-19 01:01 UTC");
    }

    #[test]
    fn text_is_escaped_and_numbers_align_right() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        let t = table(
            "t",
            "cap",
            &["", "x"],
            &[vec!["row".into(), "\u{2212}1.5".into()]],
        );
        assert!(t.contains("<td class=\"num\">\u{2212}1.5</td>"), "{t}");
    }
}
