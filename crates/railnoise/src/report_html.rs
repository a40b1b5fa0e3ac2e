//! `report.html`: the run's `report.md` rendered for a browser.
//!
//! Every `railnoise run` ends by writing `report.md` (headline table, plots, then tables) and,
//! beside it, the same text as one self-contained HTML page: CommonMark with GitHub tables,
//! the SVG plots referenced by their relative paths (so the folder can be moved or zipped),
//! wide tables scrolled inside their own box rather than overlapping the text. Markdown stays
//! the record; the HTML is derived from it and rewritten whenever the report is.

use std::path::{Path, PathBuf};

use pulldown_cmark::{html, Event, HeadingLevel, Options, Parser, Tag, TagEnd};

use crate::output::OutputError;

/// The page's style: readable line length, ruled tables, plots no wider than the page.
const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;\
max-width:70rem;margin:2rem auto;padding:0 1rem;line-height:1.45;color:#222}\
h1{font-size:1.6rem}h2{font-size:1.25rem;margin-top:2rem;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:0.8rem 0;display:block;overflow-x:auto;max-width:100%}\
th,td{border:1px solid #bbb;padding:0.2rem 0.5rem;text-align:right;white-space:nowrap}\
th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}\
img{max-width:100%;height:auto;display:block;margin:0.8rem 0}\
code{background:#f4f4f4;padding:0 0.2rem}";

/// `markdown` as a complete HTML page titled `title` (the title is escaped).
pub fn render(markdown: &str, title: &str) -> String {
    let mut opts = Options::empty();
    opts.insert(Options::ENABLE_TABLES);
    opts.insert(Options::ENABLE_STRIKETHROUGH);
    let mut body = String::with_capacity(markdown.len() * 2);
    html::push_html(&mut body, Parser::new_ext(markdown, opts));
    let mut escaped = String::with_capacity(title.len());
    for c in title.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            c => escaped.push(c),
        }
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{escaped}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n"
    )
}

/// Render `<dir>/report.md` into `<dir>/report.html` (written to a temporary file, then
/// renamed). Returns the path written, or `None` when the folder has no `report.md` (a
/// shard or a dry run writes none).
pub fn write(dir: &Path) -> Result<Option<PathBuf>, OutputError> {
    let md_path = dir.join("report.md");
    let markdown = match std::fs::read_to_string(&md_path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => {
            return Err(OutputError::Io {
                path: md_path.display().to_string(),
                action: "read the report",
                source,
            })
        }
    };
    let title = first_heading(&markdown).unwrap_or_else(|| "railnoise report".into());
    let page = render(&markdown, &title);
    let out = dir.join("report.html");
    let tmp = dir.join(".report.html.tmp");
    let io = |action: &'static str, path: &Path| {
        let path = path.display().to_string();
        move |source| OutputError::Io {
            path,
            action,
            source,
        }
    };
    std::fs::write(&tmp, page).map_err(io("write the HTML report", &tmp))?;
    std::fs::rename(&tmp, &out).map_err(io("rename the HTML report into place", &out))?;
    Ok(Some(out))
}

/// The plain text of the first level-1 heading (entities and escapes resolved), for the
/// page's `<title>`.
fn first_heading(markdown: &str) -> Option<String> {
    let mut inside = false;
    let mut text = String::new();
    for event in Parser::new(markdown) {
        match event {
            Event::Start(Tag::Heading {
                level: HeadingLevel::H1,
                ..
            }) => inside = true,
            Event::End(TagEnd::Heading(HeadingLevel::H1)) if inside => return Some(text),
            Event::Text(t) | Event::Code(t) if inside => text.push_str(&t),
            _ => {}
        }
    }
    None
}
