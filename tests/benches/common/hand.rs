//! Hand-written Rust with the reactive semantics of the trees: the lower bound.
//!
//! Each function keeps what the generated code keeps, the Running action (as its index
//! plus one, zero for none), and halts it when the condition of its own pair starts to
//! hold or a pair to its left fails or runs. No allocation, no indirection.

use bt_runtime::Status;

use super::world::World;

/// One `fallback { ci ai }` under the root sequence, written out. `$prev` is the Running
/// action after the previous tick (index plus one, zero for none); `running` starts the
/// tick at zero and is set when an action is Running.
macro_rules! pair {
    ($self:ident, $w:ident, $prev:ident, $i:literal) => {
        if $w.holds($i) {
            if $prev == $i + 1 {
                $w.halt($i);
            }
        } else {
            let s = $w.act($i);
            if s != Status::Success {
                if s == Status::Running {
                    $self.running = $i + 1;
                }
                if $prev > $i + 1 {
                    $w.halt(usize::from($prev - 1));
                }
                return s;
            }
        }
    };
}

/// `sequence { fallback { c0 a0 } fallback { c1 a1 } fallback { c2 a2 } }`, written out.
#[derive(Debug, Default)]
pub struct PickAndPlace {
    running: u8,
}

impl PickAndPlace {
    /// Ticks the tree once.
    #[inline]
    pub fn tick(&mut self, w: &mut World<3>) -> Status {
        let prev = self.running;
        self.running = 0;
        pair!(self, w, prev, 0);
        pair!(self, w, prev, 1);
        pair!(self, w, prev, 2);
        Status::Success
    }
}

/// Fifty pairs under one sequence, written out.
#[derive(Debug, Default)]
pub struct Pairs50 {
    running: u8,
}

