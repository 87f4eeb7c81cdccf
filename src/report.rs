//! Report sections: each part of the project (kernels, study, criterion, solver) contributes a
//! [`Section`] of Markdown text and figures to the `reproduce` report.

use std::path::PathBuf;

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
}
