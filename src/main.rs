//! The `granflow` command line.

use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use granflow::verify::{self, Options, Quantity};

#[derive(Parser)]
#[command(
    name = "granflow",
    version,
    about = "DEM-CFD of fluidized-bed spray granulators"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run verification cases: each quantity against an independent reference.
    Verify {
        /// Cases to run (see --list).
        cases: Vec<String>,
        /// Run every case.
        #[arg(long)]
        all: bool,
        /// Fewer settings per case.
        #[arg(long)]
        quick: bool,
        /// Repeat each case over its cost knob (error against cost); exits 0
        /// even where coarse settings miss the tolerance.
        #[arg(long)]
        sweep: bool,
        /// One JSON object per line and quantity.
        #[arg(long)]
        json: bool,
        /// List the cases.
        #[arg(long)]
        list: bool,
    },
    /// Markdown tables from the JSON lines of `granflow verify --json`.
    Report {
        /// File of JSON lines (`-` for standard input).
        input: String,
        /// Pivot a sweep: one row per value of this parameter.
        #[arg(long)]
        sweep_knob: Option<String>,
        /// Write here (atomically: a temporary file, then a rename) instead of
        /// standard output.
        #[arg(long)]
        output: Option<std::path::PathBuf>,
    },
}

fn report(input: &str, knob: Option<&str>, output: Option<&std::path::Path>) -> ExitCode {
    let text = if input == "-" {
        std::io::read_to_string(std::io::stdin())
    } else {
        std::fs::read_to_string(input)
    };
    let text = match text {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read input {input:?}: {e}");
            return ExitCode::from(2);
        }
    };
    let md = match knob {
        Some(k) => granflow::report::sweep_table(&text, k),
        None => granflow::report::tables(&text),
    };
    let md = match md {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: input {input:?}: {e}");
            return ExitCode::from(2);
        }
    };
    match output {
        None => {
            print!("{md}");
            ExitCode::SUCCESS
        }
        Some(path) => match granflow::write_atomically(path, md.as_bytes()) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: cannot write output {}: {e}", path.display());
                ExitCode::from(1)
            }
        },
    }
}

fn print_text(out: &mut impl Write, q: &Quantity) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<4} {:<22} {:<52} ref {:>12.6e}  got {:>12.6e}  err {:>9.2e} (tol {:.0e})  {:.3}s",
        if q.pass { "ok" } else { "FAIL" },
        q.case,
        q.quantity,
        q.reference,
        q.value,
        q.error(),
        q.tolerance,
        q.wall_s
    )
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let (cases, all, quick, sweep, json, list) = match cli.command {
        Command::Verify {
            cases,
            all,
            quick,
            sweep,
            json,
            list,
        } => (cases, all, quick, sweep, json, list),
        Command::Report {
            input,
            sweep_knob,
            output,
        } => return report(&input, sweep_knob.as_deref(), output.as_deref()),
    };
    if list {
        for c in verify::cases() {
            println!("{:<22} {}", c.name, c.description);
        }
        return ExitCode::SUCCESS;
    }
    let selected: Vec<verify::Case> = if all || cases.is_empty() {
        verify::cases()
    } else {
        let mut v = Vec::new();
        for name in &cases {
            match verify::find(name) {
                Some(c) => v.push(c),
                None => {
                    eprintln!(
                        "error: unknown verification case {name:?}; `granflow verify --list` names them"
                    );
                    return ExitCode::from(2);
                }
            }
        }
        v
    };
    let opts = Options { quick };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let (mut passed, mut failed) = (0usize, 0usize);
    for c in selected {
        let qs = if sweep {
            match c.sweep {
                Some(s) => s(&opts),
                None => {
                    eprintln!("note: case {} has no sweep; running it once", c.name);
                    (c.run)(&opts)
                }
            }
        } else {
            (c.run)(&opts)
        };
        for q in &qs {
            let r = if json {
                serde_json::to_string(q)
                    .map_err(std::io::Error::other)
                    .and_then(|s| writeln!(out, "{s}"))
            } else {
                print_text(&mut out, q)
            };
            if r.is_err() {
                return ExitCode::from(1);
            }
            if q.pass {
                passed += 1;
            } else {
                failed += 1;
            }
        }
    }
    eprintln!("verify: {passed} passed, {failed} failed");
    // A sweep maps error against cost: its coarse settings are meant to miss
    // the tolerance, so only a plain run fails on a failed quantity.
    if failed == 0 || sweep {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
