//! Friction a user meets (issue 12): angles with units, the constants line in text reports,
//! readable run-folder names, and `elevator` writing to ./runs/ like the other commands.

use std::path::Path;
use std::process::{Command, Output};

/// Runs tetherdyn in `dir` (so that a default ./runs/ folder lands there).
fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tetherdyn"))
        .current_dir(dir)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_MIN")
        .args(args)
        .output()
        .expect("run tetherdyn")
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "status {:?}\nstderr {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(&ok(o)).expect("one JSON value on stdout")
}

/// Exit code 2, one line on stderr that contains `needle`.
fn refused(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "'{err}' should name {needle}");
}

#[test]
fn angles_accept_deg_and_the_degree_sign() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let out = |n: &str| d.join(n).to_str().unwrap().to_string();
    let (a, b, c) = (out("a"), out("b"), out("c"));
    let bare = json(&run_in(
        d,
        &["deploy", "--theta", "5", "--phi", "-30", "--json", "--out", &a],
    ));
    let deg = json(&run_in(
        d,
        &[
            "deploy", "--theta", "5deg", "--phi", "-30deg", "--json", "--out", &b,
        ],
    ));
    let sign = json(&run_in(
        d,
        &[
            "deploy", "--theta", "5°", "--phi", "-30 deg", "--json", "--out", &c,
        ],
    ));
    for k in ["final_length_fraction", "stop_time_nd", "theta0_deg", "phi0_deg"] {
        if bare.get(k).is_some() {
            assert_eq!(bare[k], deg[k], "{k}");
            assert_eq!(bare[k], sign[k], "{k}");
        }
    }
    assert_eq!(bare["final_length_fraction"], deg["final_length_fraction"]);

    let (m1, m2) = (out("m1"), out("m2"));
    let grid_bare = json(&run_in(
        d,
        &[
            "map",
            "--ip-step",
            "45",
            "--theta-range",
            "-90,90",
            "--json",
            "--out",
            &m1,
        ],
    ));
    let grid_deg = json(&run_in(
        d,
        &[
            "map",
            "--ip-step",
            "45deg",
            "--theta-range",
            "-90deg,90deg",
            "--phi-range",
            "-90°,90°",
            "--json",
            "--out",
            &m2,
        ],
    ));
    for k in ["ad", "pfd", "ips"] {
        if grid_bare.get(k).is_some() {
            assert_eq!(grid_bare[k], grid_deg[k], "{k}");
        }
    }

    let l = out("l");
    ok(&run_in(
        d,
        &[
            "long",
            "--duration",
            "1h",
            "--theta",
            "10deg",
            "--json",
            "--out",
            &l,
        ],
    ));
}

#[test]
fn a_bad_angle_unit_is_one_line_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    refused(&run_in(d, &["deploy", "--theta", "5rad"]), "--theta");
    refused(&run_in(d, &["deploy", "--phi", "5m"]), "--phi");
    refused(&run_in(d, &["map", "--ip-step", "5km"]), "--ip-step");
    refused(
        &run_in(d, &["map", "--theta-range", "-90deg,90rad"]),
        "theta-range:",
    );
    refused(&run_in(d, &["map", "--phi-range", "-90,90kg"]), "phi-range:");
    refused(&run_in(d, &["long", "--theta", "5N"]), "theta:");
    assert!(!d.join("runs").exists(), "no run folder after bad input");
}

#[test]
fn text_reports_name_the_constants() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let out = |n: &str| d.join(n).to_str().unwrap().to_string();
    let earth = "constants    earth (GM = 3.986004418e14 m^3/s^2, R = 6378.137 km)";
    let s = ok(&run_in(d, &["deploy", "--out", &out("d1")]));
    assert!(s.contains(earth), "{s}");
    let s = ok(&run_in(
        d,
        &["deploy", "--constants", "mantri2007", "--out", &out("d2")],
    ));
    assert!(s.contains("constants    mantri2007 (GM = "), "{s}");
    let s = ok(&run_in(
        d,
        &[
            "deploy",
            "--nd-tension",
            "1.64",
            "--nd-speed",
            "1.47",
            "--out",
            &out("d3"),
        ],
    ));
    assert!(s.contains("constants    none (nondimensional mission)"), "{s}");
    let s = ok(&run_in(d, &["map", "--ip-step", "45", "--out", &out("m")]));
    assert!(s.contains("constants earth (GM = 3.986004418e14"), "{s}");
    let s = ok(&run_in(
        d,
        &[
            "study",
            "--ip-step",
            "90",
            "--vary-mass",
            "17.5kg",
            "--out",
            &out("s"),
        ],
    ));
    assert!(s.contains("constants earth (GM = "), "{s}");
    let s = ok(&run_in(d, &["design", "--out", &out("g")]));
    assert!(s.contains("constants earth (GM = "), "{s}");
}

