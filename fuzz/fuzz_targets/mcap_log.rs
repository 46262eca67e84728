//! The MCAP log reader behind `gaitmix plot` (`WalkTrace::from_mcap`) and `gaitmix log
//! recover`: any bytes are a walk, or a typed error; never a panic, an abort on a huge
//! declared size, or a hang. What `recover` writes reads back complete, with the same messages.
#![no_main]

use gaitmix::plot::WalkTrace;
use gaitmix_sim::log::{LogEnd, read_log, recover};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = WalkTrace::from_mcap(data);
    let Ok((copy, what)) = recover(data) else {
        return;
    };
    let original = read_log(data).expect("recover read it");
    let again = read_log(&copy).expect("the recovered copy reads");
    assert_eq!(again.end, LogEnd::Complete);
    assert_eq!(again.messages, original.messages);
    assert_eq!(what.messages, original.messages.len());
});
