//! A global allocator that counts allocations, for the tests that prove ticking
//! allocates nothing. Each such test binary installs it with
//! `#[global_allocator] static GLOBAL: CountingAllocator = CountingAllocator;`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

/// The system allocator, counting every allocation.
#[derive(Debug)]
pub struct CountingAllocator;

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for CountingAllocator {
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

/// How many allocations the process has made so far (when [`CountingAllocator`] is its
/// global allocator).
pub fn allocations() -> usize {
    ALLOCATIONS.load(Ordering::SeqCst)
}

#[cfg(test)]
mod tests {
    use super::{CountingAllocator, allocations};

    #[global_allocator]
    static GLOBAL: CountingAllocator = CountingAllocator;

    /// The counter sees allocations, so a test that finds none has not looked away.
    #[test]
    fn an_allocation_is_counted() {
        let before = allocations();
        let boxed = std::hint::black_box(Box::new(7u64));
        assert!(allocations() > before);
        drop(boxed);
    }
}
