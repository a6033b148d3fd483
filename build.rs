//! The release `sprung` binary's code layout. On x86-64 Linux, where rustc links with its own LLD
//! (its default there since Rust 1.90), the functions that `sprung help` and `sprung metrics` run
//! (`scripts/link-order.txt`, written by `scripts/link-order.sh`) are placed first in .text,
//! together: scattered over the binary's 1.6 MB of code, they cost one page fault per 64 KB that
//! they touch, about 22 at start-up (BENCHMARKS.md, "Tenth pass"). The layout changes no result;
//! a symbol of the list that the binary lacks is skipped.
//!
//! Anything else (another target, another linker, a debug build, an older rustc, or
//! `SPRUNG_LINK_ORDER=0`) links as before.

use std::env;
use std::path::Path;
use std::process::Command;

const LIST: &str = "scripts/link-order.txt";

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed={LIST}");
    println!("cargo:rerun-if-env-changed=SPRUNG_LINK_ORDER");
    if !applies() {
        return;
    }
    let dir = env::var("CARGO_MANIFEST_DIR").unwrap_or_default();
    let list = Path::new(&dir).join(LIST);
    if list.is_file() {
        let arg = format!("-Wl,--symbol-ordering-file={}", list.display());
        println!("cargo:rustc-link-arg-bin=sprung={arg}");
        println!("cargo:rustc-link-arg-bin=sprung=-Wl,--no-warn-symbol-ordering");
    }
}

/// Whether the binary is linked by rustc's own LLD in a release build of x86-64 Linux: the target
/// and profile are these, no linker is configured (cargo gives a configured one to build scripts as
/// `RUSTC_LINKER`) nor chosen in the flags, and rustc is 1.90 or newer.
fn applies() -> bool {
    let var = |k: &str| env::var(k).unwrap_or_default();
    if var("SPRUNG_LINK_ORDER") == "0"
        || var("TARGET") != "x86_64-unknown-linux-gnu"
        || var("PROFILE") != "release"
        || env::var_os("RUSTC_LINKER").is_some()
    {
        return false;
    }
    let flags = var("CARGO_ENCODED_RUSTFLAGS");
    let chooses_linker = flags.split('\x1f').any(|f| {
        f.contains("linker") || f.contains("link-self-contained") || f.contains("fuse-ld")
    });
    !chooses_linker && rustc_minor().is_some_and(|minor| minor >= 90)
}

/// The minor version of the rustc that builds the crate (`rustc 1.95.0 (…)`), for 1.x.
fn rustc_minor() -> Option<u32> {
    let rustc = env::var_os("RUSTC")?;
    let out = Command::new(rustc).arg("--version").output().ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    let version = text.split_whitespace().nth(1)?;
    let mut parts = version.split('.');
    (parts.next()? == "1").then_some(())?;
    parts.next()?.parse().ok()
}
