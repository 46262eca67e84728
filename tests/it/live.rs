//! `gaitmix sim --live`: a Foxglove WebSocket client connects (subprotocol `foxglove.sdk.v1`: the
//! `foxglove` crate's name since 0.x for the wire format of `foxglove.websocket.v1`),
//! subscribes to every channel and receives the robot description, the link transforms and the
//! ZMPs in standard Foxglove schemas, with numbers that fit the robot: the torso at its height,
//! each transform in its URDF parent's frame, the measured ZMP inside the support polygon.
//! And a port in use is refused with a message that names the address.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::net::TcpListener;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use serde_json::{Value, json};
use tungstenite::client::IntoClientRequest;
use tungstenite::http::HeaderValue;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, connect};

/// How far outside the support polygon's bounding box a measured ZMP may lie, m: the sensors'
/// centre of pressure lies inside the soles in contact; the polygon is written at the same tick.
const ZMP_MARGIN_M: f64 = 0.005;

/// How far the simulated torso may leave the posture's torso height range, m.
const TORSO_SLACK_M: f64 = 0.010;

/// The subprotocol offered: the Foxglove WebSocket protocol v1 under the name the `foxglove` crate
/// (0.30) accepts; the current Foxglove app offers it too.
const SUBPROTOCOL: &str = "foxglove.sdk.v1";

/// The schema every checked topic must have (Foxglove's own names).
const SCHEMAS: [(&str, &str); 6] = [
    ("/robot_description", "std_msgs/String"),
    ("/tf", "foxglove.FrameTransforms"),
    ("/zmp/reference", "foxglove.Point3InFrame"),
    ("/zmp/measured", "foxglove.Point3InFrame"),
    ("/support_polygon", "foxglove.SceneUpdate"),
    ("/joints", "foxglove.JointStates"),
];

