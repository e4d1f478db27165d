//! `ahv`: the command-line face of the ahv library ([`ahv_cli::run`] does the work).

use std::process::ExitCode;

fn main() -> ExitCode {
    // A closed pipe (`ahv … | head`) ends the program quietly, as for any Unix filter,
    // instead of the panic `println!` raises on a failed write.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(why) = message.strip_prefix("failed printing to stdout: ") {
            // A closed pipe is the reader's choice: quiet, as any Unix filter. Any other
            // failure (a full disk, `> /dev/full`) is said, in one line.
            if why.contains("Broken pipe") {
                std::process::exit(141);
            }
            eprintln!("error: cannot write to standard output: {why}");
            std::process::exit(2);
        }
        default_hook(info);
    }));
    ExitCode::from(ahv_cli::run(std::env::args_os()))
}
