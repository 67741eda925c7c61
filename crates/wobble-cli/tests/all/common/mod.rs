//! Shared by the CLI tests: run the `wobble` binary and collect what it said.

use std::process::Command;

pub mod faults;

/// Run `wobble ARGS`: (exit status, stdout, stderr).
pub fn wobble(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .output()
        .expect("run wobble");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
