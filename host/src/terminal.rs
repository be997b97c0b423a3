//! Text that came from elsewhere (an index, a handed file, a planner's message) made
//! safe to print: a control character could move the cursor, recolour or retitle the
//! terminal, or hide what is printed before it, so each one but the line break and
//! the tab is shown as `�`.

/// `text` with every control character but `\n` and `\t` replaced by U+FFFD.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '\n' | '\t' => c,
            c if c.is_control() => char::REPLACEMENT_CHARACTER,
            c => c,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn escape_sequences_are_defused_and_lines_kept() {
        assert_eq!(
            super::printable("a\u{1b}[2Jb\r\nc\td\u{7}\u{9b}"),
            "a\u{fffd}[2Jb\u{fffd}\nc\td\u{fffd}\u{fffd}"
        );
    }
}
