//! Ticking and halting allocate nothing: a counting global allocator sees no call.

use bt_tests::alloc::{CountingAllocator, allocations};

use bt_runtime::Status;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

bt_runtime::bt! {
    leaves Robot {
        condition ok(n: u32)
        action work(name: &'static str)
    }
    tree Inner { sequence* { work("a") retry(3) work("b") } }
    tree Everything {
        fallback {
            parallel(2) { ok(1) Inner repeat(2) work("c") }
            sequence { invert ok(2) force_success work("d") force_failure work("e") }
        }
    }
}

struct Cycle(u32);

impl Robot for Cycle {
    fn ok(&mut self, n: u32) -> bool {
        !self.0.wrapping_add(n).is_multiple_of(3)
    }

    fn work(&mut self, name: &'static str) -> Status {
        self.0 = self.0.wrapping_mul(31).wrapping_add(name.len() as u32 + 7);
        match self.0 % 3 {
            0 => Status::Success,
            1 => Status::Failure,
            _ => Status::Running,
        }
    }
}

#[test]
fn ticks_and_halts_do_not_allocate() {
    let mut tree = Everything::new();
    let mut leaves = Cycle(1);
    let mut statuses = [0usize; 3];
    let before = allocations();
    for i in 0..10_000 {
        let status = tree.tick(&mut leaves);
        statuses[status as usize] += 1;
        if i % 97 == 0 {
            tree.halt(&mut leaves);
        }
    }
    let after = allocations();
    assert_eq!(after - before, 0);
    // The run went through all three results, so the counting saw real work.
    assert!(statuses.iter().all(|&n| n > 0), "{statuses:?}");
}
