//! `wobble explore`: the interactive stability explorer in the browser (crate
//! `wobble-explore`): a local web server with the page embedded, no network needed.

use anyhow::{Context, Result};
use std::net::IpAddr;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Port to listen on (0: any free port).
    #[arg(long, default_value_t = 7171)]
    pub port: u16,
    /// Address to bind; anything but a loopback address exposes the explorer to the network.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: IpAddr,
    /// Open the page in the default browser (xdg-open / open).
    #[arg(long)]
    pub open: bool,
    /// Heavy requests (charts, simulations, stability) computed at the same time, each on a
    /// thread of its own: at most 4 per core, like --threads.
    #[arg(long, default_value_t = 2)]
    pub workers: usize,
}

pub fn run(a: Args) -> Result<()> {
    if wobble_explore::is_exposed(a.host) {
        errln!(
            "warning: --host {} is not a loopback address: anyone who can reach this machine can use the explorer",
            a.host
        );
    }
    let options = wobble_explore::Options {
        host: a.host,
        port: a.port,
        limits: wobble_explore::Limits {
            workers: a.workers,
            ..Default::default()
        },
    };
    options
        .limits
        .validate()
        .map_err(|e| anyhow::anyhow!("--workers {}: {}", e.value, e.allowed))?;
    let open = a.open;
    wobble_explore::serve(options, |addr| {
        let url = format!("http://{addr}/");
        // a stdout that cannot be written loses the line; the server still serves
        let _ = crate::write_stdout(format_args!(
            "wobble explore: serving on {url} (Ctrl-C to stop)\n"
        ));
        if open {
            let opener = if cfg!(target_os = "macos") {
                "open"
            } else {
                "xdg-open"
            };
            if let Err(e) = std::process::Command::new(opener).arg(&url).spawn() {
                errln!("warning: could not open a browser with {opener}: {e}");
            }
        }
    })
    .with_context(|| format!("cannot serve on {}:{}", a.host, a.port))
}
