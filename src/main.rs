//! pulsescope command line: parse arguments and hand over to the library.
use clap::Parser;

fn main() {
    let cli = pulsescope::cli::Cli::parse();
    if let Err(e) = pulsescope::cli::dispatch(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.code);
    }
}
