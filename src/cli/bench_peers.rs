//! GAP and libsemigroups on regmap's presentations, for `regmap bench enumerate`: one script per
//! peer holding the whole list, one subprocess, enumeration time measured inside the peer.
//!
//! Every peer gets the same presentation of each entry: the free group (or monoid) on a, b, c with
//! relators a², b², c² and every relator of the entry. Its counts are checked against regmap's
//! group orders, so a timing is only reported for a peer that agrees on every presentation.

use regmap::catalog::MapEntry;
use regmap::group::{EnumerationLimits, Word, enumerate};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// A peer's run over the whole list.
pub struct PeerRun {
    /// Total enumeration time, as the peer measured it (wall clock, seconds).
    pub seconds: f64,
    /// CPU time of the same loop (user + system), steadier than wall clock on a shared machine.
    pub cpu_seconds: f64,
    /// The peer's slowest presentations: name and seconds, slowest first.
    pub slowest: Vec<(String, f64)>,
}

/// A coset enumerator to compare with.
#[derive(Clone, Copy)]
enum Peer {
    /// GAP's `Size(F/rels)`.
    Gap,
    /// libsemigroups' ToddCoxeter, with this strategy (its Python name).
    Libsemigroups(&'static str),
}

impl Peer {
    fn parse(name: &str) -> Result<Peer, String> {
        match name {
            "gap" => Ok(Peer::Gap),
            "libsemigroups-hlt" => Ok(Peer::Libsemigroups("hlt")),
            "libsemigroups-felsch" => Ok(Peer::Libsemigroups("felsch")),
            other => Err(format!(
                "unknown peer {other:?}; the peers are gap, libsemigroups-hlt, libsemigroups-felsch"
            )),
        }
    }
}

/// Runs one peer over every entry and returns its own timing, or why it could not be run or
/// where it disagreed with regmap.
pub fn time_peer(name: &str, entries: &[&MapEntry], slowest: usize) -> Result<PeerRun, String> {
    let peer = Peer::parse(name)?;
    let program = match peer {
        Peer::Gap => find_on_path("gap").ok_or("gap not found on PATH: apt-get install gap")?,
        Peer::Libsemigroups(_) => find_on_path("python3").ok_or(
            "python3 not found on PATH: apt-get install python3, then pip install libsemigroups-pybind11",
        )?,
    };
    let expected = expected_orders(entries)?;
    let scratch = ScratchDir::new(name)?;
    let (script, args): (PathBuf, &[&str]) = match peer {
        Peer::Gap => (scratch.0.join("enumerate.g"), &["-q", "-o", "8g"]),
        Peer::Libsemigroups(_) => (scratch.0.join("enumerate.py"), &[]),
    };
    let text = match peer {
        Peer::Gap => gap_script(entries),
        Peer::Libsemigroups(strategy) => libsemigroups_script(entries, strategy),
    };
    std::fs::write(&script, text).map_err(|e| format!("cannot write {}: {e}", script.display()))?;
    eprintln!("  running {name} on {} presentations…", entries.len());
    let output = Command::new(&program)
        .args(args)
        .arg(&script)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot start {}: {e}", program.display()))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    if output.status.code() == Some(MISSING_MODULE_STATUS) {
        return Err(format!(
            "python3 cannot import libsemigroups_pybind11 ({}): pip install libsemigroups-pybind11",
            last_lines(&stdout, 1)
        ));
    }
    let report = parse_report(&stdout, entries.len());
    let report = match (output.status.success(), report) {
        (true, Some(r)) => r,
        _ => {
            return Err(format!(
                "{name} did not finish the list ({}): {}",
                output.status,
                last_lines(
                    &format!("{stdout}\n{}", String::from_utf8_lossy(&output.stderr)),
                    3
                )
            ));
        }
    };
    check_counts(name, entries, &expected, &report.counts)?;
    let mut times: Vec<(String, f64)> = entries
        .iter()
        .zip(&report.nanoseconds)
        .map(|(e, &ns)| (e.name.clone(), ns as f64 * 1e-9))
        .collect();
    times.sort_by(|a, b| b.1.total_cmp(&a.1));
    times.truncate(slowest);
    Ok(PeerRun {
        seconds: report.total_nanoseconds as f64 * 1e-9,
        cpu_seconds: report.cpu_nanoseconds as f64 * 1e-9,
        slowest: times,
    })
}

/// The group order each peer must find: twice the listed rotation order for a reflexible entry;
/// for a chiral one the full group collapses, so its order is what regmap's enumeration finds.
fn expected_orders(entries: &[&MapEntry]) -> Result<Vec<u64>, String> {
    entries
        .iter()
        .map(|e| {
            if e.listed_reflexible {
                Ok(2 * e.rotation_order)
            } else {
                enumerate(3, &e.relators, EnumerationLimits::default())
                    .map(|t| t.len() as u64)
                    .map_err(|err| format!("{}: {err}", e.name))
            }
        })
        .collect()
}

