//! The prose the tool ships lives in `assets/` as Markdown-like text, included at
//! build time: `## heading` sections of paragraphs separated by blank lines. This
//! reads them; the text before the first heading says what the file is and is
//! skipped.

/// A heading and its paragraphs (a paragraph's lines joined by spaces; one that
/// starts with four spaces, an equation, is kept as it is).
pub type Section = (String, Vec<String>);

pub fn sections(text: &str) -> Vec<Section> {
    let mut out: Vec<Section> = Vec::new();
    for block in text.split("\n## ").skip(1) {
        let (heading, body) = block.split_once('\n').unwrap_or((block, ""));
        let paragraphs = body
            .split("\n\n")
            .map(|p| p.trim_matches('\n'))
            .filter(|p| !p.trim().is_empty())
            .map(|p| if p.starts_with("    ") { p.to_string() } else { p.lines().collect::<Vec<_>>().join(" ") })
            .collect();
        out.push((heading.trim().to_string(), paragraphs));
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn sections_split_by_heading_and_blank_line() {
        let s = super::sections("preamble\n\n## One\n\nfirst line\nsecond\n\n    x = 1\n\n## Two\ntext\n");
        assert_eq!(s.len(), 2);
        assert_eq!(s[0], ("One".to_string(), vec!["first line second".to_string(), "    x = 1".to_string()]));
        assert_eq!(s[1].1, vec!["text".to_string()]);
    }
}