/// The folders under `d/runs`, sorted.
fn runs(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// `<command>-YYYY-MM-DDTHH-MM-SS`, optionally `-N`.
fn is_stamped(name: &str, command: &str) -> bool {
    let Some(rest) = name.strip_prefix(&format!("{command}-")) else {
        return false;
    };
    let (stamp, tail) = rest.split_at(rest.len().min(19));
    let shape = stamp.len() == 19
        && stamp.char_indices().all(|(i, c)| match i {
            4 | 7 | 13 | 16 => c == '-',
            10 => c == 'T',
            _ => c.is_ascii_digit(),
        });
    shape
        && (tail.is_empty()
            || tail
                .strip_prefix('-')
                .is_some_and(|n| n.parse::<u32>().is_ok_and(|n| n >= 2)))
}

#[test]
fn default_run_folders_are_named_by_command_and_local_time() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    ok(&run_in(d, &["deploy"]));
    let r = runs(d);
    assert_eq!(r.len(), 1, "{r:?}");
    assert!(is_stamped(&r[0], "deploy"), "{r:?}");
    // Three runs started at once (mostly within one second) get three folders: -2, -3 on a clash.
    let kids: Vec<_> = (0..3)
        .map(|_| {
            Command::new(env!("CARGO_BIN_EXE_tetherdyn"))
                .current_dir(d)
                .args(["map", "--ip-step", "90"])
                .stdout(std::process::Stdio::null())
                .spawn()
                .unwrap()
        })
        .collect();
    for mut k in kids {
        assert!(k.wait().unwrap().success());
    }
    let maps: Vec<String> = runs(d).into_iter().filter(|n| n.starts_with("map-")).collect();
    assert_eq!(maps.len(), 3, "{maps:?}");
    assert!(maps.iter().all(|n| is_stamped(n, "map")), "{maps:?}");
    assert!(!is_stamped("deploy-2026-12-14T21-30-05-1", "deploy"));
    assert!(is_stamped("map-2026-12-14T21-30-05-2", "map"));
}

#[test]
fn elevator_writes_to_runs_like_the_other_commands() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let s = ok(&run_in(d, &["elevator"]));
    let r = runs(d);
    assert_eq!(r.len(), 1, "{r:?}");
    assert!(is_stamped(&r[0], "elevator"), "{r:?}");
    let dir = d.join("runs").join(&r[0]);
    assert!(dir.join("taper_profile.csv").exists());
    assert!(dir.join("taper_profile.png").exists());
    assert!(!dir.join("taper_profile.svg").exists());
    assert!(s.contains("taper_profile.csv"), "{s}");
    // --svg: the PNG and the SVG.
    let o = d.join("svg");
    let v = json(&run_in(
        d,
        &["elevator", "--svg", "--json", "--out", o.to_str().unwrap()],
    ));
    assert_eq!(v["files"].as_array().unwrap().len(), 3, "{v}");
    assert!(o.join("taper_profile.png").exists() && o.join("taper_profile.svg").exists());
    // --help shows what each quantity is.
    let h = ok(&run_in(d, &["elevator", "--help"]));
    for p in [
        "--strength <STRESS>",
        "--density <DENSITY>",
        "--payload <MASS>",
        "--anchor-tension <FORCE>",
        "--top-radius <LENGTH>",
        "--rotation-period <DURATION>",
    ] {
        assert!(h.contains(p), "{p} in {h}");
    }
}
