//! The integration tests of gaitmix-ipc, in one binary: the futex bell, the compiled message
//! layouts, the topics across processes and the wire checks of every message.

use gaitmix_ipc::alloc_count::CountingAlloc;

// Counts each thread's allocations for the no-allocation tests (`thread_allocs`).
#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

mod bell;
mod layout;
mod lines;
mod topics;
mod wire;
