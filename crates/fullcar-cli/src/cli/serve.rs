//! `fullcar serve`: the explorer in the browser, on a local port.

use std::io::Write;
use std::net::{IpAddr, SocketAddr};
use std::time::Duration;

use clap::Args;

pub const EXAMPLES: &str = "Examples:
  fullcar serve                     # then open http://127.0.0.1:8642/
  fullcar serve --port 0            # any free port, printed
  fullcar serve --timeout 120       # let one computation take up to two minutes";

#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The port to listen on; 0 takes any free one (the address is printed).
    #[arg(long, default_value_t = 8642, value_name = "N")]
    port: u16,
    /// The address to listen on. The server has no login: an address other than loopback lets
    /// anyone who reaches it run computations, and is warned about.
    #[arg(long, default_value = "127.0.0.1", value_name = "ADDR")]
    host: IpAddr,
    /// The longest one request's computation may take, s (then it is given up and refused).
    #[arg(
        long,
        default_value_t = 30.0,
        value_name = "S",
        allow_hyphen_values = true
    )]
    timeout: f64,
}

pub fn run(args: &ServeArgs) -> anyhow::Result<()> {
    if !(args.timeout.is_finite() && args.timeout > 0.0 && args.timeout <= 86_400.0) {
        return Err(super::Usage(format!(
            "--timeout {} is not allowed: it must be above 0 and at most 86400 s",
            fullcar::Num(args.timeout)
        ))
        .into());
    }
    let wanted = SocketAddr::new(args.host, args.port);
    let listener = std::net::TcpListener::bind(wanted)
        .map_err(|e| anyhow::anyhow!("cannot listen on {wanted}: {e}"))?;
    let bound = listener.local_addr()?;
    if !args.host.is_loopback() {
        eprintln!(
            "fullcar: warning: listening on {bound}, not on loopback: anyone who can reach this address can run computations here (there is no login)"
        );
    }
    let mut options = crate::serve::Options::new(bound);
    options.timeout = Duration::from_secs_f64(args.timeout);
    let shown = match bound.ip() {
        IpAddr::V6(_) => format!("http://[{}]:{}/", bound.ip(), bound.port()),
        IpAddr::V4(_) => format!("http://{bound}/"),
    };
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "fullcar serve: the explorer is at {shown} (Ctrl-C stops it)"
    )?;
    out.flush()?;
    drop(out);
    crate::serve::serve(listener, options).map_err(|e| anyhow::anyhow!("the server stopped: {e}"))
}