fn check_counts(
    peer: &str,
    entries: &[&MapEntry],
    expected: &[u64],
    counts: &[u64],
) -> Result<(), String> {
    let wrong: Vec<String> = entries
        .iter()
        .zip(expected.iter().zip(counts))
        .filter(|(_, (e, c))| e != c)
        .map(|(entry, (e, c))| format!("{} ({peer} {c}, regmap {e})", entry.name))
        .collect();
    if wrong.is_empty() {
        return Ok(());
    }
    let shown: Vec<&str> = wrong.iter().take(5).map(String::as_str).collect();
    Err(format!(
        "{peer} disagrees with regmap on {} presentations: {}{}",
        wrong.len(),
        shown.join(", "),
        if wrong.len() > shown.len() {
            ", …"
        } else {
            ""
        }
    ))
}

/// Exit status of the Python script when libsemigroups_pybind11 cannot be imported.
const MISSING_MODULE_STATUS: i32 = 3;

/// What a peer's script prints after its timed loop (one line each, other output ignored):
/// `regmap-order <index> <count> <nanoseconds>` per presentation, then
/// `regmap-total <wall nanoseconds> <cpu nanoseconds>`.
struct Report {
    counts: Vec<u64>,
    nanoseconds: Vec<u64>,
    total_nanoseconds: u64,
    cpu_nanoseconds: u64,
}

fn parse_report(stdout: &str, presentations: usize) -> Option<Report> {
    let mut counts = vec![None; presentations];
    let mut nanoseconds = vec![0; presentations];
    let mut total = None;
    for line in stdout.lines() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        match fields.as_slice() {
            ["regmap-order", index, count, ns] => {
                let i: usize = index.parse().ok()?;
                *counts.get_mut(i)? = Some(count.parse().ok()?);
                nanoseconds[i] = ns.parse().ok()?;
            }
            ["regmap-total", wall, cpu] => total = Some((wall.parse().ok()?, cpu.parse().ok()?)),
            _ => {}
        }
    }
    let (total_nanoseconds, cpu_nanoseconds) = total?;
    Some(Report {
        counts: counts.into_iter().collect::<Option<Vec<u64>>>()?,
        nanoseconds,
        total_nanoseconds,
        cpu_nanoseconds,
    })
}

/// A word as a GAP product: `a*b*c*b`.
fn gap_word(w: &Word) -> String {
    let letters: Vec<String> = w.0.iter().map(|&g| Word(vec![g]).to_string()).collect();
    letters.join("*")
}

/// One GAP script for the whole list; the relator lists are built before the clock starts.
fn gap_script(entries: &[&MapEntry]) -> String {
    let mut s = String::from(
        "# regmap bench enumerate: Size(F/rels) for each presentation of Conder's list.\n\
         F := FreeGroup(\"a\", \"b\", \"c\");;\n\
         a := F.1;; b := F.2;; c := F.3;;\n\
         presentations := [\n",
    );
    for e in entries {
        let rels: Vec<String> = e.relators.iter().map(gap_word).collect();
        let _ = writeln!(s, "[a^2, b^2, c^2, {}],", rels.join(", "));
    }
    s.push_str(
        "];;\n\
         sizes := [];; times := [];;\n\
         cpu := Runtimes();;\n\
         start := NanosecondsSinceEpoch();;\n\
         for i in [1 .. Length(presentations)] do\n\
         \x20 t := NanosecondsSinceEpoch();\n\
         \x20 sizes[i] := Size(F / presentations[i]);\n\
         \x20 times[i] := NanosecondsSinceEpoch() - t;\n\
         od;\n\
         total := NanosecondsSinceEpoch() - start;;\n\
         now := Runtimes();;\n\
         cpu := now.user_time + now.system_time - cpu.user_time - cpu.system_time;;\n\
         for i in [1 .. Length(presentations)] do\n\
         \x20 Print(\"regmap-order \", i - 1, \" \", sizes[i], \" \", times[i], \"\\n\");\n\
         od;\n\
         Print(\"regmap-total \", total, \" \", cpu * 1000000, \"\\n\");\n\
         QUIT;\n",
    );
    s
}

