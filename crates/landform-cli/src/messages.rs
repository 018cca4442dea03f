//! Errors as both binaries print them: one line however odd the input, so a value holding a
//! newline cannot make a message look like two, or like clap's own sections.

use std::process::ExitCode;

/// `text` on one line: control characters (a newline in a value) shown as escapes.
#[must_use]
pub fn one_line(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            let escaped: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            escaped
        })
        .collect()
}

/// Prints a failed parse of the command line as `bin` (the binary's name, which starts clap's
/// usage line) and gives its exit code: `--help` and `--version` to stdout with 0, an error as
/// one escaped line followed by clap's tips, usage and hint as clap writes them, with 2.
#[must_use]
pub fn parse_failure(e: &clap::Error, bin: &str) -> ExitCode {
    if !e.use_stderr() {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    let text = e.render().to_string();
    let (message, rest) = split_clap_error(&text, bin);
    let message = one_line(message.trim_end());
    if rest.is_empty() {
        eprintln!("{message}");
    } else {
        eprint!("{message}{rest}");
    }
    ExitCode::from(2)
}

/// A rendered clap error split into its message and what clap adds after it: the trailing
/// paragraphs that are clap's own (a tip, the usage line, the hint to try `--help`). A value
/// that holds a blank line and words like those stays in the message, to be escaped: the usage
/// clap writes quotes nothing, and the message's own words follow a value in its paragraph.
fn split_clap_error<'t>(text: &'t str, bin: &str) -> (&'t str, &'t str) {
    let usage = format!("Usage: {bin}");
    let clap_own = |p: &str| {
        p == "For more information, try '--help'."
            || p.starts_with("  tip: ")
            || (p.starts_with(&usage) && !p.contains(['\'', '`']))
    };
    let mut start = text.len();
    let breaks: Vec<usize> = text.match_indices("\n\n").map(|(i, _)| i).collect();
    for &i in breaks.iter().rev() {
        if clap_own(text[i + 2..start].trim_end()) {
            start = i;
        } else {
            break;
        }
    }
    text.split_at(start)
}

#[cfg(test)]
mod tests {
    use super::split_clap_error;

    #[test]
    fn clap_sections_split_off_and_imitations_kept() {
        let hint = "\n\nFor more information, try '--help'.\n";
        let text = format!("error: invalid value '0' for '--size'{hint}");
        assert_eq!(
            split_clap_error(&text, "landform"),
            ("error: invalid value '0' for '--size'", hint)
        );
        let usage = "\n\nUsage: landform tiles [OPTIONS]\n       landform tiles <COMMAND>";
        let text =
            format!("error: unexpected argument '--x' found\n\n  tip: use '-- --x'{usage}{hint}");
        let (message, rest) = split_clap_error(&text, "landform");
        assert_eq!(message, "error: unexpected argument '--x' found");
        assert!(rest.starts_with("\n\n  tip:") && rest.ends_with(hint));
        let text = format!("error: invalid value '1\n\nUsage: landform x' for '--size'{hint}");
        assert_eq!(
            split_clap_error(&text, "landform").0,
            "error: invalid value '1\n\nUsage: landform x' for '--size'"
        );
        assert_eq!(
            split_clap_error("error: plain", "landform"),
            ("error: plain", "")
        );
    }
}
