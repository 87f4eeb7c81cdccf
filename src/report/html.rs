//! A small Markdown-to-HTML converter for the report: headings, paragraphs, pipe tables, fenced
//! code, bullet lists, inline code, bold and italics. Enough for the text the sections produce;
//! not a general Markdown implementation.

/// Escape `&`, `<`, `>` and `"` for HTML text and attributes.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Inline markup: `code`, **bold**, *italic* (on escaped text).
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in s.split('`').enumerate() {
        if k % 2 == 1 {
            out.push_str(&format!("<code>{}</code>", escape(part)));
        } else {
            out.push_str(&emphasis(&escape(part)));
        }
    }
    out
}

fn emphasis(s: &str) -> String {
    let bold = wrap_pairs(s, "**", "strong");
    wrap_pairs(&bold, "*", "em")
}

/// Replace pairs of `mark` by `<tag>…</tag>`; an unpaired mark stays as it is.
fn wrap_pairs(s: &str, mark: &str, tag: &str) -> String {
    let parts: Vec<&str> = s.split(mark).collect();
    if parts.len() < 3 {
        return s.to_string();
    }
    let mut out = String::new();
    for (k, p) in parts.iter().enumerate() {
        if k > 0 {
            let pairs_closed = k.is_multiple_of(2);
            let last_unpaired = k == parts.len() - 1 && parts.len().is_multiple_of(2);
            if last_unpaired {
                out.push_str(mark);
            } else if pairs_closed {
                out.push_str(&format!("</{tag}>"));
            } else {
                out.push_str(&format!("<{tag}>"));
            }
        }
        out.push_str(p);
    }
    out
}

fn table_row(line: &str, cell: &str) -> String {
    let cells: Vec<String> = line
        .trim()
        .trim_matches('|')
        .split('|')
        .map(|c| format!("<{cell}>{}</{cell}>", inline(c.trim())))
        .collect();
    format!("<tr>{}</tr>\n", cells.concat())
}

fn is_separator(line: &str) -> bool {
    let t = line.trim();
    t.starts_with('|') && t.chars().all(|c| matches!(c, '|' | '-' | ':' | ' '))
}

/// The ids given to a page's headings, unique within the page, and the headings for its table
/// of contents (level, id, HTML text) in page order.
#[derive(Debug, Default)]
pub struct Anchors {
    used: std::collections::BTreeSet<String>,
    /// The headings with their ids: (level 1–6, id, heading as HTML).
    pub headings: Vec<(usize, String, String)>,
}

impl Anchors {
    /// A fresh id for a heading of `text` (letters and digits lower-cased, runs of anything
    /// else as one `-`; `-2`, `-3`, … where the page already has it), recorded with the heading.
    pub fn heading(&mut self, level: usize, text: &str, html: &str) -> String {
        let mut slug = String::new();
        for c in text.chars().flat_map(char::to_lowercase) {
            if c.is_alphanumeric() {
                slug.push(c);
            } else if !slug.is_empty() && !slug.ends_with('-') {
                slug.push('-');
            }
        }
        let slug = match slug.trim_end_matches('-') {
            "" => "section".to_string(),
            s => s.to_string(),
        };
        let mut id = slug.clone();
        let mut k = 2;
        while self.used.contains(&id) {
            id = format!("{slug}-{k}");
            k += 1;
        }
        self.used.insert(id.clone());
        self.headings.push((level, id.clone(), html.to_string()));
        id
    }

    /// The table of contents: nested lists of links to every heading of level 2 and below.
    pub fn contents(&self) -> String {
        let mut out = String::from("<nav class=\"toc\"><p><strong>Contents</strong></p>\n");
        let mut open: Vec<usize> = Vec::new(); // the levels of the lists still open
        for (level, id, html) in self.headings.iter().filter(|h| h.0 >= 2) {
            while open.last().is_some_and(|&top| top > *level) {
                out.push_str("</li>\n</ul>\n");
                open.pop();
            }
            if open.last() == Some(level) {
                out.push_str("</li>\n");
            } else {
                out.push_str("<ul>\n");
                open.push(*level);
            }
            out.push_str(&format!("<li><a href=\"#{id}\">{html}</a>"));
        }
        out.push_str(&"</li>\n</ul>\n".repeat(open.len()));
        out.push_str("</nav>\n");
        out
    }
}

/// Convert Markdown text to an HTML fragment (headings with ids unique within the fragment).
pub fn markdown_to_html(md: &str) -> String {
    markdown_to_html_in(md, &mut Anchors::default())
}

/// Convert Markdown text to an HTML fragment, its headings' ids drawn from `anchors` (unique
/// across a page made of several fragments).
pub fn markdown_to_html_in(md: &str, anchors: &mut Anchors) -> String {
    let lines: Vec<&str> = md.lines().collect();
    let mut out = String::new();
    let mut i = 0;
    let mut para: Vec<&str> = Vec::new();
    let flush = |para: &mut Vec<&str>, out: &mut String| {
        if !para.is_empty() {
            out.push_str(&format!("<p>{}</p>\n", inline(&para.join(" "))));
            para.clear();
        }
    };
    while i < lines.len() {
        let line = lines[i];
        let t = line.trim_start();
        if t.starts_with("```") {
            flush(&mut para, &mut out);
            let end = (i + 1..lines.len())
                .find(|&j| lines[j].trim_start().starts_with("```"))
                .unwrap_or(lines.len());
            out.push_str(&format!(
                "<pre>{}</pre>\n",
                escape(&lines[i + 1..end].join("\n"))
            ));
            i = end + 1;
            continue;
        }
        if let Some(level) = (1..=6).find(|&l| t.starts_with(&format!("{} ", "#".repeat(l)))) {
            flush(&mut para, &mut out);
            let text = t[level + 1..].trim();
            let html = inline(text);
            let id = anchors.heading(level, text, &html);
            out.push_str(&format!("<h{level} id=\"{id}\">{html}</h{level}>\n"));
        } else if t.starts_with('|') && lines.get(i + 1).is_some_and(|l| is_separator(l)) {
            flush(&mut para, &mut out);
            out.push_str("<table>\n");
            out.push_str(&table_row(t, "th"));
            i += 2;
            while i < lines.len() && lines[i].trim_start().starts_with('|') {
                out.push_str(&table_row(lines[i], "td"));
                i += 1;
            }
            out.push_str("</table>\n");
            continue;
        } else if let Some(item) = t.strip_prefix("- ").or_else(|| t.strip_prefix("* ")) {
            flush(&mut para, &mut out);
            out.push_str("<ul>\n");
            out.push_str(&format!("<li>{}</li>\n", inline(item)));
            while let Some(next) = lines.get(i + 1).and_then(|l| {
                let l = l.trim_start();
                l.strip_prefix("- ").or_else(|| l.strip_prefix("* "))
            }) {
                out.push_str(&format!("<li>{}</li>\n", inline(next)));
                i += 1;
            }
            out.push_str("</ul>\n");
        } else if t.is_empty() {
            flush(&mut para, &mut out);
        } else {
            para.push(t);
        }
        i += 1;
    }
    flush(&mut para, &mut out);
    out
}
