//! The `hst` command line: argument parsing and the commands. `main.rs` only calls [`main`].
//!
//! Exit codes: 0 success, 1 invalid input (any diagnostic), 2 usage or I/O error.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use crate::case::{self, Loaded};
use crate::dsl::diagnostic::{Style, render_all};
use crate::dsl::{format::format_file, parse::parse};

/// Width of rendered diagnostics.
pub const DIAGNOSTIC_WIDTH: usize = 100;

#[derive(Parser, Debug)]
#[command(
    name = "hst",
    version,
    about = "Vibration of railway bridges under high-speed trains: multibody train, FE track and bridge, BEM soil",
    long_about = "hst reads a case file (.hst) describing a bridge, its track, the soil, a train and the \
                  analyses to run, and answers: modes and damping with and without soil-structure \
                  interaction, deck acceleration against train speed, time histories, spectra and \
                  wheel-rail forces.\n\nExit codes: 0 success, 1 invalid input, 2 usage or I/O error."
)]
struct Cli {
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto, global = true)]
    color: Color,
    #[command(subcommand)]
    command: Command,
}

#[derive(Copy, Clone, Debug, ValueEnum)]
enum Color {
    Auto,
    Always,
    Never,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Parse and validate case files; print every problem found.
    Check {
        /// Case files (.hst).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Rewrite case files in the canonical layout (comments are kept).
    Fmt {
        /// Do not write; exit 1 if a file is not in canonical layout.
        #[arg(long)]
        check: bool,
        /// Case files (.hst).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Print the resolved case: every value in SI with its source, and derived quantities.
    Show {
        /// A case file (.hst).
        file: PathBuf,
    },
    /// Run the analyses of a case and write the results.
    Run {
        /// A case file (.hst).
        file: PathBuf,
        /// Folder for results.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Print the language reference (Markdown), generated from the schema.
    Doc,
    /// Run the verification checks; write report.md, report.json and figures/*.svg; exit 1 if any fails.
    Verify {
        /// Folder for the report.
        #[arg(long, default_value = "verification-report")]
        out: PathBuf,
        /// Test-sized settings (what `cargo test` runs).
        #[arg(long)]
        quick: bool,
        /// Run only this family of checks.
        #[arg(long)]
        only: Option<String>,
    },
}

/// Output streams and style, so tests can capture them.
pub struct Io<'a> {
    pub stdout: &'a mut dyn Write,
    pub stderr: &'a mut dyn Write,
    pub style: Style,
}

/// The outcome of a command, as an exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    Ok = 0,
    Invalid = 1,
    Usage = 2,
}

impl Exit {
    fn worst(self, other: Exit) -> Exit {
        if (other as u8) > (self as u8) { other } else { self }
    }
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { Exit::Usage as u8 } else { 0 });
        }
    };
    let style = match cli.color {
        Color::Always => Style::Color,
        Color::Never => Style::Plain,
        Color::Auto => {
            if std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none() {
                Style::Color
            } else {
                Style::Plain
            }
        }
    };
    let mut stdout = std::io::stdout().lock();
    let mut stderr = std::io::stderr().lock();
    let mut io = Io {
        stdout: &mut stdout,
        stderr: &mut stderr,
        style,
    };
    let code = run_command(&cli.command, &mut io);
    ExitCode::from(code as u8)
}

