//! Report sections: each part of the project (kernels, study, criterion, solver) contributes a
//! [`Section`] of Markdown text and figures to the `reproduce` report, written by [`write()`] as
//! `report.md` (figures linked) and a self-contained `report.html` (figures embedded as base64
//! PNG, readable in a browser without the rest of the directory), which opens with a table of
//! contents linking to every heading (each has an `id`).

mod html;

pub use html::{Anchors, markdown_to_html, markdown_to_html_in};

use crate::error::Error;
use base64::Engine;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One section of the report.
#[derive(Clone, Debug, Default)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// Body in Markdown (tables, paragraphs); figure references are added from `figures`.
    pub markdown: String,
    /// Figures (PNG paths, relative to the report directory or absolute) with captions.
    pub figures: Vec<(PathBuf, String)>,
}

impl Section {
    /// A section with a title and no content.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            ..Default::default()
        }
    }

    /// A section with a title and a Markdown body.
    pub fn with_markdown(title: impl Into<String>, markdown: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            markdown: markdown.into(),
            figures: Vec::new(),
        }
    }

    /// Add a figure (PNG path, caption).
    pub fn figure(mut self, png: impl Into<PathBuf>, caption: impl Into<String>) -> Self {
        self.figures.push((png.into(), caption.into()));
        self
    }

    /// The section as Markdown (`## title`, body, then one image line per figure).
    pub fn to_markdown(&self) -> String {
        let mut s = format!("## {}\n\n{}\n", self.title, self.markdown.trim_end());
        for (path, caption) in &self.figures {
            s.push_str(&format!(
                "\n![{caption}]({})\n\n*{caption}*\n",
                path.display()
            ));
        }
        s
    }

    /// The section as HTML with its figures embedded as base64 PNG; `dir` resolves relative
    /// figure paths. A missing figure is an error.
    pub fn to_html(&self, dir: &Path) -> Result<String, Error> {
        self.to_html_in(dir, &mut Anchors::default())
    }

    /// [`Section::to_html`] with the ids of its headings drawn from `anchors`, so that they
    /// are unique across the page.
    pub fn to_html_in(&self, dir: &Path, anchors: &mut Anchors) -> Result<String, Error> {
        let title = html::escape(&self.title);
        let id = anchors.heading(2, &self.title, &title);
        let mut s = format!(
            "<section>\n<h2 id=\"{id}\">{title}</h2>\n{}",
            markdown_to_html_in(&self.markdown, anchors)
        );
        for (path, caption) in &self.figures {
            let full = if path.is_absolute() {
                path.clone()
            } else {
                dir.join(path)
            };
            let png = std::fs::read(&full).map_err(|e| Error::io(&full, e))?;
            let data = base64::engine::general_purpose::STANDARD.encode(png);
            let caption = html::escape(caption);
            s.push_str(&format!(
                "<figure><img alt=\"{caption}\" src=\"data:image/png;base64,{data}\"><figcaption>{caption}</figcaption></figure>\n"
            ));
        }
        s.push_str("</section>\n");
        Ok(s)
    }
}

const STYLE: &str = "body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;line-height:1.4}\
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.2em .5em;text-align:right}\
th{background:#eee}pre{background:#f6f6f6;padding:.5em;overflow-x:auto}img{max-width:100%}\
figure{margin:1em 0}figcaption{font-style:italic;color:#444}nav.toc ul{margin:.2em 0}";

/// Write `dir/report.md` and the self-contained `dir/report.html` from `sections`, atomically.
/// Returns the two paths.
pub fn write(dir: &Path, title: &str, sections: &[Section]) -> Result<(PathBuf, PathBuf), Error> {
    let mut md = format!("# {title}\n\n");
    let mut anchors = Anchors::default();
    let h1 = html::escape(title);
    let top = anchors.heading(1, title, &h1);
    let mut body = String::new();
    for s in sections {
        md.push_str(&s.to_markdown());
        md.push('\n');
        body.push_str(&s.to_html_in(dir, &mut anchors)?);
    }
    let body = format!("<h1 id=\"{top}\">{h1}</h1>\n{}{body}", anchors.contents());
    let md_path = dir.join("report.md");
    let html_path = dir.join("report.html");
    crate::io::atomic_write(&md_path, |w| w.write_all(md.as_bytes()))?;
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head>\n<body>\n{body}</body></html>\n",
        html::escape(title)
    );
    crate::io::atomic_write(&html_path, |w| w.write_all(page.as_bytes()))?;
    Ok((md_path, html_path))
}
