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

/// Convert Markdown text to an HTML fragment.
pub fn markdown_to_html(md: &str) -> String {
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
            out.push_str(&format!(
                "<h{level}>{}</h{level}>\n",
                inline(t[level + 1..].trim())
            ));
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
