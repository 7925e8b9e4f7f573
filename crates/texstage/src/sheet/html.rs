//! The page `texstage compare --html` writes beside the contact sheet: one
//! self-contained HTML file (its style inline, no script) that shows the
//! sheet by its relative file name, a table of the cards (technique,
//! passes, what validation answered, difference from the reference) and a
//! table of the caps in which the cards differ. All text from the caller is
//! escaped, so a card or cap name cannot inject markup.

use std::fmt::Write as _;

use super::{Difference, SheetError};

/// A difference's two numbers, as the report prints them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DifferenceSummary {
    /// Mean per-pixel difference, in 1/255 steps.
    pub mean: f64,
    /// Largest per-pixel difference, in 1/255 steps.
    pub max: u8,
}

impl From<&Difference> for DifferenceSummary {
    fn from(d: &Difference) -> Self {
        Self {
            mean: d.mean,
            max: d.max,
        }
    }
}

/// One card's row in the report.
#[derive(Debug, Clone, PartialEq)]
pub struct CardReport {
    /// The card's name.
    pub name: String,
    /// The technique it ran, e.g. "emboss (fallback)"; a refusal's reason
    /// for a card that refused.
    pub technique: String,
    /// Passes drawn; `None` where the card drew nothing.
    pub passes: Option<u32>,
    /// What validation answered, as the caller words it.
    pub validate: String,
    /// Difference from the reference card; `None` for the reference itself
    /// (the first card) and where either image is missing.
    pub difference: Option<DifferenceSummary>,
}

/// Everything the report page shows.
#[derive(Debug, Clone, PartialEq)]
pub struct HtmlReport {
    /// The scene compared (its file name), for the heading.
    pub scene: String,
    /// The contact sheet's file name relative to the page.
    pub sheet_image: String,
    /// The cards, the reference first, in the sheet's order.
    pub cards: Vec<CardReport>,
    /// The caps whose values are not the same on every card: each a cap's
    /// name and its value on each card, in `cards`' order.
    pub differing_caps: Vec<(String, Vec<String>)>,
}

/// `text` with `&`, `<`, `>`, `"` and `'` replaced by character
/// references, safe in element content and in quoted attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

const STYLE: &str = "body{background:#181a1e;color:#e0e0e0;font:15px/1.4 sans-serif;margin:24px}\
h1,h2{font-weight:600}img{max-width:100%;border:1px solid #555}\
table{border-collapse:collapse;margin:8px 0 24px}\
th,td{border:1px solid #444;padding:4px 10px;text-align:left;vertical-align:top}\
th{background:#262a30}td.num{text-align:right;font-variant-numeric:tabular-nums}\
code{font-family:monospace}";

