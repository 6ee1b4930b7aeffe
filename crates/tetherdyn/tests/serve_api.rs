//! `tetherdyn serve`'s JSON API (docs/serve.md): results equal to the library's to the last bit
//! (compared through the JSON round trip, which serde_json's `float_roundtrip` makes exact), the
//! downloads equal to the CLI's files byte for byte, bad input answered with HTTP 400 and the
//! CLI's one-line message, the per-request bounds and the limit on concurrent heavy requests.

mod common;
use common::*;
mod serve_harness;
use serde_json::Value;
use serve_harness::Server;
use tetherdyn_analysis::mission::MissionInput;
use tetherdyn_analysis::short::deploy::deploy;
use tetherdyn_analysis::short::grid::{run_grid, GridSpec};
use tetherdyn_analysis::short::sweep::{band_of, sweep, IpGrid, SweepOptions};

/// The value at `path` (`/`-separated keys and indices) as f64, exactly.
fn num(v: &Value, path: &str) -> f64 {
    v.pointer(path)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{path} not a number in the response"))
}

/// Asserts two floats are the same number (bit for bit; -0 and 0 differ).
fn same(what: &str, api: f64, lib: f64) {
    assert_eq!(
        api.to_bits(),
        lib.to_bits(),
        "{what}: API {api:e}, library {lib:e}"
    );
}

