//! `regmap search` end to end: shards joined by `--merge` give the single run's results.

use crate::common::regmap;

fn results(path: &std::path::Path) -> Vec<serde_json::Value> {
    let mut v: Vec<serde_json::Value> =
        serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    for r in &mut v {
        let seconds = r.as_object_mut().unwrap().remove("seconds");
        // A realized map records its alignment: the target's cone points, how the points were
        // found, and seconds within the map's own.
        assert_eq!(r["realized"] == true, r["alignment"].is_object(), "{r}");
        if let Some(a) = r["alignment"].as_object_mut() {
            assert!(a["cone_points"].as_u64().unwrap() >= 3, "{a:?}");
            assert!(["search", "transport"].contains(&a["found_by"].as_str().unwrap()));
            let align = a.remove("seconds").unwrap().as_f64().unwrap();
            assert!(align <= seconds.unwrap().as_f64().unwrap(), "{a:?}");
        }
    }
    v
}

/// A small genus-2 search writing its results to `file`.
fn search(extra: &[&str], file: &std::path::Path) -> std::process::Output {
    let mut args = vec!["search", "--genus-max", "2", "--max-nodes", "50000"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--results", file.to_str().unwrap()]);
    regmap(&args)
}

#[test]
fn merged_shards_equal_a_single_run_and_every_realised_model_is_named() {
    let dir = std::env::temp_dir().join(format!("regmap-search-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let whole = dir.join("whole.json");
    let run = |extra: &[&str], file: &std::path::Path| {
        let out = search(extra, file);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    run(&[], &whole);
    let mut parts = Vec::new();
    for k in 1..=3 {
        let part = dir.join(format!("part{k}.json"));
        run(&["--shard", &format!("{k}/3")], &part);
        parts.push(part);
    }
    let merged = dir.join("merged.json");
    let mut args = vec!["search", "--results", merged.to_str().unwrap(), "--merge"];
    args.extend(parts.iter().map(|p| p.to_str().unwrap()));
    assert!(regmap(&args).status.success());
    let single = results(&whole);
    assert_eq!(results(&merged), single);
    // Genus 2 has 6 reflexible maps; with duals (unless self-dual) 10 rows.
    assert_eq!(single.len(), 10);
    for r in &single {
        assert_eq!(
            r["realized"].as_bool().unwrap(),
            r["target"].is_string(),
            "{r}"
        );
    }
    assert!(single.iter().any(|r| r["realized"] == true));
    // Maps picked by name give the rows the whole run gave them, in catalogue order.
    let picked = dir.join("picked.json");
    let names = [&single[3], &single[0]].map(|r| r["name"].as_str().unwrap().to_string());
    run(&["--map", &names[0], "--map", &names[1]], &picked);
    assert_eq!(results(&picked), vec![single[0].clone(), single[3].clone()]);
    // And picked from the joined shards, without searching again.
    let joined = dir.join("joined-picked.json");
    let mut args = vec!["search", "--results", joined.to_str().unwrap()];
    args.extend(["--map", &names[0], "--map", &names[1], "--merge"]);
    args.extend(parts.iter().map(|p| p.to_str().unwrap()));
    assert!(regmap(&args).status.success());
    assert_eq!(results(&joined), results(&picked));
    let bad = regmap(&["search", "--shard", "4/3"]);
    assert_eq!(bad.status.code(), Some(2));
    let unknown = regmap(&["search", "--map", "R2.99"]);
    assert_ne!(unknown.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("R2.99"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A work allowance stops each map at the same place however the machine is loaded: one worker
/// or two (and another search running beside them) give the same results, where the allowance
/// is small enough that maps run out of it.
#[test]
fn a_work_allowance_gives_the_same_results_on_any_machine() {
    let dir = std::env::temp_dir().join(format!("regmap-work-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files: Vec<std::path::PathBuf> = (0..2).map(|k| dir.join(format!("run{k}.json"))).collect();
    let outputs: Vec<std::process::Output> = std::thread::scope(|s| {
        let runs: Vec<_> = files
            .iter()
            .zip(["1", "2"])
            .map(|(file, jobs)| {
                s.spawn(move || {
                    // Small enough that some maps of genus 2–3 run out of it (2 at 5000 units
                    // since alignments are transported; at 300 000 none did any more), and large
                    // enough that most realize.
                    let mut args = vec!["search", "--genus-max", "3", "--work", "5000"];
                    args.extend_from_slice(&["--jobs", jobs, "--results", file.to_str().unwrap()]);
                    regmap(&args)
                })
            })
            .collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    });
    for out in &outputs {
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let (one, two) = (results(&files[0]), results(&files[1]));
    assert_eq!(one, two);
    let ran_out = one
        .iter()
        .filter(|r| {
            r["reason"]
                .as_str()
                .is_some_and(|w| w.contains("budget ran out"))
        })
        .count();
    assert!(ran_out > 0, "the allowance never binds: {one:?}");
    assert!(one.iter().any(|r| r["realized"] == true));
    let both = regmap(&["search", "--work", "1", "--budget", "1"]);
    assert_eq!(both.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_interrupted_run_resumes_from_its_progress_log_and_is_not_clobbered() {
    let dir = std::env::temp_dir().join(format!("regmap-resume-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let whole = dir.join("whole.json");
    assert!(search(&[], &whole).status.success());
    assert!(!dir.join("whole.progress.jsonl").exists(), "log removed");
    let single = results(&whole);
    // A run killed after four maps, its last line torn mid-write.
    let raw: Vec<serde_json::Value> =
        serde_json::from_slice(&std::fs::read(&whole).unwrap()).unwrap();
    let mut log: String = raw[..4].iter().map(|r| format!("{r}\n")).collect();
    log.push_str(&raw[4].to_string()[..20]);
    let resumed = dir.join("resumed.json");
    let progress = dir.join("resumed.progress.jsonl");
    std::fs::write(&progress, &log).unwrap();
    let refused = search(&[], &resumed);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("resumed.progress.jsonl") && stderr.contains("--resume"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(&progress).unwrap(),
        log,
        "log untouched"
    );
    assert!(!resumed.exists());
    let out = search(&["--resume"], &resumed);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(results(&resumed), single);
    // The four logged maps were taken from the log, not searched again.
    let again: Vec<serde_json::Value> =
        serde_json::from_slice(&std::fs::read(&resumed).unwrap()).unwrap();
    for (a, b) in again[..4].iter().zip(&raw[..4]) {
        assert_eq!(a["seconds"], b["seconds"]);
    }
    assert!(!progress.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The print census: a sharded genus-2 run with `--build` prints exactly its realized maps, each
/// outcome consistent (passed exactly when no check failed, the style and size of a written
/// report), and the summary counts them by genus band.
#[test]
fn the_census_prints_every_realized_model_of_its_shard_and_counts_the_passes() {
    let dir = std::env::temp_dir().join(format!("regmap-census-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let file = dir.join("census.json");
    let out_dir = dir.to_str().unwrap();
    let out = search(
        &[
            "--shard",
            "2/4",
            "--build",
            "--profile",
            "preview",
            "--out",
            out_dir,
        ],
        &file,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let all = results(&file);
    let realized: Vec<&serde_json::Value> = all.iter().filter(|r| r["realized"] == true).collect();
    assert!(!realized.is_empty(), "the shard realizes some genus-2 map");
    for r in &all {
        // Every unrealized map says why in one of four words; a realized one has no failure.
        let failure = r["failure"].as_str();
        assert_eq!(failure.is_none(), r["realized"] == true, "{r}");
        if let Some(f) = failure {
            let kinds = [
                "no-target",
                "actions-differ",
                "search-gave-up",
                "not-verified",
            ];
            assert!(kinds.contains(&f), "{r}");
        }
        let print = &r["print"];
        if r["realized"] == false {
            assert!(print.is_null(), "{r}");
            continue;
        }
        let failed = print["failed"].as_array().unwrap();
        assert_eq!(print["passed"] == true, failed.is_empty(), "{r}");
        assert_eq!(print["size_mm"], 50.0, "the preview profile's size: {r}");
        assert!(print["style"].is_string() && print["peak_mib"].as_f64().unwrap() > 0.0);
        let name = r["name"].as_str().unwrap();
        assert!(dir.join("census").join(name).join("report.json").is_file());
    }
    let passed = realized
        .iter()
        .filter(|r| r["print"]["passed"] == true)
        .count();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(&format!(
            "prints: {passed} of {} realized models pass every check",
            realized.len()
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("2–10  {passed:>6}/{:<7}", realized.len())),
        "{text}"
    );

    // The census of a finished run, in two parts without searching again, merges into the same
    // census: each part holds its maps alone, each print with the same outcome.
    let mut parts = Vec::new();
    for k in ["1/2", "2/2"] {
        let part = dir.join(format!("part-{}.json", &k[..1]));
        let again = dir.join(format!("again-{}", &k[..1]));
        let out = regmap(&[
            "search",
            "--merge",
            file.to_str().unwrap(),
            "--build",
            "--shard",
            k,
            "--profile",
            "preview",
            "--out",
            again.to_str().unwrap(),
            "--results",
            part.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        parts.push(part);
    }
    let sizes: Vec<usize> = parts.iter().map(|p| results(p).len()).collect();
    assert_eq!(
        sizes,
        [all.len().div_ceil(2), all.len() / 2],
        "each part its own maps"
    );
    let joined = dir.join("joined.json");
    let mut args = vec!["search", "--results", joined.to_str().unwrap(), "--merge"];
    args.extend(parts.iter().map(|p| p.to_str().unwrap()));
    assert!(regmap(&args).status.success());
    let outcome = |r: &serde_json::Value| {
        let p = &r["print"];
        (
            r["name"].clone(),
            p["passed"].clone(),
            p["style"].clone(),
            p["failed"].clone(),
        )
    };
    let once: Vec<_> = all.iter().map(outcome).collect();
    let twice: Vec<_> = results(&joined).iter().map(outcome).collect();
    assert_eq!(once, twice);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A census whose limit per print no build can meet: every realized map's build is killed and
/// recorded as timed out (no report read, not passed), the summary names them, and the census
/// still writes every result.
#[test]
fn a_print_over_the_census_limit_is_killed_and_recorded_as_timed_out() {
    let dir = std::env::temp_dir().join(format!("regmap-census-limit-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (file, census) = (dir.join("run.json"), dir.join("census.json"));
    let out_dir = dir.to_str().unwrap();
    assert!(
        search(&["--shard", "2/4", "--out", out_dir], &file)
            .status
            .success()
    );
    let out = regmap(&[
        "search",
        "--merge",
        file.to_str().unwrap(),
        "--build",
        "--print-seconds",
        "0",
        "--profile",
        "preview",
        "--out",
        dir.to_str().unwrap(),
        "--results",
        census.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let all = results(&census);
    let realized: Vec<&serde_json::Value> = all.iter().filter(|r| r["realized"] == true).collect();
    assert!(!realized.is_empty(), "the shard realizes some genus-2 map");
    for r in &realized {
        let print = &r["print"];
        assert_eq!(print["passed"], false, "{r}");
        assert_eq!(print["failed"], serde_json::json!(["timed-out"]), "{r}");
        assert!(
            print["style"].is_null() && print["peak_mib"].is_null(),
            "{r}"
        );
    }
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(&format!("timed-out {}", realized.len())),
        "{text}"
    );
    let names: Vec<&str> = realized
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert!(
        text.contains(&format!(
            "killed at the limit per print: {}",
            names.join(", ")
        )),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Chiral maps are in the run unless `--chiral=false` leaves them out: each result says whether
/// its map is chiral, the summary counts reflexible and chiral maps apart by genus band, and
/// naming a chiral map while leaving them out is refused.
#[test]
fn chiral_maps_are_searched_by_default_and_counted_apart() {
    let dir = std::env::temp_dir().join(format!("regmap-search-chiral-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // A genus-7 run of the maps named, with `extra` options, into `file`.
    let genus_7 = |maps: &[&str], extra: &[&str], file: &std::path::Path| {
        let mut args = vec![
            "search",
            "--genus-min",
            "7",
            "--genus-max",
            "7",
            "--work",
            "300000",
        ];
        for name in maps {
            args.extend_from_slice(&["--map", name]);
        }
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--results", file.to_str().unwrap()]);
        let out = regmap(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    };
    let file = dir.join("results.json");
    let out = genus_7(&["C7.1", "C7.2", "R7.1", "R7.2"], &[], &file);
    let all = results(&file);
    assert_eq!(all.len(), 4, "{all:?}");
    let catalogue = regmap::catalog::Catalogue::shipped();
    for r in &all {
        let map = catalogue.find(r["name"].as_str().unwrap()).unwrap();
        assert_eq!(r["chiral"], map.is_chiral(), "{r}");
    }
    let count = |chiral: bool| {
        let band: Vec<_> = all.iter().filter(|r| r["chiral"] == chiral).collect();
        let realized = band.iter().filter(|r| r["realized"] == true).count();
        format!("{realized}/{}", band.len())
    };
    let summary = String::from_utf8_lossy(&out.stdout);
    let row = summary
        .lines()
        .find(|l| l.trim_start().starts_with("2–10"))
        .unwrap_or_else(|| panic!("a row for genus 2–10 in {summary}"));
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells, ["2–10", &count(false), &count(true)], "{summary}");

    let without = dir.join("reflexible.json");
    genus_7(&["R7.1"], &["--chiral=false"], &without);
    assert!(results(&without).iter().all(|r| r["chiral"] == false));
    let refused = regmap(&["search", "--map", "C7.1", "--chiral=false"]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("C7.1"));
    let _ = std::fs::remove_dir_all(&dir);
}
