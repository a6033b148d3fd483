//! The release `sprung` binary's code layout. Where the linker is LLD (rustup's rustc on x86-64
//! Linux links with its own LLD since Rust 1.90), the functions that `sprung help` and `sprung
//! metrics` run (`scripts/link-order.txt`, written by `scripts/link-order.sh`) are placed first in
//! .text, together. Scattered over the binary's 1.6 MB of code, they spanned 22 windows of 64 KB,
//! and the kernel maps a file's code one such window per page fault (BENCHMARKS.md, "Tenth pass").
//! The layout changes no result; a symbol of the list that the binary lacks is skipped.
//!
//! The linker is not guessed: a trivial program is linked with the same rustc, target, flags and
//! linker and the ordering arguments, and only if that succeeds are they given to `sprung` (GNU ld,
//! which a distribution's rustc may use, has no such option). A debug build, another target, or
//! `SPRUNG_LINK_ORDER=0` links as before.

use std::env;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const LIST: &str = "scripts/link-order.txt";

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed={LIST}");
    for var in [
        "SPRUNG_LINK_ORDER",
        "RUSTFLAGS",
        "CARGO_ENCODED_RUSTFLAGS",
        "CARGO_BUILD_RUSTFLAGS",
        "CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUSTFLAGS",
        "CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_LINKER",
    ] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    let var = |k: &str| env::var(k).unwrap_or_default();
    let wanted = var("SPRUNG_LINK_ORDER") != "0"
        && var("TARGET") == "x86_64-unknown-linux-gnu"
        && var("PROFILE") == "release";
    let list = Path::new(&var("CARGO_MANIFEST_DIR")).join(LIST);
    if !wanted || !list.is_file() {
        return;
    }
    // `-Xlinker` and the option as two arguments, so that a comma in the path is not split.
    let args = [
        "-Xlinker".to_string(),
        format!("--symbol-ordering-file={}", list.display()),
        "-Xlinker".to_string(),
        "--no-warn-symbol-ordering".to_string(),
    ];
    if links_with(&args) {
        for arg in &args {
            println!("cargo:rustc-link-arg-bin=sprung={arg}");
        }
    }
}

/// Whether a trivial program links with `args` as this build links: the same rustc, target, flags
/// and configured linker (cargo gives it to build scripts as `RUSTC_LINKER`).
fn links_with(args: &[String]) -> bool {
    let (Some(rustc), Some(out)) = (env::var_os("RUSTC"), env::var_os("OUT_DIR")) else {
        return false;
    };
    let out = PathBuf::from(out);
    let source = out.join("link_order_probe.rs");
    if std::fs::write(&source, "fn main() {}\n").is_err() {
        return false;
    }
    let mut probe = Command::new(rustc);
    probe
        .arg("--target")
        .arg(env::var("TARGET").unwrap_or_default())
        .arg("--crate-name")
        .arg("link_order_probe")
        .arg("-o")
        .arg(out.join("link_order_probe"))
        .arg(&source);
    let flags = env::var("CARGO_ENCODED_RUSTFLAGS").unwrap_or_default();
    probe.args(flags.split('\x1f').filter(|f| !f.is_empty()));
    if let Some(linker) = env::var_os("RUSTC_LINKER") {
        let mut arg = std::ffi::OsString::from("linker=");
        arg.push(linker);
        probe.arg("-C").arg(arg);
    }
    for arg in args {
        probe.arg(format!("-Clink-arg={arg}"));
    }
    probe
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}
