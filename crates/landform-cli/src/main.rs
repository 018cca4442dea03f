//! The `landform` command.

#![forbid(unsafe_code)]

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;
use landform::WorldConfig;
use landform_cli::args::{Cli, Command, PresetCommand};
use landform_cli::{bench, export, generate, tiles, Failure};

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
    }
}

/// Writes to stdout; a closed pipe (`landform preset show default | head`) ends quietly.
fn write_out(out: &mut impl Write, text: &str) {
    if out.write_all(text.as_bytes()).is_err() {
        std::process::exit(0);
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}
