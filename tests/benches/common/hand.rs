//! Hand-written Rust with the reactive semantics of the trees: the lower bound.
//!
//! Each function keeps what the generated code keeps, the Running action (as its index
//! plus one, zero for none), and halts it when the condition of its own pair starts to
//! hold or a pair to its left fails or runs. No allocation, no indirection.

use bt_runtime::Status;

use super::world::World;

/// `sequence { fallback { c0 a0 } fallback { c1 a1 } fallback { c2 a2 } }`, written out.
#[derive(Debug, Default)]
pub struct PickAndPlace {
    running: u8,
}

impl PickAndPlace {
    /// Ticks the tree once.
    #[inline]
    pub fn tick(&mut self, w: &mut World<3>) -> Status {
        // Pair 0.
        if w.holds(0) {
            if self.running == 1 {
                w.halt(0);
                self.running = 0;
            }
        } else {
            match w.act(0) {
                Status::Success => {
                    if self.running == 1 {
                        self.running = 0;
                    }
                }
                s => return self.decide(w, 1, s),
            }
        }
        // Pair 1.
        if w.holds(1) {
            if self.running == 2 {
                w.halt(1);
                self.running = 0;
            }
        } else {
            match w.act(1) {
                Status::Success => {
                    if self.running == 2 {
                        self.running = 0;
                    }
                }
                s => return self.decide(w, 2, s),
            }
        }
        // Pair 2.
        if w.holds(2) {
            if self.running == 3 {
                w.halt(2);
                self.running = 0;
            }
        } else {
            match w.act(2) {
                Status::Success => {
                    if self.running == 3 {
                        self.running = 0;
                    }
                }
                s => return self.decide(w, 3, s),
            }
        }
        Status::Success
    }

    /// Pair `pair - 1` decided the sequence with `s`: halt a Running action to its right.
    #[inline(always)]
    fn decide(&mut self, w: &mut World<3>, pair: u8, s: Status) -> Status {
        if self.running > pair {
            w.halt(usize::from(self.running - 1));
        }
        self.running = if s == Status::Running { pair } else { 0 };
        s
    }

    /// Halts the Running action, if any.
    pub fn halt(&mut self, w: &mut World<3>) {
        if self.running != 0 {
            w.halt(usize::from(self.running - 1));
            self.running = 0;
        }
    }
}

/// `sequence { fallback { c0 a0 } ... fallback { c(N-1) a(N-1) } }` for any `N`, as a loop.
#[derive(Debug, Default)]
pub struct Pairs {
    running: u8,
}

impl Pairs {
    /// Ticks the tree once.
    #[inline]
    pub fn tick<const N: usize>(&mut self, w: &mut World<N>) -> Status {
        for i in 0..N {
            let pair = i as u8 + 1;
            if w.holds(i) {
                if self.running == pair {
                    w.halt(i);
                    self.running = 0;
                }
                continue;
            }
            match w.act(i) {
                Status::Success => {
                    if self.running == pair {
                        self.running = 0;
                    }
                }
                s => {
                    if self.running > pair {
                        w.halt(usize::from(self.running - 1));
                    }
                    self.running = if s == Status::Running { pair } else { 0 };
                    return s;
                }
            }
        }
        Status::Success
    }
}
