//! The message layouts documented for other languages (docs/ipc.md) are the compiled ones: every
//! field's offset (`core::mem::offset_of!`), size and type, and every message's size. The table
//! in docs/ipc.md between the `layout:begin` and `layout:end` markers must equal the one
//! rendered here; `GAITMIX_BLESS=1 cargo test -p gaitmix-ipc --test it layout` rewrites it after a
//! deliberate change of layout (which also needs a new `/vN` type name).

use core::mem::{offset_of, size_of};

use gaitmix_ipc::msg::*;
use gaitmix_ipc::topic::*;

fn field_size<T, F>(_: fn(&T) -> &F) -> usize {
    size_of::<F>()
}

macro_rules! table {
    ($out:ident, $t:ty, $name:expr, { $($f:ident : $ty:expr),* $(,)? }) => {{
        $out.push_str(&format!("\n### `{}` ({} bytes{})\n\n| field | offset | size | type |\n|---|---:|---:|---|\n",
            stringify!($t), size_of::<$t>(), $name));
        let mut end = 0;
        $(
            let off = offset_of!($t, $f);
            let size = field_size(|m: &$t| &m.$f);
            assert!(off >= end, "{}: {} overlaps", stringify!($t), stringify!($f));
            end = off + size;
            $out.push_str(&format!("| `{}` | {} | {} | {} |\n", stringify!($f), off, size, $ty));
        )*
        assert_eq!(end, size_of::<$t>(), "{}: fields do not fill the type (hidden padding)", stringify!($t));
    }};
}

