//! The `sprung` command line: a thin wrapper around [`sprung::cli::run`].

use std::io::Write;

fn main() {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    let mut out = stdout.lock();
    let mut err = stderr.lock();
    let code = sprung::cli::run(args, &mut out, &mut err);
    let _ = err.flush();
    std::process::exit(code);
}