#[test]
fn a_foxglove_client_receives_the_robot_its_transforms_and_zmps_in_standard_schemas() {
    let robot = gaitmix::robots::h6::robot().expect("H6");
    let m = &robot.model;
    let dir = std::env::temp_dir().join(format!("gaitmix-live-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let log = dir.join("live.mcap");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args([
            "sim",
            "examples/forward.toml",
            "--live=127.0.0.1:0",
            "--wait-client",
        ])
        .arg("--log")
        .arg(&log)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("gaitmix sim starts");
    let (_, got) = watch(&mut child);
    let status = child.wait().expect("the run ends");
    assert!(status.success(), "{status}");
    let of = |topic: &'static str| got.iter().filter(move |(t, _, _)| t == topic);

    // The robot description: the URDF, on subscription (and again if the run's log wrote it
    // after the subscription).
    let urdf: Vec<_> = of("/robot_description").collect();
    assert!(
        !urdf.is_empty() && urdf.len() <= 2,
        "{} descriptions",
        urdf.len()
    );
    for (_, _, v) in urdf {
        assert_eq!(v["data"].as_str(), Some(robot.urdf_text.as_str()));
    }

    // Transforms: the URDF tree, the torso at its height.
    let names: Vec<&str> = m.links().map(|l| l.name.as_str()).collect();
    let h = m.params.torso_height;
    let tf: Vec<_> = of("/tf").collect();
    assert!(tf.len() >= 50, "{} transform messages", tf.len());
    for (_, _, v) in &tf {
        let list = v["transforms"].as_array().expect("transforms");
        assert_eq!(list.len(), names.len());
        for (link, x) in m.links().zip(list) {
            assert_eq!(x["child_frame_id"], link.name.as_str());
            let parent = link.parent.map_or("world", |p| names[p]);
            assert_eq!(x["parent_frame_id"], parent);
        }
        let root = list
            .iter()
            .find(|x| x["parent_frame_id"] == "world")
            .expect("world -> root");
        assert_eq!(root["child_frame_id"], names[m.torso()]);
        let z = root["translation"]["z"].as_f64().expect("z");
        // Inside the posture's torso height range (robot.toml), give or take the 10 mm the
        // servo's compliance and the sole contact let it sink or rise.
        assert!(
            z > m.params.torso_height_min - TORSO_SLACK_M
                && z < m.params.torso_height_max + TORSO_SLACK_M,
            "torso at {z} m, range [{}, {}] m (nominal {h} m)",
            m.params.torso_height_min,
            m.params.torso_height_max
        );
        let q = &root["rotation"];
        let norm: f64 = ["x", "y", "z", "w"]
            .iter()
            .map(|k| q[*k].as_f64().expect("quaternion").powi(2))
            .sum();
        assert!((norm - 1.0).abs() < 1e-9, "|q|^2 = {norm}");
    }

    // ZMPs: the measured one inside the support polygon of the same instant.
    let polygons: BTreeMap<u64, Vec<(f64, f64)>> = of("/support_polygon")
        .map(|(_, t, v)| {
            let pts = v["entities"][0]["lines"]
                .as_array()
                .and_then(|l| l.first())
                .map_or(Vec::new(), |l| {
                    l["points"]
                        .as_array()
                        .expect("points")
                        .iter()
                        .map(|p| (p["x"].as_f64().expect("x"), p["y"].as_f64().expect("y")))
                        .collect()
                });
            (*t, pts)
        })
        .collect();
    let measured: Vec<_> = of("/zmp/measured").collect();
    let reference: Vec<_> = of("/zmp/reference").collect();
    assert!(measured.len() >= 50, "{} measured ZMPs", measured.len());
    assert_eq!(reference.len(), tf.len());
    let mut checked = 0;
    for (_, t, v) in measured {
        assert_eq!(v["frame_id"], "world");
        let (x, y) = (
            v["point"]["x"].as_f64().expect("x"),
            v["point"]["y"].as_f64().expect("y"),
        );
        let Some(poly) = polygons.get(t).filter(|p| p.len() >= 3) else {
            continue;
        };
        let (x0, x1) = poly
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let (y0, y1) = poly
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
        assert!(
            x >= x0 - ZMP_MARGIN_M
                && x <= x1 + ZMP_MARGIN_M
                && y >= y0 - ZMP_MARGIN_M
                && y <= y1 + ZMP_MARGIN_M,
            "ZMP ({x}, {y}) at {t} ns outside [{x0}, {x1}] x [{y0}, {y1}]"
        );
        checked += 1;
    }
    assert!(
        checked >= 50,
        "{checked} measured ZMPs checked against polygons"
    );
    // The walk went forward: the last reference ZMP is ahead of the first by most of the walk.
    let rx = |v: &Value| v["point"]["x"].as_f64().expect("x");
    let (first, last) = (rx(&reference[0].2), rx(&reference[reference.len() - 1].2));
    assert!(last - first > 0.3, "reference ZMP from {first} to {last} m");

    println!(
        "live: {} messages, {} /tf, {} measured ZMPs checked inside their polygons, reference ZMP x {first:.3} -> {last:.3} m",
        got.len(),
        tf.len(),
        checked
    );
    // The joints in Foxglove's JointStates.
    let joints = of("/joints").next().expect("a JointStates message");
    assert_eq!(
        joints.2["joints"].as_array().expect("joints").len(),
        robot.joint_names.len()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A live view's channels: id -> (topic, schema name).
type Channels = BTreeMap<u64, (String, String)>;

/// A Foxglove client of the run `child` (its stdout piped): waits for the live view's address on
/// stdout, connects, checks the advertised schemas, subscribes to every channel and collects
/// every message until the server goes: the channels and the messages (topic, log time ns,
/// JSON).
fn watch(child: &mut Child) -> (Channels, Vec<(String, u64, Value)>) {
    let mut out = BufReader::new(child.stdout.take().expect("stdout"));
    // The address, on the first line that names one.
    let mut url = None;
    let mut lines = Vec::new();
    while url.is_none() {
        let mut line = String::new();
        if out.read_line(&mut line).expect("a line") == 0 {
            panic!("no ws:// address in {lines:?}");
        }
        url = line
            .split_whitespace()
            .find(|w| w.starts_with("ws://"))
            .map(str::to_string);
        lines.push(line);
    }
    let url = url.expect("an address");
    // The rest of stdout, read on so the run never blocks on a full pipe.
    let drain = std::thread::spawn(move || std::io::copy(&mut out, &mut std::io::sink()));

    let mut req = url.as_str().into_client_request().expect("request");
    req.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        HeaderValue::from_static(SUBPROTOCOL),
    );
    let (mut ws, resp) = connect(req).expect("connects");
    assert_eq!(
        resp.headers()
            .get("Sec-WebSocket-Protocol")
            .and_then(|v| v.to_str().ok()),
        Some(SUBPROTOCOL)
    );
    if let MaybeTlsStream::Plain(s) = ws.get_ref() {
        // Only so a broken server cannot hang the test; nothing is timed.
        s.set_read_timeout(Some(Duration::from_secs(120)))
            .expect("timeout");
    }

    // The advertisement: channel id -> (topic, schema name).
    let mut channels: BTreeMap<u64, (String, String)> = BTreeMap::new();
    while channels.is_empty() {
        let Message::Text(t) = ws.read().expect("a message") else {
            continue;
        };
        let v: Value = serde_json::from_str(t.as_str()).expect("JSON");
        if v["op"] == "advertise" {
            for c in v["channels"].as_array().expect("channels") {
                assert_eq!(c["encoding"], "json", "{c}");
                assert_eq!(c["schemaEncoding"], "jsonschema", "{c}");
                channels.insert(
                    c["id"].as_u64().expect("id"),
                    (
                        c["topic"].as_str().expect("topic").to_string(),
                        c["schemaName"].as_str().expect("schemaName").to_string(),
                    ),
                );
            }
        }
    }
    let schema_of = |topic: &str| {
        channels
            .values()
            .find(|(t, _)| t == topic)
            .map(|(_, s)| s.clone())
    };
    for (topic, schema) in SCHEMAS {
        assert_eq!(schema_of(topic).as_deref(), Some(schema), "{topic}");
    }
    // Subscribe to everything, subscription id = channel id.
    let subs: Vec<Value> = channels
        .keys()
        .map(|id| json!({ "id": id, "channelId": id }))
        .collect();
    ws.send(Message::Text(
        json!({ "op": "subscribe", "subscriptions": subs })
            .to_string()
            .into(),
    ))
    .expect("subscribe");

    // Every message until the run ends and the server goes: (topic, log time ns, JSON).
    let mut got: Vec<(String, u64, Value)> = Vec::new();
    loop {
        match ws.read() {
            Ok(Message::Binary(b)) => {
                // MessageData: opcode 1, subscription id u32, log time u64, payload (LE).
                assert_eq!(b[0], 1, "a MessageData frame");
                let sub = u32::from_le_bytes(b[1..5].try_into().expect("4 bytes"));
                let t = u64::from_le_bytes(b[5..13].try_into().expect("8 bytes"));
                let topic = channels[&u64::from(sub)].0.clone();
                got.push((topic, t, serde_json::from_slice(&b[13..]).expect("JSON")));
            }
            Ok(Message::Close(_)) | Err(_) => break,
            Ok(_) => {}
        }
    }
    let _ = drain.join();
    (channels, got)
}

#[test]
fn gaitmix_launch_serves_the_live_view_from_its_logger_node() {
    // The processes of Figure 8 watched live: the logger node feeds the view with what it logs.
    let ns = format!("live-launch-{}", std::process::id());
    let mut child = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args([
            "launch",
            "examples/forward.toml",
            "--live=127.0.0.1:0",
            "--wait-client",
            "--quiet",
            "--ns",
            &ns,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("gaitmix launch starts");
    let (channels, got) = watch(&mut child);
    let status = child.wait().expect("the run ends");
    assert!(status.success(), "{status}");
    assert!(channels.len() >= SCHEMAS.len());
    let count = |topic: &str| got.iter().filter(|(t, _, _)| t == topic).count();
    // 1 ms frames of a walk of several seconds, thinned or not by the view: many of each.
    for topic in ["/tf", "/zmp/reference", "/zmp/measured", "/support_polygon"] {
        assert!(count(topic) >= 50, "{topic}: {} messages", count(topic));
    }
    let rx: Vec<f64> = got
        .iter()
        .filter(|(t, _, _)| t == "/zmp/reference")
        .map(|(_, _, v)| v["point"]["x"].as_f64().expect("x"))
        .collect();
    let (first, last) = (rx[0], rx[rx.len() - 1]);
    assert!(last - first > 0.3, "reference ZMP from {first} to {last} m");
    println!(
        "launch --live: {} messages, {} /tf, reference ZMP x {first:.3} -> {last:.3} m",
        got.len(),
        count("/tf")
    );
}

#[test]
fn a_port_in_use_is_refused_naming_the_address() {
    let taken = TcpListener::bind("127.0.0.1:0").expect("a port");
    let addr = taken.local_addr().expect("address").to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(["sim", "examples/forward.toml"])
        .arg(format!("--live={addr}"))
        .output()
        .expect("gaitmix runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&addr), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_bad_live_address_is_refused() {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(["sim", "examples/forward.toml", "--live=nonsense"])
        .output()
        .expect("gaitmix runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("HOST:PORT"), "{err}");
}

#[test]
fn the_foxglove_layout_names_only_topics_the_log_has_and_follows_the_torso() {
    let text = std::fs::read_to_string("docs/foxglove-layout.json").expect("the layout");
    let layout: Value = serde_json::from_str(&text).expect("JSON");
    let known: Vec<&str> = gaitmix::sim::log::CHANNELS.iter().map(|c| c.0).collect();
    let cfg = &layout["configById"];
    let three_d = &cfg["3D!gaitmix"];
    let robot = gaitmix::robots::h6::robot().expect("H6");
    let torso = robot.model.links().nth(robot.model.torso()).expect("torso");
    assert_eq!(three_d["followTf"], torso.name.as_str());
    let mut named: Vec<String> = three_d["topics"]
        .as_object()
        .expect("topics")
        .keys()
        .cloned()
        .collect();
    named.push(
        three_d["layers"]["robot"]["topic"]
            .as_str()
            .expect("URDF topic")
            .into(),
    );
    for (id, panel) in cfg.as_object().expect("panels") {
        for p in panel["paths"].as_array().into_iter().flatten() {
            let path = p["value"].as_str().expect("a path");
            named.push(path.split('.').next().expect("topic").to_string());
        }
        if let Some(t) = panel["topicPath"].as_str() {
            named.push(t.to_string());
        }
        assert!(
            layout["layout"].to_string().contains(id.as_str()),
            "{id} is placed"
        );
    }
    assert!(named.len() >= 8, "{named:?}");
    for t in &named {
        assert!(known.contains(&t.as_str()), "{t} is not a log topic");
    }
}
