//! `wobble`: dynamics and stability of a skateboard under human control.
//!
//! The binary parses arguments, calls the library (`wobble` for the numerics,
//! `wobble-report` for figures, files and the report) and prints; no numerics and no
//! figure logic live here.

/// `println!` for the results: a stdout that is full or closed (`> /dev/full`) is an error
/// of the enclosing function (which returns `anyhow::Result`), never a panic.
macro_rules! outln {
    () => {
        crate::write_stdout(format_args!("\n"))?
    };
    ($($t:tt)*) => {
        crate::write_stdout(format_args!("{}\n", format_args!($($t)*)))?
    };
}

/// `print!` likewise.
macro_rules! out {
    ($($t:tt)*) => {
        crate::write_stdout(format_args!($($t)*))?
    };
}

/// `eprintln!` for notes and warnings: a stderr that cannot be written (`2>/dev/full`)
/// loses them, and the run goes on.
macro_rules! errln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

mod commands;
mod declared;
mod input;

/// Write to stdout, flushed at each line; the error names stdout.
fn write_stdout(args: std::fmt::Arguments<'_>) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut o = std::io::stdout().lock();
    o.write_fmt(args)
        .and_then(|()| o.flush())
        .map_err(|e| anyhow::anyhow!("cannot write the results to stdout: {e}"))
}

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Dynamics and stability of a skateboard under human control — the models of
/// B. Várszegi, "The effect of time delay in skateboard balancing" (BME, 2013).
#[derive(Debug, Parser)]
#[command(
    name = "wobble",
    version,
    after_help = "Output folders (--out DIR) hold one run, whole: it is written into a temporary folder \
beside DIR and swapped in when done; a failed or killed run leaves DIR as it was. DIR's run.json \
lists what wobble wrote; a folder holding anything else is refused, never emptied."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the resolved parameters and every dimensionless group.
    Params(commands::params::Args),
    /// Linear stability of straight-line motion: verdict, rightmost roots, critical values.
    Stability(commands::stability::Args),
    /// Integrate a model (ODE or neutral DDE) and write the trajectory and the panels.
    Simulate(commands::simulate::Args),
    /// Stability charts: every chart of the thesis by name, or any two-parameter sweep.
    Chart(commands::chart::Args),
    /// Regenerate every table and figure of the thesis with our numbers beside the printed
    /// ones, into an HTML report (default folder `report/`).
    Reproduce(commands::reproduce::Args),
    /// Safe-perturbation map: the largest push σ(0) or φ(0) survived, over two parameters.
    Basin(commands::basin::Args),
    /// Amplitude of the steady oscillation of φ against a parameter, forward and backward.
    Amplitude(commands::amplitude::Args),
    /// Periodic orbits of the delayed skater continued from the Hopf points: branch,
    /// Floquet multipliers, sub-/supercritical verdict, bifurcation diagram.
    Orbits(commands::orbits::Args),
    /// Hopf normal form of the delayed skater: the first Lyapunov coefficient ℓ₁ at the
    /// Hopf points (sub-/supercritical, amplitude law), or a map of it over a plane.
    Hopf(commands::hopf::Args),
    /// Where to stand and which board: the gains of the largest delay margin over speed, the
    /// stable gain region, and the highest speed keeping a margin over two board parameters.
    Design(commands::design::Args),
    /// Equilibria of the self-balancing boards with types, eigenvalues and the Table 2.2 domain.
    Equilibria(commands::equilibria::Args),
    /// Phase portraits and the nonlinear figures (Figs 2.6, 2.7, 2.8, B.1, B.2).
    Portrait(commands::portrait::Args),
    /// Equilibrium bifurcation diagram φ* against V, s_t or ζ_V: branches, folds, pitchforks.
    Bifurcation(commands::bifurcation::Args),
    /// The skater under a random disturbance torque: fall probability within T (Wilson
    /// interval), survival curve, stationary variances; with --x/--y a fall-probability map.
    Ensemble(commands::ensemble::Args),
    /// Interactive stability explorer in the browser: a local web server (127.0.0.1).
    Explore(commands::explore::Args),
    /// Which analysis takes which model variant (and why not), and which face offers it:
    /// the table of docs/capabilities.md.
    Capabilities(commands::capabilities::Args),
}

/// The error's chain of causes on one line, each cause once: a cause whose text its
/// parent already shows (thiserror's `"integration failed: {0}"` over the same source,
/// or a context repeating its source) is not printed again; a control character quoted
/// anywhere (a newline in a path or a `--set` value) is escaped, `\n`.
fn one_line(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let c = wobble::fmt::one_line(&cause.to_string());
        if c.is_empty() || msg.contains(&c) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&c);
    }
    msg
}