impl Pairs50 {
    /// Ticks the tree once.
    #[inline]
    pub fn tick(&mut self, w: &mut World<50>) -> Status {
        let prev = self.running;
        self.running = 0;
        pair!(self, w, prev, 0);
        pair!(self, w, prev, 1);
        pair!(self, w, prev, 2);
        pair!(self, w, prev, 3);
        pair!(self, w, prev, 4);
        pair!(self, w, prev, 5);
        pair!(self, w, prev, 6);
        pair!(self, w, prev, 7);
        pair!(self, w, prev, 8);
        pair!(self, w, prev, 9);
        pair!(self, w, prev, 10);
        pair!(self, w, prev, 11);
        pair!(self, w, prev, 12);
        pair!(self, w, prev, 13);
        pair!(self, w, prev, 14);
        pair!(self, w, prev, 15);
        pair!(self, w, prev, 16);
        pair!(self, w, prev, 17);
        pair!(self, w, prev, 18);
        pair!(self, w, prev, 19);
        pair!(self, w, prev, 20);
        pair!(self, w, prev, 21);
        pair!(self, w, prev, 22);
        pair!(self, w, prev, 23);
        pair!(self, w, prev, 24);
        pair!(self, w, prev, 25);
        pair!(self, w, prev, 26);
        pair!(self, w, prev, 27);
        pair!(self, w, prev, 28);
        pair!(self, w, prev, 29);
        pair!(self, w, prev, 30);
        pair!(self, w, prev, 31);
        pair!(self, w, prev, 32);
        pair!(self, w, prev, 33);
        pair!(self, w, prev, 34);
        pair!(self, w, prev, 35);
        pair!(self, w, prev, 36);
        pair!(self, w, prev, 37);
        pair!(self, w, prev, 38);
        pair!(self, w, prev, 39);
        pair!(self, w, prev, 40);
        pair!(self, w, prev, 41);
        pair!(self, w, prev, 42);
        pair!(self, w, prev, 43);
        pair!(self, w, prev, 44);
        pair!(self, w, prev, 45);
        pair!(self, w, prev, 46);
        pair!(self, w, prev, 47);
        pair!(self, w, prev, 48);
        pair!(self, w, prev, 49);
        Status::Success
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

/// `trees/mixed.bt`, written out: the Running actions as a bit set, the two memory
/// indices and the two counters.
#[derive(Debug, Default)]
pub struct Mixed {
    running: u16,
    /// `sequence* { a1 force_success c5 a2 }`: the child to resume at.
    mem1: u8,
    /// `sequence* { repeat(2) a6 a7 }`: the child to resume at.
    mem3: u8,
    /// `repeat(2)`: successful runs.
    repeats: u8,
    /// `retry(2)`: failed attempts.
    retries: u8,
}

impl Mixed {
    #[inline(always)]
    fn act(&mut self, w: &mut World<12>, i: usize) -> Status {
        let s = w.act(i);
        if s == Status::Running {
            self.running |= 1 << i;
        } else {
            self.running &= !(1 << i);
        }
        s
    }

    #[inline(always)]
    fn stop(&mut self, w: &mut World<12>, i: usize) {
        if self.running & (1 << i) != 0 {
            self.running &= !(1 << i);
            w.halt(i);
        }
    }

    /// Halts the children of the root from `first` on, left to right.
    #[inline(always)]
    fn halt_from(&mut self, w: &mut World<12>, first: u8) {
        if self.running == 0 && (self.mem1 | self.mem3 | self.repeats | self.retries) == 0 {
            return;
        }
        if first <= 1 {
            self.stop(w, 1);
            self.stop(w, 2);
            self.mem1 = 0;
        }
        if first <= 2 {
            self.stop(w, 3);
            self.stop(w, 4);
            self.stop(w, 5);
        }
        if first <= 3 {
            self.stop(w, 6);
            self.stop(w, 7);
            self.repeats = 0;
            self.mem3 = 0;
        }
        if first <= 4 {
            self.stop(w, 9);
            self.stop(w, 10);
            self.retries = 0;
        }
        self.stop(w, 11);
    }

    /// Ticks the tree once.
    #[inline]
    pub fn tick(&mut self, w: &mut World<12>) -> Status {
        // fallback { c0 a0 }
        let s = if w.holds(0) {
            self.stop(w, 0);
            Status::Success
        } else {
            self.act(w, 0)
        };
        if s != Status::Success {
            self.halt_from(w, 1);
            return s;
        }
        // fallback { c2 sequence* { a1 force_success c5 a2 } }
        let s = if w.holds(2) {
            self.stop(w, 1);
            self.stop(w, 2);
            self.mem1 = 0;
            Status::Success
        } else {
            self.memory1(w)
        };
        if s != Status::Success {
            self.halt_from(w, 2);
            return s;
        }
        // fallback { c3 parallel(1) { a3 sequence { a4 a5 } } }
        let s = if w.holds(3) {
            self.stop(w, 3);
            self.stop(w, 4);
            self.stop(w, 5);
            Status::Success
        } else {
            self.parallel(w)
        };
        if s != Status::Success {
            self.halt_from(w, 3);
            return s;
        }
        // fallback { c7 sequence* { repeat(2) a6 a7 } }
        let s = if w.holds(7) {
            self.stop(w, 6);
            self.stop(w, 7);
            self.repeats = 0;
            self.mem3 = 0;
            Status::Success
        } else {
            self.memory3(w)
        };
        if s != Status::Success {
            self.halt_from(w, 4);
            return s;
        }
        // retry(2) sequence { fallback { c9 a9 } fallback { c10 force_failure a10 } }
        let s = self.retry(w);
        if s != Status::Success {
            self.halt_from(w, 5);
            return s;
        }
        // fallback { c11 invert invert a11 }
        if w.holds(11) {
            self.stop(w, 11);
            Status::Success
        } else {
            self.act(w, 11)
        }
    }

    #[inline(always)]
    fn memory1(&mut self, w: &mut World<12>) -> Status {
        if self.mem1 == 0 {
            let s = self.act(w, 1);
            if s != Status::Success {
                return s;
            }
            self.mem1 = 1;
        }
        if self.mem1 == 1 {
            // force_success c5
            let _ = w.holds(5);
            self.mem1 = 2;
        }
        let s = self.act(w, 2);
        if s != Status::Running {
            self.mem1 = 0;
        }
        s
    }

    #[inline(always)]
    fn parallel(&mut self, w: &mut World<12>) -> Status {
        let s3 = self.act(w, 3);
        let s45 = match self.act(w, 4) {
            Status::Success => self.act(w, 5),
            s => {
                self.stop(w, 5);
                s
            }
        };
        let successes = u8::from(s3 == Status::Success) + u8::from(s45 == Status::Success);
        let failures = u8::from(s3 == Status::Failure) + u8::from(s45 == Status::Failure);
        if successes >= 1 || failures > 1 {
            self.stop(w, 3);
            self.stop(w, 4);
            self.stop(w, 5);
            if successes >= 1 {
                Status::Success
            } else {
                Status::Failure
            }
        } else {
            Status::Running
        }
    }

    #[inline(always)]
    fn memory3(&mut self, w: &mut World<12>) -> Status {
        if self.mem3 == 0 {
            // repeat(2) a6
            let s = match self.act(w, 6) {
                Status::Success => {
                    self.repeats += 1;
                    if self.repeats < 2 {
                        Status::Running
                    } else {
                        self.repeats = 0;
                        Status::Success
                    }
                }
                Status::Failure => {
                    self.repeats = 0;
                    Status::Failure
                }
                Status::Running => Status::Running,
            };
            if s != Status::Success {
                return s;
            }
            self.mem3 = 1;
        }
        let s = self.act(w, 7);
        if s != Status::Running {
            self.mem3 = 0;
        }
        s
    }

    #[inline(always)]
    fn retry(&mut self, w: &mut World<12>) -> Status {
        let s = 'attempt: {
            let s = if w.holds(9) {
                self.stop(w, 9);
                Status::Success
            } else {
                self.act(w, 9)
            };
            if s != Status::Success {
                self.stop(w, 10);
                break 'attempt s;
            }
            if w.holds(10) {
                self.stop(w, 10);
                Status::Success
            } else {
                // force_failure a10
                match self.act(w, 10) {
                    Status::Running => Status::Running,
                    _ => Status::Failure,
                }
            }
        };
        match s {
            Status::Failure => {
                self.retries += 1;
                if self.retries < 2 {
                    Status::Running
                } else {
                    self.retries = 0;
                    Status::Failure
                }
            }
            Status::Success => {
                self.retries = 0;
                Status::Success
            }
            Status::Running => Status::Running,
        }
    }
}