fn run_command(command: &Command, io: &mut Io) -> Exit {
    match command {
        Command::Check { files } => {
            let mut exit = Exit::Ok;
            for f in files {
                let e = match load_file(f, io) {
                    Ok(r) => {
                        let _ = writeln!(io.stdout, "{}: ok ({} analyses)", f.display(), r.analysis_count());
                        Exit::Ok
                    }
                    Err(e) => e,
                };
                exit = exit.worst(e);
            }
            exit
        }
        Command::Fmt { check, files } => {
            let mut exit = Exit::Ok;
            for f in files {
                exit = exit.worst(fmt_file(f, *check, io));
            }
            exit
        }
        Command::Show { file } => match load_file(file, io) {
            Ok(Loaded::Beam(r)) => {
                let _ = write!(io.stdout, "{}", case::show::show_beam(&r));
                Exit::Ok
            }
            Ok(Loaded::Deck(r)) => {
                let _ = write!(io.stdout, "{}", case::show::show(&r));
                match crate::bridge::build(&r.case, crate::bridge::model::Parts::default()) {
                    Ok(model) => {
                        let _ = write!(io.stdout, "{}", model.summary());
                        if let Some(text) = crate::analysis::soil::describe(&model, &r.case) {
                            let _ = write!(io.stdout, "{text}");
                        }
                    }
                    Err(e) => {
                        let _ = writeln!(io.stdout, "\nfinite-element model: cannot be built: {e}");
                    }
                }
                Exit::Ok
            }
            Err(e) => e,
        },
        Command::Run { file, out } => match load_file(file, io) {
            Ok(r) => run(file, &r, out, io),
            Err(e) => e,
        },
        Command::Doc => {
            let _ = write!(io.stdout, "{}", case::docs::language_reference());
            Exit::Ok
        }
        Command::Verify { out, quick, only } => verify(out, *quick, only.as_deref(), io),
    }
}

/// `hst run`: every analysis is computed first; the files are written only when all succeeded.
fn run(file: &Path, r: &Loaded, out: &Path, io: &mut Io) -> Exit {
    let title = match r {
        Loaded::Deck(r) => &r.case.title,
        Loaded::Beam(r) => &r.case.title,
    };
    let _ = writeln!(io.stdout, "{}: {title}", file.display());
    let stderr = &mut io.stderr;
    let mut log = |line: &str| {
        let _ = writeln!(stderr, "  … {line}");
    };
    let result = match r {
        Loaded::Deck(r) => crate::analysis::run_case(&r.case, &mut log),
        Loaded::Beam(r) => crate::analysis::beam::run_beam_case(&r.case, &mut log),
    };
    let result = match result {
        Ok(result) => result,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {}: {e}", file.display());
            return Exit::Invalid;
        }
    };
    let _ = write!(io.stdout, "{}", result.text);
    let written = std::fs::create_dir_all(out).and_then(|()| {
        for (name, contents) in &result.files {
            write_atomically(&out.join(name), contents)?;
        }
        Ok(())
    });
    if let Err(e) = written {
        let _ = writeln!(io.stderr, "error: cannot write the results in {}: {e}", out.display());
        return Exit::Usage;
    }
    let _ = writeln!(io.stdout, "\n{} files written to {}", result.files.len(), out.display());
    Exit::Ok
}

fn verify(out: &Path, quick: bool, only: Option<&str>, io: &mut Io) -> Exit {
    use crate::verify;
    if let Some(name) = only
        && !verify::FAMILIES.iter().any(|f| f.name == name)
    {
        let names: Vec<&str> = verify::FAMILIES.iter().map(|f| f.name).collect();
        let _ = writeln!(
            io.stderr,
            "error: no check family `{name}`; families: {}",
            names.join(", ")
        );
        return Exit::Usage;
    }
    let settings = verify::Settings { quick };
    let stderr = &mut io.stderr;
    let started = std::time::Instant::now();
    let run = verify::run_reporting(settings, only, &mut |family, checks| {
        let passed = checks.iter().filter(|c| c.passed).count();
        let _ = writeln!(
            stderr,
            "verify: {family}: {passed} of {} passed ({} so far)",
            checks.len(),
            verify::seconds_text(started.elapsed().as_secs_f64())
        );
    });
    let _ = write!(io.stdout, "{}", verify::summary_table(&run.checks));
    let figures = verify::figures(&run.checks);
    let written = std::fs::create_dir_all(out.join("figures")).and_then(|()| {
        for (file, svg) in &figures {
            write_atomically(&out.join(file), svg.as_bytes())?;
        }
        write_atomically(&out.join("report.json"), verify::report_json(&run).as_bytes())?;
        write_atomically(&out.join("report.md"), verify::report_markdown(&run).as_bytes())
    });
    if let Err(e) = written {
        let _ = writeln!(io.stderr, "error: cannot write the report in {}: {e}", out.display());
        return Exit::Usage;
    }
    let _ = writeln!(io.stdout, "report: {}", out.join("report.md").display());
    if run.passed() == run.checks.len() {
        Exit::Ok
    } else {
        Exit::Invalid
    }
}

