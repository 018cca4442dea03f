//! The `landform` command.

#![forbid(unsafe_code)]

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;
use landform::WorldConfig;
use landform_cli::args::{Cli, Command, PresetCommand};
use landform_cli::{analyze, bench, export, generate, messages, tiles, Failure};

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

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return messages::parse_failure(&e, "landform"),
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", messages::one_line(&format!("{:#}", f.error)));
            ExitCode::from(f.code)
        }
    }
}
