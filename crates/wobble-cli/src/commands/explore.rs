//! `wobble explore`: the interactive stability explorer in the browser (crate
//! `wobble-explore`): a local web server with the page embedded, no network needed.

use anyhow::{Context, Result};
use std::net::IpAddr;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Port to listen on (0: any free port).
    #[arg(long, default_value_t = 7171)]
    pub port: u16,
    /// Address to bind: an IP address or `localhost` (127.0.0.1); anything but a loopback
    /// address exposes the explorer to the network.
    #[arg(long, default_value = "127.0.0.1", value_parser = parse_host)]
    pub host: IpAddr,
    /// Open the page in the default browser (xdg-open / open).
    #[arg(long)]
    pub open: bool,
    /// Heavy requests (charts, simulations, stability) computed at the same time: 1 to 4
    /// per core.
    #[arg(long, default_value_t = 2)]
    pub workers: usize,
}

/// `--host`: an IP address, or `localhost` for the IPv4 loopback address (no name is
/// looked up: the explorer needs no network).
fn parse_host(text: &str) -> Result<IpAddr, String> {
    if text.eq_ignore_ascii_case("localhost") {
        return Ok(IpAddr::V4(std::net::Ipv4Addr::LOCALHOST));
    }
    text.parse().map_err(|_| {
        "expected an IP address (127.0.0.1, ::1, 0.0.0.0) or localhost; host names are not \
         looked up"
            .to_string()
    })
}

pub fn run(a: Args) -> Result<()> {
    if wobble_explore::is_exposed(a.host) {
        eprintln!(
            "warning: --host {} is not a loopback address: anyone who can reach this machine can use the explorer",
            a.host
        );
    }
    // before binding: a count the limiter cannot hold is refused with the limit named
    if let Err(e) = wobble_explore::Limits::check_workers(a.workers) {
        anyhow::bail!("--workers {}: {e}", a.workers);
    }
    let options = wobble_explore::Options {
        host: a.host,
        port: a.port,
        limits: wobble_explore::Limits {
            workers: a.workers,
            ..Default::default()
        },
    };
    let open = a.open;
    wobble_explore::serve(options, |addr| {
        let url = format!("http://{addr}/");
        println!("wobble explore: serving on {url} (Ctrl-C to stop)");
        if open {
            let opener = if cfg!(target_os = "macos") {
                "open"
            } else {
                "xdg-open"
            };
            if let Err(e) = std::process::Command::new(opener).arg(&url).spawn() {
                eprintln!("warning: could not open a browser with {opener}: {e}");
            }
        }
    })
    .with_context(|| format!("cannot serve on {}:{}", a.host, a.port))
}