/// The text of a case file. A file that cannot be read is an I/O error (exit 2); one that is not
/// UTF-8 is invalid input (exit 1), reported at its first bad byte.
fn read_source(path: &Path, io: &mut Io) -> Result<String, Exit> {
    let bytes = std::fs::read(path).map_err(|e| {
        let _ = writeln!(io.stderr, "error: cannot read {}: {e}", path.display());
        Exit::Usage
    })?;
    crate::dsl::source::decode(bytes).map_err(|e| {
        let name = path.display().to_string();
        let _ = write!(
            io.stderr,
            "{}",
            render_all(&[e.diagnostic], &name, &e.lossy, io.style, DIAGNOSTIC_WIDTH)
        );
        Exit::Invalid
    })
}

/// Reads, parses and resolves a file, printing its diagnostics.
fn load_file(path: &Path, io: &mut Io) -> Result<Loaded, Exit> {
    let source = read_source(path, io)?;
    case::load_any(&source).map_err(|diags| {
        let name = path.display().to_string();
        let _ = write!(
            io.stderr,
            "{}",
            render_all(&diags, &name, &source, io.style, DIAGNOSTIC_WIDTH)
        );
        Exit::Invalid
    })
}

fn fmt_file(path: &Path, check: bool, io: &mut Io) -> Exit {
    let source = match read_source(path, io) {
        Ok(s) => s,
        Err(e) => return e,
    };
    let name = path.display().to_string();
    let file = match parse(&source) {
        Ok(f) => f,
        Err(d) => {
            let _ = write!(
                io.stderr,
                "{}",
                render_all(&[d], &name, &source, io.style, DIAGNOSTIC_WIDTH)
            );
            return Exit::Invalid;
        }
    };
    // The file keeps its line endings (those of its first line, if it mixes them).
    let ending = crate::dsl::source::LineEnding::of(&source);
    let formatted = ending.apply(&format_file(&file)).into_owned();
    if formatted == source {
        return Exit::Ok;
    }
    if check {
        let _ = writeln!(io.stdout, "{name}: not in canonical layout (run `hst fmt {name}`)");
        return Exit::Invalid;
    }
    match write_atomically(path, formatted.as_bytes()) {
        Ok(()) => {
            let _ = writeln!(io.stdout, "{name}: formatted");
            Exit::Ok
        }
        Err(e) => {
            let _ = writeln!(io.stderr, "error: cannot write {name}: {e}");
            Exit::Usage
        }
    }
}

/// Writes to a temporary file beside `path` and renames it, so an interrupted write never
/// leaves a half file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{file_name}.hst-tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Runs the command line on `args` (without the program name), for tests.
pub fn run_args(args: &[&str], stdout: &mut dyn Write, stderr: &mut dyn Write) -> Exit {
    let argv = std::iter::once("hst").chain(args.iter().copied());
    let cli = match Cli::try_parse_from(argv) {
        Ok(c) => c,
        Err(e) => {
            let _ = write!(stderr, "{e}");
            return if e.use_stderr() { Exit::Usage } else { Exit::Ok };
        }
    };
    let mut io = Io {
        stdout,
        stderr,
        style: Style::Plain,
    };
    run_command(&cli.command, &mut io)
}
