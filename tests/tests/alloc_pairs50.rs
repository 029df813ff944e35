//! Ticking the 50-pair tree of the tick benchmark allocates nothing, with and without an
//! observer, halts included.

use bt_tests::alloc::{CountingAllocator, allocations};

#[path = "../benches/common/mod.rs"]
mod common;

use common::world::World;
use common::{Counting, pairs50};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn ticking_fifty_pairs_allocates_nothing() {
    let mut tree = pairs50::Pairs50::new();
    let mut world = World::<50>::default();
    let mut observer = Counting::default();
    let before = allocations();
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
    let allocations = allocations() - before;
    assert!(
        world.halts > 0 && observer.ticks > 0,
        "the run halts and observes"
    );
    assert_eq!(
        allocations, 0,
        "ticks and halts of the 50-pair tree allocated"
    );
}
