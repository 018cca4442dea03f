//! The `landform` command.

#![forbid(unsafe_code)]

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;
use landform::WorldConfig;
use landform_cli::args::{Cli, Command, PresetCommand};
use landform_cli::{analyze, bench, export, generate, tiles, Failure};

/// mimalloc rather than the system's allocator: a chunk, a mesh or a tile allocates planes of
/// a few hundred kilobytes and frees them, which glibc's allocator hands back to the kernel and
/// faults in afresh each time (page faults and their zeroing were 40 % of a chunk's time).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Generate(args) => generate::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Tiles(args) => tiles::run(&args),
        Command::Preset(PresetCommand::List) => {
            let mut out = std::io::stdout().lock();
            for (name, text) in landform::config::PRESETS {
                let summary = text
                    .lines()
                    .next()
                    .unwrap_or("")
                    .trim_start_matches('#')
                    .trim();
                write_out(&mut out, &format!("{name:<10} {summary}\n"))
            }
            Ok(())
        }
        Command::Preset(PresetCommand::Show { name }) => {
            let text = WorldConfig::preset_text(&name).ok_or_else(|| {
                Failure::input(landform::ConfigError::UnknownPreset(name.clone()))
            })?;
            write_out(&mut std::io::stdout().lock(), text);
            Ok(())
        }
        Command::Bench(args) => bench::run(&args),
        Command::Analyze(args) => analyze::run(&args),
    }
}

/// Writes to stdout; a closed pipe (`landform preset show default | head`) ends quietly.
fn write_out(out: &mut impl Write, text: &str) {
    if out.write_all(text.as_bytes()).is_err() {
        std::process::exit(0);
    }
}

/// `text` on one line: control characters (a newline in a value) shown as escapes.
fn one_line(text: &str) -> String {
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

/// A rendered clap error split into its message and what clap adds after it: the trailing
/// paragraphs that are clap's own (a tip, the usage line, the hint to try `--help`). A value
/// that holds a blank line and words like those stays in the message, to be escaped: the usage
/// clap writes quotes nothing, and the message's own words follow a value in its paragraph.
fn split_clap_error(text: &str) -> (&str, &str) {
    let clap_own = |p: &str| {
        p == "For more information, try '--help'."
            || p.starts_with("  tip: ")
            || (p.starts_with("Usage: landform") && !p.contains(['\'', '`']))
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

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // One line of error however odd the value, then clap's tips, usage and hint as
            // clap writes them.
            let text = e.render().to_string();
            let (message, rest) = split_clap_error(&text);
            let message = one_line(message.trim_end());
            if rest.is_empty() {
                eprintln!("{message}");
            } else {
                eprint!("{message}{rest}");
            }
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", one_line(&format!("{:#}", f.error)));
            ExitCode::from(f.code)
        }
    }
}