#[test]
fn map_equals_the_library_bit_for_bit() {
    let s = Server::start(&[]);
    let r = s.post("/api/map", r#"{"tension": "60mN", "speed": 3.5, "ip-step": 10}"#);
    assert_eq!(r.status, 200, "{}", r.text());
    let api = r.json();

    let input = MissionInput {
        tension: Some("60mN".into()),
        speed: Some("3.5".into()),
        ..MissionInput::default()
    };
    let m = input.resolve_sweepable().unwrap();
    let grid = IpGrid {
        step_deg: 10.0,
        ..IpGrid::default()
    };
    let opts = SweepOptions {
        brake: m.brake,
        ..SweepOptions::default()
    };
    let lib = sweep(&m.law, m.nd.nd_speed, &grid, &opts);
    let sum = &lib.summary;
    same("nd_tension", num(&api, "/summary/nd_tension"), m.nd.nd_tension);
    same("nd_speed", num(&api, "/summary/nd_speed"), m.nd.nd_speed);
    same("ad", num(&api, "/summary/ad"), sum.ad);
    same("pfd", num(&api, "/summary/pfd"), sum.pfd);
    same(
        "ad_solid_angle",
        num(&api, "/summary/ad_solid_angle"),
        sum.ad_solid_angle,
    );
    same(
        "pfd_solid_angle",
        num(&api, "/summary/pfd_solid_angle"),
        sum.pfd_solid_angle,
    );
    for b in 0..5 {
        same("band", num(&api, &format!("/summary/bands/{b}")), sum.bands[b]);
    }
    assert_eq!(api["summary"]["n_ips"], 19 * 19);
    let ips = api["ips"].as_array().unwrap();
    assert_eq!(ips.len(), lib.ips.len());
    for (k, (a, l)) in ips.iter().zip(&lib.ips).enumerate() {
        same("theta0", num(a, "/theta0_deg"), l.theta0_deg);
        same("phi0", num(a, "/phi0_deg"), l.phi0_deg);
        same(
            "final fraction",
            num(a, "/final_length_fraction"),
            l.end.final_fraction,
        );
        same("stop time", num(a, "/stop_time_nd"), l.end.stop_time);
        assert_eq!(a["outcome"], l.end.outcome.as_str());
        assert_eq!(api["bands"][k], band_of(&l.end));
    }
}

#[test]
fn map_downloads_are_the_cli_files() {
    let s = Server::start(&[]);
    let body = r#"{"tension": "60mN", "speed": "3.5m/s", "ip-step": 10, "constants": "mantri2007"}"#;
    let csv = s.post("/api/map?format=csv", body);
    assert_eq!(csv.status, 200);
    assert_eq!(csv.header("content-type"), Some("text/csv"));
    let json = s.post("/api/map?format=json", body);
    assert_eq!(json.status, 200);

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map");
    ok(&tetherdyn(&[
        "map",
        "--tension",
        "60mN",
        "--speed",
        "3.5m/s",
        "--ip-step",
        "10",
        "--constants",
        "mantri2007",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert_eq!(
        csv.body,
        std::fs::read(out.join("ips.csv")).unwrap(),
        "ips.csv differs"
    );
    // summary.json: the same but for the time the computation took.
    let mut a = json.json();
    let mut b: Value = serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    a.as_object_mut().unwrap().remove("runtime_s");
    b.as_object_mut().unwrap().remove("runtime_s");
    assert_eq!(a, b);
}

#[test]
fn deploy_equals_the_library_and_its_csv_the_cli_file() {
    let s = Server::start(&[]);
    let body = r#"{"law": "quadratic", "friction-k": "0.003", "theta": 20, "phi": "-30deg"}"#;
    let r = s.post("/api/deploy", body);
    assert_eq!(r.status, 200, "{}", r.text());
    let api = r.json();
    let input = MissionInput {
        law: Some("quadratic".into()),
        friction_k: Some("0.003".into()),
        ..MissionInput::default()
    };
    let m = input.resolve().unwrap();
    let d = deploy(&m, 20.0, -30.0, &SweepOptions::default()).unwrap();
    let rows = api["rows"].as_array().unwrap();
    assert_eq!(rows.len(), d.rows.len());
    for (k, (a, l)) in rows.iter().zip(&d.rows).enumerate() {
        same("t_nd", num(a, "/t_nd"), l.t_nd);
        same("length_frac", num(a, "/length_frac"), l.length_frac);
        same("length_rate_nd", num(a, "/length_rate_nd"), l.length_rate_nd);
        same("theta_deg", num(a, "/theta_deg"), l.theta_deg);
        same("phi_deg", num(a, "/phi_deg"), l.phi_deg);
        same("tension_nd", num(a, "/tension_nd"), l.tension_nd);
        let p = l.orbital_position_nd();
        for (i, x) in p.iter().enumerate() {
            same("path", num(&api, &format!("/path_nd/{k}/{i}")), *x);
        }
    }
    assert_eq!(api["summary"]["outcome"], d.summary.outcome);
    same(
        "final fraction",
        num(&api, "/summary/final_length_fraction"),
        d.summary.final_length_fraction,
    );

    let csv = s.post("/api/deploy?format=csv", body);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("deploy");
    ok(&tetherdyn(&[
        "deploy",
        "--law",
        "quadratic",
        "--friction-k",
        "0.003",
        "--theta",
        "20",
        "--phi",
        "-30deg",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert_eq!(
        csv.body,
        std::fs::read(out.join("trajectory.csv")).unwrap(),
        "trajectory.csv differs"
    );
}

#[test]
fn grid_equals_the_library_and_its_csv_the_cli_file() {
    let s = Server::start(&[]);
    let body = r#"{"points": 4, "log": true, "ip-step": 15, "nd-speed-range": [0.5, 8]}"#;
    let r = s.post("/api/grid?job=t1", body);
    assert_eq!(r.status, 200, "{}", r.text());
    let api = r.json();
    let mut spec = GridSpec::default();
    spec.nd_tension.points = 4;
    spec.nd_speed.points = 4;
    spec.nd_tension.log = true;
    spec.nd_speed.log = true;
    spec.nd_speed.min = 0.5;
    spec.nd_speed.max = 8.0;
    spec.ip_grid.step_deg = 15.0;
    let lib = run_grid(&spec, 0, &|_| {}).unwrap();
    let pts = api["points"].as_array().unwrap();
    assert_eq!(pts.len(), 16);
    for (k, (a, l)) in pts.iter().zip(&lib.summaries).enumerate() {
        assert_eq!(a["index"], k);
        same("ad", num(a, "/ad"), l.ad);
        same("pfd", num(a, "/pfd"), l.pfd);
        same("ad_solid_angle", num(a, "/ad_solid_angle"), l.ad_solid_angle);
        for b in 0..5 {
            same("band", num(a, &format!("/bands/{b}")), l.bands[b]);
        }
    }
    // The second request is answered from the cache, with the same numbers.
    let again = s.post("/api/grid", body).json();
    assert_eq!(again["points"], api["points"]);

    let csv = s.post("/api/grid?format=csv", body);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("grid");
    ok(&tetherdyn(&[
        "grid",
        "--points",
        "4",
        "--log",
        "--ip-step",
        "15",
        "--nd-speed-range",
        "0.5,8",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert_eq!(
        csv.body,
        std::fs::read(out.join("grid.csv")).unwrap(),
        "grid.csv differs"
    );
    let p = s.get("/api/progress?job=t1").json();
    assert_eq!(p["state"], "unknown", "a finished job leaves no progress entry");
}

/// One line, naming a field: `field: ...`.
fn assert_one_line(msg: &str) {
    assert!(!msg.contains('\n'), "one line: {msg:?}");
    let (field, _) = msg
        .split_once(": ")
        .unwrap_or_else(|| panic!("names a field: {msg:?}"));
    assert!(
        !field.is_empty() && !field.contains(' '),
        "names a field: {msg:?}"
    );
}

#[test]
fn bad_input_gets_400_and_the_cli_line() {
    let s = Server::start(&[]);
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "/api/map",
            r#"{"tension": "-5mN"}"#,
            &["map", "--tension", "-5mN"],
        ),
        (
            "/api/map",
            r#"{"tension": "5 furlongs"}"#,
            &["map", "--tension", "5 furlongs"],
        ),
        ("/api/map", r#"{"nd-tension": 2}"#, &["map", "--nd-tension", "2"]),
        ("/api/map", r#"{"law": "magic"}"#, &["map", "--law", "magic"]),
        (
            "/api/map",
            r#"{"law": "feedback"}"#,
            &["map", "--law", "feedback"],
        ),
        ("/api/map", r#"{"ip-step": 0}"#, &["map", "--ip-step", "0"]),
        (
            "/api/map",
            r#"{"theta-range": "10,-10"}"#,
            &["map", "--theta-range", "10,-10"],
        ),
        (
            "/api/map",
            r#"{"phi-range": [-100, 0]}"#,
            &["map", "--phi-range", "-100,0"],
        ),
        ("/api/map", r#"{"rtol": 1}"#, &["map", "--rtol", "1"]),
        (
            "/api/map",
            r#"{"formulation": "polar"}"#,
            &["map", "--formulation", "polar"],
        ),
        (
            "/api/map",
            r#"{"brake": "stick-slip", "static-friction": "1mN"}"#,
            &["map", "--brake", "stick-slip", "--static-friction", "1mN"],
        ),
        ("/api/deploy", r#"{"theta": 100}"#, &["deploy", "--theta", "100"]),
        ("/api/deploy", r#"{"mass": "0kg"}"#, &["deploy", "--mass", "0kg"]),
        (
            "/api/deploy",
            r#"{"law": "prescribed", "rate": "2m/s", "phi": 90}"#,
            &["deploy", "--law", "prescribed", "--rate", "2m/s", "--phi", "90"],
        ),
        ("/api/grid", r#"{"points": 0}"#, &["grid", "--points", "0"]),
        (
            "/api/grid",
            r#"{"nd-tension-range": "5,1"}"#,
            &["grid", "--nd-tension-range", "5,1"],
        ),
        (
            "/api/grid",
            r#"{"nd-static-friction": 3}"#,
            &["grid", "--nd-static-friction", "3"],
        ),
    ];
    for (path, body, cli) in cases {
        let r = s.post(path, body);
        let head: String = r.text().chars().take(300).collect();
        assert_eq!(r.status, 400, "{path} {body}: {head}");
        let msg = r.json()["error"].as_str().unwrap().to_string();
        assert_one_line(&msg);
        let o = tetherdyn_in_tmp(cli);
        assert_eq!(o.status.code(), Some(2), "{cli:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            err.lines().next().unwrap(),
            format!("error: {msg}"),
            "{path} {body} vs {cli:?}"
        );
        assert_eq!(r.json()["field"], msg.split_once(": ").unwrap().0);
    }
}

#[test]
fn server_only_refusals_are_400_naming_the_field() {
    let s = Server::start(&[]);
    let cases: &[(&str, &str, &str)] = &[
        ("/api/map", r#"{"foo": 1}"#, "request: unknown field 'foo'"),
        (
            "/api/map",
            r#"{"tension": true}"#,
            "tension: expected a number (SI) or a string",
        ),
        (
            "/api/map",
            r#"{"nd-speed": "fast"}"#,
            "nd-speed: expected a number",
        ),
        ("/api/map", r#"{"tension": "#, "request: invalid JSON"),
        ("/api/map", r#"[1, 2]"#, "request: expected a JSON object"),
        (
            "/api/map",
            r#"{"mission": "m.toml"}"#,
            "mission: not accepted by the server",
        ),
        (
            "/api/deploy",
            r#"{"law": "prescribed", "length-table": "t.csv"}"#,
            "length-table: not accepted",
        ),
        (
            "/api/map",
            r#"{"time-limit": 1e5}"#,
            "time-limit: must be in [1e-6, 1000]",
        ),
        (
            "/api/map",
            r#"{"ip-step": 1}"#,
            "ip-step: the grid has 32761 IPs, more than serve's limit of 5329",
        ),
        // What each command accepts is the library's rule, with the CLI's message.
        (
            "/api/map",
            r#"{"law": "prescribed", "rate": "2m/s"}"#,
            "rate: not accepted by `tetherdyn map` (a prescribed-law flag",
        ),
        (
            "/api/deploy",
            r#"{"keep-going": true}"#,
            "keep-going: not accepted by `tetherdyn deploy`",
        ),
        (
            "/api/map",
            r#"{"segments": 4}"#,
            "segments: only used by the flexible model",
        ),
        (
            "/api/grid",
            r#"{"points": 200}"#,
            "points: the grid has 40000 points x 1369 IPs",
        ),
        (
            "/api/grid",
            r#"{"points": 3.5}"#,
            "points: expected a whole number",
        ),
        (
            "/api/grid",
            r#"{"tension": "75mN"}"#,
            "request: unknown field 'tension'",
        ),
        ("/api/map?format=xml", "{}", "format: must be api, csv or json"),
        ("/api/grid?job=a%20b", "{}", "job: must be"),
    ];
    for (path, body, start) in cases {
        let r = s.post(path, body);
        let head: String = r.text().chars().take(300).collect();
        assert_eq!(r.status, 400, "{path} {body}: {head}");
        let msg = r.json()["error"].as_str().unwrap().to_string();
        assert!(msg.starts_with(start), "{path} {body}: {msg}");
        assert_one_line(&msg);
    }
}

#[test]
fn heavy_requests_beyond_the_limit_get_503() {
    let s = Server::start(&["--max-heavy", "1", "--queue-seconds", "0.2"]);
    let addr = s.addr.clone();
    std::thread::scope(|sc| {
        // A grid that takes seconds holds the one slot...
        let long = sc.spawn(|| s.post("/api/grid?job=busy", r#"{"points": 40, "log": true}"#));
        let t0 = std::time::Instant::now();
        loop {
            let p = s.get("/api/progress?job=busy").json();
            if p["state"] == "running" && p["done"].as_u64().unwrap_or(0) > 0 {
                break;
            }
            assert!(t0.elapsed().as_secs() < 60, "the grid never started: {addr}");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        // ...so a map waits 0.2 s and is refused.
        let r = s.post("/api/map", "{}");
        assert_eq!(r.status, 503, "{}", r.text());
        assert!(r.json()["error"]
            .as_str()
            .unwrap()
            .starts_with("busy: 1 heavy requests"));
        let g = long.join().unwrap();
        assert_eq!(g.status, 200, "{}", g.text());
    });
    // Bad input is answered at once, never queued behind the heavy work.
    assert_eq!(s.post("/api/map", r#"{"tension": "x"}"#).status, 400);
}

#[test]
fn a_client_that_hangs_up_cancels_its_work_and_frees_the_slot() {
    use std::io::Write;
    let s = Server::start(&["--max-heavy", "1", "--queue-seconds", "1"]);
    // A grid of many seconds takes the one slot; its client hangs up once it is running.
    let body = r#"{"points": 60, "log": true}"#;
    let mut c = std::net::TcpStream::connect(&s.addr).unwrap();
    write!(
        c,
        "POST /api/grid?job=gone HTTP/1.1\r\nHost: {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        s.addr,
        body.len()
    )
    .unwrap();
    let t0 = std::time::Instant::now();
    loop {
        let p = s.get("/api/progress?job=gone").json();
        if p["state"] == "running" && p["done"].as_u64().unwrap_or(0) > 0 {
            break;
        }
        assert!(t0.elapsed().as_secs() < 60, "the grid never started");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    drop(c);
    // The cancelled grid frees the slot within a second: a map queued behind it (waiting at
    // most 1 s) is served.
    let t1 = std::time::Instant::now();
    let r = s.post("/api/map", "{}");
    assert_eq!(r.status, 200, "{}", r.text());
    assert!(t1.elapsed().as_secs_f64() < 1.5, "{:?}", t1.elapsed());
}

#[test]
fn the_page_and_its_assets_are_served() {
    let s = Server::start(&[]);
    let r = s.get("/");
    assert_eq!(r.status, 200);
    assert!(r.header("content-type").unwrap().starts_with("text/html"));
    let html = r.text();
    assert!(html.contains(r#"<canvas id="ipmap""#));
    // Offline: nothing is loaded from another host.
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "no external asset"
    );
    for a in ["/app.js", "/app.css"] {
        let r = s.get(a);
        assert_eq!(r.status, 200, "{a}");
        assert!(
            !r.text().contains("https://"),
            "{a} loads nothing from another host"
        );
    }
    let nf = s.get("/nope");
    assert_eq!(nf.status, 404);
    assert!(nf.json()["error"].as_str().unwrap().starts_with("not found"));
    let l = s.get("/api/limits").json();
    assert_eq!(l["limits"]["max_ips"], 5329);
    assert!(l["fields"]["map"]
        .as_array()
        .unwrap()
        .contains(&Value::from("ip-step")));
}

#[test]
fn a_non_loopback_host_warns() {
    let s = Server::start(&["--host", "0.0.0.0"]);
    let err = s.stop();
    assert!(err.contains("warning: listening on 0.0.0.0:"), "{err}");
    let o = tetherdyn(&["serve", "--max-heavy", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr).trim(),
        "error: max-heavy: must be in [1, 64], got 0"
    );
}
