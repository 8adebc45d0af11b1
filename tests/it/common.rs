//! What the end-to-end tests share: the `regmap` binary run as a user runs it.
// Each test module uses only some of it.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the binary with these arguments.
pub fn regmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_regmap"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs the binary in a working folder (for commands that write to `output/` by default).
pub fn regmap_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_regmap"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Exit code, standard output and standard error.
pub fn outcome(args: &[&str]) -> (i32, String, String) {
    let out = regmap(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Standard output of a run that must succeed.
pub fn stdout_of(args: &[&str]) -> String {
    let out = regmap(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

/// The JSON printed by a run that must succeed.
pub fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&stdout_of(args)).expect("valid JSON")
}

/// `count` indices below `len` from a small deterministic generator (xorshift), so a seeded
/// sample is the same on every run.
pub fn sample(count: usize, len: usize, seed: u64) -> Vec<usize> {
    let mut x = seed;
    (0..count)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % len as u64) as usize
        })
        .collect()
}
