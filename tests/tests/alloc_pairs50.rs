//! Ticking the 50-pair tree of the tick benchmark allocates nothing, with and without an
//! observer, halts included.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "../benches/common/mod.rs"]
mod common;

use common::world::World;
use common::{Counting, pairs50};

struct CountingAlloc;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: the caller upholds `alloc`'s contract.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller upholds `dealloc`'s contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

#[test]
fn ticking_fifty_pairs_allocates_nothing() {
    let mut tree = pairs50::Pairs50::new();
    let mut world = World::<50>::default();
    let mut observer = Counting::default();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for t in 0..1_000 {
        if t % 2 == 0 {
            tree.tick(&mut world);
        } else {
            bt_runtime::Tree::tick_with(&mut tree, &mut world, &mut observer);
        }
        if t % 13 == 12 {
            // As when a person moves the object: makes the tree halt a Running action.
            world.undo(0);
        }
    }
    tree.halt(&mut world);
    let allocations = ALLOCATIONS.load(Ordering::SeqCst) - before;
    assert!(
        world.halts > 0 && observer.ticks > 0,
        "the run halts and observes"
    );
    assert_eq!(
        allocations, 0,
        "ticks and halts of the 50-pair tree allocated"
    );
}
