//! The repository's citations of `docs/original/`: every `§N` that a source file or a
//! page cites names a section of the page it cites (`docs/original/PAGE.md §N`, or a
//! bare `§N` on that page itself), so that a renumbered page cannot leave a comment
//! pointing at nothing.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The pages of `docs/original/` that the code cites.
const PAGES: [&str; 4] = ["algorithms", "grid2d", "pomdp", "sbmp"];
/// How far (in bytes) after a page's name a bare `§N` still cites that page: a comment
/// names the page once and its sections after it.
const REACH: usize = 400;
/// The extensions of the files whose citations are checked.
const TEXT: [&str; 6] = ["rs", "md", "py", "sh", "toml", "txt"];

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the host crate lies in the repository")
        .to_path_buf()
}

/// The section number at the start of `text` (`3`, `4.2`), if any.
fn number_at(text: &str) -> Option<&str> {
    let end = text
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(text.len());
    let number = text[..end].trim_end_matches('.');
    (!number.is_empty()).then_some(number)
}

/// The sections a page numbers: its headings (`## §N ...`) and its numbered items
/// (`- **§N.M ...**`).
fn sections(page: &str) -> BTreeSet<String> {
    let path = repository().join(format!("docs/original/{page}.md"));
    let text = fs::read_to_string(&path).expect("a page of docs/original");
    text.lines()
        .filter_map(|line| {
            let rest = line.trim_start_matches('#').trim_start();
            let rest = rest.strip_prefix("- **").unwrap_or(rest);
            number_at(rest.strip_prefix('§')?).map(str::to_string)
        })
        .collect()
}

/// The text files of the repository, outside build outputs and hidden folders (Git's,
/// the installed libtorch's).
fn text_files(folder: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(folder).expect("a readable folder").flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.is_dir() {
            if !(name.starts_with('.') || matches!(name.as_str(), "target" | "runs")) {
                text_files(&path, out);
            }
        } else if (path.extension().and_then(|e| e.to_str())).is_some_and(|e| TEXT.contains(&e)) {
            out.push(path);
        }
    }
}

/// The page named at `text[at..]` (`original/pomdp.md`), if any.
fn page_at(text: &str, at: usize) -> Option<&'static str> {
    let rest = text[at..].strip_prefix("original/")?;
    PAGES.into_iter().find(|page| {
        rest.strip_prefix(page)
            .is_some_and(|r| r.starts_with(".md"))
    })
}

/// The line of `text` that holds byte `at`.
fn line_of(text: &str, at: usize) -> &str {
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    &text[start..end]
}

#[test]
fn every_citation_of_the_original_pages_names_a_section_they_have() {
    let root = repository();
    let numbered: Vec<(&str, BTreeSet<String>)> =
        PAGES.into_iter().map(|p| (p, sections(p))).collect();
    let has =
        |page: &str, number: &str| (numbered.iter()).any(|(p, s)| *p == page && s.contains(number));
    let mut files = Vec::new();
    text_files(&root, &mut files);
    let (mut checked, mut wrong) = (0, Vec::new());
    for file in files {
        let Ok(text) = fs::read_to_string(&file) else {
            continue;
        };
        let relative = file.strip_prefix(&root).expect("under the root");
        let own = (relative.parent() == Some(Path::new("docs/original")))
            .then(|| {
                PAGES
                    .into_iter()
                    .find(|p| relative.ends_with(format!("{p}.md")))
            })
            .flatten();
        let mut named: Option<(&str, usize)> = None;
        for (at, _) in text.char_indices() {
            if let Some(page) = page_at(&text, at) {
                named = Some((page, at));
                continue;
            }
            let Some(rest) = text[at..].strip_prefix('§') else {
                continue;
            };
            let Some(number) = number_at(rest) else {
                continue;
            };
            let line = line_of(&text, at);
            // The paper's own sections, and the placeholder that explains the form.
            if line.contains("Lee et al") || line.contains("PAGE.md") {
                continue;
            }
            let page = match named {
                Some((page, from)) if at - from < REACH => Some(page),
                _ => own,
            };
            // A range (`§N.M–N.K`) cites both ends.
            let after = &rest[number.len()..];
            let end = after.strip_prefix('–').and_then(number_at);
            for number in std::iter::once(number).chain(end) {
                checked += 1;
                match page {
                    Some(page) if has(page, number) => {}
                    Some(page) => wrong.push(format!(
                        "{}: §{number} is not a section of docs/original/{page}.md: {}",
                        relative.display(),
                        line.trim()
                    )),
                    None => wrong.push(format!(
                        "{}: §{number} names no page of docs/original/: {}",
                        relative.display(),
                        line.trim()
                    )),
                }
            }
        }
    }
    assert!(checked > 100, "only {checked} citations found");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