/// The report page. Fails when a cap row's value count is not the card count.
pub fn html_report(report: &HtmlReport) -> Result<String, SheetError> {
    for (cap, values) in &report.differing_caps {
        if values.len() != report.cards.len() {
            return Err(SheetError::CapValueCount {
                cap: cap.clone(),
                expected: report.cards.len(),
                actual: values.len(),
            });
        }
    }
    let scene = escape(&report.scene);
    let mut page = String::new();
    // Writing to a String cannot fail; `let _ =` keeps clippy content.
    let _ = write!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>texstage compare: {scene}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
         <h1>texstage compare: {scene}</h1>\n\
         <p><img src=\"{src}\" alt=\"contact sheet of {scene} on every card\"></p>\n",
        src = escape(&report.sheet_image),
    );
    page.push_str(
        "<h2>Cards</h2>\n<table>\n<tr><th>card</th><th>technique</th><th>passes</th>\
         <th>validate</th><th>mean difference (1/255)</th><th>max difference (1/255)</th></tr>\n",
    );
    for (i, card) in report.cards.iter().enumerate() {
        let passes = card
            .passes
            .map_or_else(|| "&mdash;".to_owned(), |p| p.to_string());
        let (mean, max) = match (i, card.difference) {
            (0, _) => ("reference".to_owned(), "reference".to_owned()),
            (_, Some(d)) => (format!("{:.2}", d.mean), d.max.to_string()),
            (_, None) => ("&mdash;".to_owned(), "&mdash;".to_owned()),
        };
        let _ = writeln!(
            page,
            "<tr><td>{}</td><td>{}</td><td class=\"num\">{passes}</td><td><code>{}</code></td>\
             <td class=\"num\">{mean}</td><td class=\"num\">{max}</td></tr>",
            escape(&card.name),
            escape(&card.technique),
            escape(&card.validate),
        );
    }
    page.push_str("</table>\n<h2>Caps that differ</h2>\n");
    if report.differing_caps.is_empty() {
        page.push_str("<p>Every card reports the same caps.</p>\n");
    } else {
        page.push_str("<table>\n<tr><th>cap</th>");
        for card in &report.cards {
            let _ = write!(page, "<th>{}</th>", escape(&card.name));
        }
        page.push_str("</tr>\n");
        for (cap, values) in &report.differing_caps {
            let _ = write!(page, "<tr><td><code>{}</code></td>", escape(cap));
            for value in values {
                let _ = write!(page, "<td>{}</td>", escape(value));
            }
            page.push_str("</tr>\n");
        }
        page.push_str("</table>\n");
    }
    page.push_str("</body>\n</html>\n");
    Ok(page)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn card(name: &str, difference: Option<DifferenceSummary>) -> CardReport {
        CardReport {
            name: name.into(),
            technique: "emboss (fallback)".into(),
            passes: Some(2),
            validate: "D3D_OK".into(),
            difference,
        }
    }

    fn report() -> HtmlReport {
        HtmlReport {
            scene: "bump.toml".into(),
            sheet_image: "sheet.png".into(),
            cards: vec![
                card("GeForce 3", None),
                card("Voodoo3", Some(DifferenceSummary { mean: 1.234, max: 17 })),
                CardReport {
                    name: "Rage 128".into(),
                    technique: "refused".into(),
                    passes: None,
                    validate: "D3DERR_UNSUPPORTEDCOLOROPERATION".into(),
                    difference: None,
                },
            ],
            differing_caps: vec![(
                "MaxTextureBlendStages".into(),
                vec!["8".into(), "2".into(), "3".into()],
            )],
        }
    }

    #[test]
    fn escape_replaces_the_five_specials() {
        assert_eq!(
            escape(r#"<a href="x">&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
        assert_eq!(escape("plain é"), "plain é");
    }

    #[test]
    fn script_in_any_caller_text_is_escaped() {
        let evil = "<script>alert('x')</script>";
        let mut r = report();
        r.scene = evil.into();
        r.sheet_image = format!("\"><script>{evil}");
        r.cards[1].name = evil.into();
        r.cards[1].technique = evil.into();
        r.cards[1].validate = evil.into();
        r.differing_caps = vec![(evil.into(), vec![evil.into(), evil.into(), evil.into()])];
        let page = html_report(&r).unwrap();
        assert!(!page.to_lowercase().contains("<script"), "{page}");
        assert!(page.contains("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;"));
        assert!(page.contains("src=\"&quot;&gt;&lt;script&gt;"));
    }

    #[test]
    fn report_has_a_row_per_card_and_the_cap_table() {
        let page = html_report(&report()).unwrap();
        assert!(page.starts_with("<!DOCTYPE html>"));
        assert!(page.contains("<img src=\"sheet.png\""));
        assert!(page.contains(
            "<tr><td>GeForce 3</td><td>emboss (fallback)</td><td class=\"num\">2</td><td><code>D3D_OK</code></td>\
             <td class=\"num\">reference</td><td class=\"num\">reference</td></tr>"
        ));
        assert!(page.contains("<td class=\"num\">1.23</td><td class=\"num\">17</td>"));
        assert!(page.contains(
            "<tr><td>Rage 128</td><td>refused</td><td class=\"num\">&mdash;</td>\
             <td><code>D3DERR_UNSUPPORTEDCOLOROPERATION</code></td>"
        ));
        assert!(page.contains("<tr><th>cap</th><th>GeForce 3</th><th>Voodoo3</th><th>Rage 128</th></tr>"));
        assert!(page
            .contains("<tr><td><code>MaxTextureBlendStages</code></td><td>8</td><td>2</td><td>3</td></tr>"));
        assert_eq!(page.matches("<tr>").count(), 1 + 3 + 1 + 1);
        assert!(page.trim_end().ends_with("</html>"));
    }

    #[test]
    fn no_differing_caps_says_so() {
        let mut r = report();
        r.differing_caps.clear();
        let page = html_report(&r).unwrap();
        assert!(page.contains("Every card reports the same caps."));
        assert!(!page.contains("<th>cap</th>"));
    }

    #[test]
    fn a_cap_row_must_have_a_value_per_card() {
        let mut r = report();
        r.differing_caps[0].1.pop();
        assert_eq!(
            html_report(&r),
            Err(SheetError::CapValueCount {
                cap: "MaxTextureBlendStages".into(),
                expected: 3,
                actual: 2
            })
        );
    }
}
