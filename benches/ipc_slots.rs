//! The check every message slot carries in shared memory (`gaitmix_ipc::topic::seal`), on the
//! three messages of the 1 ms round trip: the writer computes it once per message and each
//! reader once per read. Its cost beside the round trip it rides on is what this measures.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gaitmix_ipc::msg::{JointTargetsMsg, ReferenceMsg, SensorsMsg};
use gaitmix_ipc::topic::seal;

fn bytes<M>(m: &M) -> &[u8] {
    // SAFETY: the messages are plain data with no hidden padding (`crates/ipc/tests/it/layout.rs`).
    unsafe { core::slice::from_raw_parts((m as *const M).cast::<u8>(), size_of::<M>()) }
}

fn benches(c: &mut Criterion) {
    let sensors = SensorsMsg::zeroed();
    let targets = JointTargetsMsg::zeroed();
    let reference = ReferenceMsg::default();
    for (name, b) in [
        ("seal_sensors_1136_bytes", bytes(&sensors)),
        ("seal_joint_targets_1592_bytes", bytes(&targets)),
        ("seal_reference_1040_bytes", bytes(&reference)),
    ] {
        c.bench_function(name, |bench| {
            bench.iter(|| seal(black_box(1_234_567), black_box(42), black_box(b)))
        });
    }
}

criterion_group!(g, benches);
criterion_main!(g);