/// Restore the default action of SIGPIPE (Rust ignores it, so `println!` into a closed
/// pipe — `wobble … | head` — panicked): the process then ends quietly, as Unix tools do.
/// Not for `wobble explore`, whose server must outlive a client that hangs up.
fn default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any thread is spawned; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// End on SIGINT, SIGTERM or SIGHUP without leaving an output folder's temporary behind:
/// the signals are blocked in every thread (set before any is spawned, inherited by all)
/// and one thread waits for them, removes the temporaries of the uncommitted output folders
/// ([`wobble_report::output::abandon_temporaries`]) and ends the process by the same
/// signal, as if it had not been caught. Not for `wobble explore`, which stops its server
/// on Ctrl-C itself (and starts a browser, which must not inherit the blocked signals).
fn clean_up_on_signals() {
    #[cfg(unix)]
    {
        const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];
        // SAFETY: sigset_t is plain data that sigemptyset initialises; called once at
        // start-up, before any other thread exists, so every later thread inherits the mask.
        let set = unsafe {
            let mut set: libc::sigset_t = std::mem::zeroed();
            libc::sigemptyset(&mut set);
            for s in SIGNALS {
                libc::sigaddset(&mut set, s);
            }
            if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
                return;
            }
            set
        };
        let waiter = std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                let mut sig: libc::c_int = 0;
                // SAFETY: `set` is an initialised signal set; `sig` a valid out pointer.
                if unsafe { libc::sigwait(&set, &mut sig) } != 0 {
                    return;
                }
                let _no_more_commits = wobble_report::output::abandon_temporaries();
                // SAFETY: the default action of a terminating signal, unblocked in this
                // thread and raised in it: the process ends as killed by `sig`.
                unsafe {
                    libc::signal(sig, libc::SIG_DFL);
                    let mut one: libc::sigset_t = std::mem::zeroed();
                    libc::sigemptyset(&mut one);
                    libc::sigaddset(&mut one, sig);
                    libc::pthread_sigmask(libc::SIG_UNBLOCK, &one, std::ptr::null_mut());
                    libc::raise(sig);
                }
                std::process::exit(128 + sig);
            });
        if waiter.is_err() {
            // no thread to wait: the signals keep their default action
            // SAFETY: `set` as above.
            unsafe {
                libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
            }
        }
    }
}

/// A command-line error of clap's (an unknown option, a value not among the choices, a
/// required argument missing) as one line, like every other refusal: its first paragraph
/// (the problem and, where clap lists them, the possible values) joined, and a pointer to
/// `--help`. Help and version requests print as clap prints them.
fn clap_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        e.exit();
    }
    let text = e.render().to_string();
    let first: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    let line = shorten_quoted(&first.join(" "));
    let line = line.strip_prefix("error: ").unwrap_or(&line);
    errln!("error: {} (see --help)", line.trim_end_matches(':'));
    ExitCode::from(2)
}

/// Clap quotes the value it refuses (`invalid value 'xxx…' for '--method <METHOD>'`) as
/// given, however long; each quoted piece is echoed as every other message echoes a
/// user's value ([`wobble::fmt::echo`]: at most 60 characters).
fn shorten_quoted(line: &str) -> String {
    let pieces: Vec<&str> = line.split('\'').collect();
    if pieces.len() < 3 {
        return line.to_string();
    }
    let last = pieces.len() - 1;
    pieces
        .iter()
        .enumerate()
        .map(|(i, p)| {
            // odd pieces are inside quotes (an unpaired last quote leaves its tail as is)
            if i % 2 == 1 && (i < last || last.is_multiple_of(2)) {
                wobble::fmt::echo(p)
            } else {
                (*p).to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("'")
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_error(e),
    };
    if !matches!(cli.command, Command::Explore(_)) {
        default_sigpipe();
        clean_up_on_signals();
    }
    if let Err(e) = wobble::executor::check_env_threads() {
        errln!("error: {e}");
        return ExitCode::from(2);
    }
    let result = match cli.command {
        Command::Params(a) => commands::params::run(a),
        Command::Capabilities(a) => commands::capabilities::run(a),
        Command::Stability(a) => commands::stability::run(a),
        Command::Simulate(a) => commands::simulate::run(a),
        Command::Chart(a) => commands::chart::run(a),
        Command::Reproduce(a) => commands::reproduce::run(a),
        Command::Equilibria(a) => commands::equilibria::run(a),
        Command::Portrait(a) => commands::portrait::run(a),
        Command::Basin(a) => commands::basin::run(a),
        Command::Amplitude(a) => commands::amplitude::run(a),
        Command::Design(a) => commands::design::run(a),
        Command::Orbits(a) => commands::orbits::run(a),
        Command::Hopf(a) => commands::hopf::run(a),
        Command::Bifurcation(a) => commands::bifurcation::run(a),
        Command::Ensemble(a) => commands::ensemble::run(a),
        Command::Explore(a) => commands::explore::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            errln!("error: {}", one_line(&e));
            ExitCode::from(2)
        }
    }
}
