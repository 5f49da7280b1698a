//! A self-contained HTML page: headings, paragraphs, tables and figures
//! (images referenced by relative path), inline CSS, no scripts.

use std::fmt::Write as _;

/// Escape text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A page being built.
#[derive(Debug, Default, Clone)]
pub struct Page {
    body: String,
}

impl Page {
    /// A section heading (`<h2>`).
    pub fn heading(&mut self, text: &str) -> &mut Self {
        let id: String = text
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '-'
                }
            })
            .collect();
        let _ = writeln!(self.body, "<h2 id=\"{id}\">{}</h2>", escape(text));
        self
    }

    /// A paragraph of plain text.
    pub fn paragraph(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
        self
    }

    /// A table: header cells and rows of cells (plain text).
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>]) -> &mut Self {
        self.body.push_str("<table>\n<tr>");
        for h in header {
            let _ = write!(self.body, "<th>{}</th>", escape(h));
        }
        self.body.push_str("</tr>\n");
        for r in rows {
            self.body.push_str("<tr>");
            for c in r {
                let _ = write!(self.body, "<td>{}</td>", escape(c));
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
        self
    }

    /// A figure: image file (relative path) and caption.
    pub fn figure(&mut self, src: &str, caption: &str) -> &mut Self {
        let _ = writeln!(
            self.body,
            "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
            escape(src),
            escape(caption),
            escape(caption)
        );
        self
    }

    /// The whole document.
    pub fn render(&self, title: &str, intro: &str) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n<style>\n\
             body {{ font-family: sans-serif; max-width: 1150px; margin: 2em auto; padding: 0 1em; color: #222; }}\n\
             h1 {{ font-size: 1.6em; }} h2 {{ margin-top: 2em; border-bottom: 1px solid #ccc; }}\n\
             table {{ border-collapse: collapse; margin: 1em 0; font-size: 0.92em; }}\n\
             th, td {{ border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: right; }}\n\
             th {{ background: #f0f0f0; }} td:first-child, th:first-child {{ text-align: left; }}\n\
             figure {{ margin: 1em 0; }} img {{ max-width: 100%; border: 1px solid #ddd; }}\n\
             figcaption {{ font-size: 0.9em; color: #555; }}\n</style>\n</head>\n<body>\n<h1>{t}</h1>\n<p>{i}</p>\n{b}</body>\n</html>\n",
            t = escape(title),
            i = escape(intro),
            b = self.body
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_headings_get_ids() {
        let mut p = Page::default();
        p.heading("Table III").paragraph("a < b & c");
        let s = p.render("T", "i");
        assert!(s.contains("<h2 id=\"table-iii\">Table III</h2>"));
        assert!(s.contains("a &lt; b &amp; c"));
    }
}