/// One Python script for the whole list: a monoid presentation per entry (an involution's inverse
/// is itself, so a² = b² = c² = 1 and r = 1 present the group), built before the clock starts.
fn libsemigroups_script(entries: &[&MapEntry], strategy: &str) -> String {
    let mut s = format!(
        "# regmap bench enumerate: libsemigroups ToddCoxeter ({strategy}) on each presentation.\n\
         import sys, time\n\
         try:\n\
         \x20   from libsemigroups_pybind11 import (Presentation, ReportGuard, ToddCoxeter,\n\
         \x20       congruence_kind, presentation)\n\
         except Exception as e:\n\
         \x20   print(\"regmap-missing\", e)\n\
         \x20   sys.exit({MISSING_MODULE_STATUS})\n\
         RELATORS = [\n"
    );
    for e in entries {
        let rels: Vec<String> = e.relators.iter().map(|r| format!("\"{r}\"")).collect();
        let _ = writeln!(s, "[\"aa\", \"bb\", \"cc\", {}],", rels.join(", "));
    }
    let _ = write!(
        s,
        "]\n\
         def monoid_presentation(relators):\n\
         \x20   p = Presentation(\"abc\")\n\
         \x20   p.contains_empty_word(True)\n\
         \x20   for r in relators:\n\
         \x20       presentation.add_rule(p, r, \"\")\n\
         \x20   return p\n\
         guard = ReportGuard(False)\n\
         presentations = [monoid_presentation(r) for r in RELATORS]\n\
         strategy = ToddCoxeter.options.strategy.{strategy}\n\
         counts, times = [], []\n\
         cpu = time.process_time_ns()\n\
         start = time.perf_counter_ns()\n\
         for p in presentations:\n\
         \x20   t = time.perf_counter_ns()\n\
         \x20   tc = ToddCoxeter(congruence_kind.twosided, p)\n\
         \x20   tc.strategy(strategy)\n\
         \x20   counts.append(tc.number_of_classes())\n\
         \x20   times.append(time.perf_counter_ns() - t)\n\
         total = time.perf_counter_ns() - start\n\
         cpu = time.process_time_ns() - cpu\n\
         for i, (n, ns) in enumerate(zip(counts, times)):\n\
         \x20   print(\"regmap-order\", i, n, ns)\n\
         print(\"regmap-total\", total, cpu)\n"
    );
    s
}

/// The first executable file called `program` in a directory of PATH.
fn find_on_path(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(program))
        .find(|p| is_executable(p))
}

fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    path.metadata()
        .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

/// The last non-empty lines of a peer's output, for an error message.
fn last_lines(text: &str, count: usize) -> String {
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let tail = &lines[lines.len().saturating_sub(count)..];
    if tail.is_empty() {
        "no output".to_string()
    } else {
        tail.join(" | ")
    }
}

/// A fresh directory under the system's temporary directory, removed when dropped (also when the
/// peer fails), so no script outlives the run.
struct ScratchDir(PathBuf);

impl ScratchDir {
    fn new(peer: &str) -> Result<ScratchDir, String> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let base = std::env::temp_dir();
        for attempt in 0..100 {
            let dir = base.join(format!(
                "regmap-bench-{peer}-{}-{nanos}-{attempt}",
                std::process::id()
            ));
            match std::fs::create_dir(&dir) {
                Ok(()) => return Ok(ScratchDir(dir)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(format!("cannot create {}: {e}", dir.display())),
            }
        }
        Err(format!(
            "cannot create a scratch directory under {}",
            base.display()
        ))
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use regmap::catalog::Catalogue;

    #[test]
    fn scripts_hold_every_relator_and_the_involutions() {
        let cat = Catalogue::shipped();
        let r71 = cat.find("R7.1").unwrap().entry;
        let gap = gap_script(&[r71]);
        assert!(gap.contains("[a^2, b^2, c^2, a*b*a*b*a*b, "));
        assert!(gap.trim_end().ends_with("QUIT;"));
        let py = libsemigroups_script(&[r71], "felsch");
        assert!(py.contains("[\"aa\", \"bb\", \"cc\", \"ababab\", "));
        assert!(py.contains("ToddCoxeter.options.strategy.felsch"));
    }

    #[test]
    fn reports_parse_and_reject_missing_presentations() {
        let out = "#I noise\nregmap-order 1 48 20\nregmap-order 0 1008 10\nregmap-total 35 30\n";
        let r = parse_report(out, 2).unwrap();
        assert_eq!(r.counts, [1008, 48]);
        assert_eq!(r.nanoseconds, [10, 20]);
        assert_eq!((r.total_nanoseconds, r.cpu_nanoseconds), (35, 30));
        assert!(parse_report("regmap-order 0 1008 10\nregmap-total 35 30\n", 2).is_none());
        assert!(parse_report("regmap-order 0 1008 10\n", 1).is_none());
    }

    #[test]
    fn unknown_peers_are_an_error_not_a_panic() {
        let err = time_peer("magma", &[], 0).err().unwrap();
        assert!(err.contains("unknown peer"));
    }
}
