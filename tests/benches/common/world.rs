//! The simulated world that every implementation ticks.
//!
//! Action `i` returns Running twice, then Success; condition `i` holds when action `i`
//! has completed in the current cycle. When the last action completes, the cycle ends
//! and every condition stops holding again, so a run goes on forever.

use bt_runtime::Status;

/// A world of `N` condition/action pairs; the last action ends the cycle.
#[derive(Debug, Clone)]
pub struct World<const N: usize> {
    /// Ticks of each action since it last started.
    progress: [u8; N],
    /// Whether each action has completed in the current cycle.
    done: [bool; N],
    /// Every action tick so far.
    pub action_ticks: u64,
    /// Every condition tick so far.
    pub condition_ticks: u64,
    /// Every halt so far.
    pub halts: u64,
}

impl<const N: usize> Default for World<N> {
    fn default() -> Self {
        World {
            progress: [0; N],
            done: [false; N],
            action_ticks: 0,
            condition_ticks: 0,
            halts: 0,
        }
    }
}

impl<const N: usize> World<N> {
    /// Condition `i`: whether action `i` has completed in this cycle.
    #[inline(always)]
    pub fn holds(&mut self, i: usize) -> bool {
        self.condition_ticks += 1;
        self.done[i]
    }

    /// Action `i`: Running twice, then Success; the last action ends the cycle.
    #[inline(always)]
    pub fn act(&mut self, i: usize) -> Status {
        self.action_ticks += 1;
        if self.progress[i] < 2 {
            self.progress[i] += 1;
            return Status::Running;
        }
        self.progress[i] = 0;
        if i == N - 1 {
            self.done = [false; N];
        } else {
            self.done[i] = true;
        }
        Status::Success
    }

    /// Halts action `i`: it starts over when ticked again.
    #[inline(always)]
    pub fn halt(&mut self, i: usize) {
        self.halts += 1;
        self.progress[i] = 0;
    }

    /// A disturbance, as when a person moves the object: action `i` no longer counts
    /// as completed. Only the agreement test calls it, to make halts happen.
    pub fn undo(&mut self, i: usize) {
        self.done[i] = false;
    }

    /// The counts that every implementation must agree on.
    pub fn counts(&self) -> (u64, u64, u64) {
        (self.action_ticks, self.condition_ticks, self.halts)
    }
}