fn render() -> String {
    let mut s = String::new();
    table!(s, Header, "", { seq: "u64", stamp_ns: "u64" });
    table!(s, GroundPoseMsg, "", { x: "f64", y: "f64", yaw: "f64" });
    table!(s, LevelPoseMsg, "", { x: "f64", y: "f64", z: "f64", yaw: "f64" });
    table!(s, BodyReferenceMsg, "", { torso: "LevelPoseMsg", left: "LevelPoseMsg", right: "LevelPoseMsg", zmp: "f64[2]", single_support: "u8", _pad: "u8[7]" });
    table!(s, FootprintValue, "", { forward: "f64", sideward: "f64", turn: "f64" });
    table!(s, MixMsg, "", { idx: "u16[32]", n: "u32", _pad: "u32", w: "f64[32]" });
    table!(s, CorrectionMsg, "", { torso: "f64[2]", torso_vt: "f64[2]", swing: "f64[2]", zmp_k: "f64", lift: "u32", land: "u32" });
    table!(s, PaceMsg, "", { has: "u8", lo: "u8", hi: "u8", _pad: "u8[5]", a: "f64", zmp_k: "f64" });
    table!(s, StepMsg, "", { kind: "u8", swing: "u8", has_base: "u8", has_correction: "u8", base: "u16", _pad2: "u16", samples: "u64", stance: "GroundPoseMsg", stance_sc: "f64[2]", x_mix: "MixMsg", y_mix: "MixMsg", start: "GroundPoseMsg", end: "GroundPoseMsg", footprint: "FootprintValue", correction: "CorrectionMsg", pace: "PaceMsg" });
    table!(s, GenStateMsg, "", { mode: "u8", _pad0: "u8", backward: "u8", left: "u8", swing: "u8", _pad: "u8[3]", stance: "GroundPoseMsg", start: "GroundPoseMsg", angle: "f64", torso: "f64[4]" });
    table!(s, StoppingMsg, "", { n: "u8", _pad: "u8[7]", steps: "StepMsg[2]", after_first: "GenStateMsg", after: "GenStateMsg" });
    table!(s, FootMsg, "", { kind: "u8", _pad: "u8[7]", values: "f64[16]" });
    table!(s, InputMsg, ", `gaitmix.Input/v1`", { header: "Header", forward: "f64", sideward: "f64", turn: "f64", done: "u8", _pad: "u8[7]" });
    table!(s, FootprintMsg, ", `gaitmix.Footprint/v2`", { header: "Header", at: "u64", footprint: "FootprintValue", clamp: "u8", end: "u8", has_step_time: "u8", _pad: "u8[5]", step_time: "f64" });
    table!(s, CommandQueryMsg, ", `gaitmix.CommandQuery/v1`", { header: "Header", cursor: "u64", t: "f64" });
    table!(s, StepRequestMsg, ", `gaitmix.StepRequest/v3`", { header: "Header", tick: "u64", t: "f64", basis: "u64", cursor: "u64", state: "GenStateMsg", has_shift: "u8", _pad: "u8[7]", shift: "f64[2]" });
    table!(s, MixedStepMsg, ", `gaitmix.MixedStep/v4`", { header: "Header", basis: "u64", cursor: "u64", outcome: "u8", done: "u8", has_step_time: "u8", moved: "u8", _pad: "u8[4]", step: "StepMsg", stopping: "StoppingMsg", after: "GenStateMsg", step_time: "f64", moved_from: "FootprintValue" });
    table!(s, ReferenceMsg, ", `gaitmix.Reference/v4`", { header: "Header", t: "f64", body: "BodyReferenceMsg", index: "u64", steps_started: "u64", flags: "u8", _pad: "u8[7]", step: "StepMsg" });
    table!(s, SensorsMsg, ", `gaitmix.Sensors/v1`", { header: "Header", sent_mono_ns: "u64", run: "u64", valid: "u8", end: "u8", _pad: "u8[2]", n_q: "u32", feet: "FootMsg[2]", torso_rotation: "f64[4]", torso_rate: "f64[3]", q: "f64[96]" });
    table!(s, TickMsg, ", `gaitmix.Tick/v2`", { header: "Header", run: "u64", end: "u8", has_lean: "u8", _pad: "u8[6]", lean: "f64[4]" });
    table!(s, JointTargetsMsg, ", `gaitmix.JointTargets/v1`", { header: "Header", sensors_mono_ns: "u64", sent_mono_ns: "u64", n_q: "u32", legs_ok: "u8", _pad: "u8[3]", offset: "f64[2]", q: "f64[96]", rates: "f64[96]" });
    table!(s, StepEventMsg, ", `gaitmix.StepEvent/v1`", { header: "Header", t: "f64", index: "u64", event: "u8", kind: "u8", foot: "u8", stopping: "u8", error: "u8", _pad: "u8[3]", commanded: "f64[3]", achieved: "f64[3]", stance_commanded: "f64[3]", stance_achieved: "f64[3]", footprint: "FootprintValue", from: "FootprintValue", error_values: "f64[3]" });
    table!(s, FrameMsg, ", `gaitmix.Frame/v1`", { header: "Header", t: "f64", n_links: "u32", n_q: "u32", n_polygon: "u32", has_zmp_measured: "u8", _pad: "u8[3]", links: "f64[96][7]", q: "f64[96]", targets: "f64[96]", torso: "f64[7]", zmp_reference: "f64[2]", zmp_measured: "f64[2]", polygon: "f64[8][2]" });
    table!(s, LoggerStatusMsg, ", `gaitmix.LoggerStatus/v1`", { header: "Header", frames: "u64", events: "u64", lost: "u64", messages: "u64", finished: "u8", _pad: "u8[7]" });
    table!(s, SensorsSlot, " (every `*Slot` is this header before its message)", { writer: "u64", count: "u64", check: "u64", msg: "SensorsMsg" });
    s
}

#[test]
fn docs_ipc_md_gives_the_compiled_layouts() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/ipc.md");
    let doc = std::fs::read_to_string(path).expect("docs/ipc.md");
    let (begin, end) = ("<!-- layout:begin -->\n", "<!-- layout:end -->");
    let (a, b) = (
        doc.find(begin).expect("layout:begin marker") + begin.len(),
        doc.find(end).expect("layout:end marker"),
    );
    let table = render();
    if std::env::var_os("GAITMIX_BLESS").is_some() {
        let new = format!("{}{}\n{}", &doc[..a], table.trim_start(), &doc[b..]);
        std::fs::write(path, new).expect("writing docs/ipc.md");
        return;
    }
    assert_eq!(
        doc[a..b].trim(),
        table.trim(),
        "docs/ipc.md's layout tables differ from the compiled layouts"
    );
}
