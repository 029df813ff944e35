//! The paper's Example 2: a robust grasp. The right hand is unavailable, the left-hand
//! grasp starts but fails, and grasping with both hands succeeds: the fallback tries
//! each alternative in turn.

use bt_examples::Trace;
use bt_runtime::Status;

/// Which hand to grasp with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hand {
    Right,
    Left,
    Both,
}

bt_runtime::bt! {
    leaves Grasper {
        condition object_grasped
        action grasp(hand: Hand)
    }

    tree Grasp {
        fallback {
            object_grasped
            grasp(Hand::Right)
            grasp(Hand::Left)
            grasp(Hand::Both)
        }
    }
}

#[derive(Default)]
struct World {
    /// Ticks spent on the grasp in progress, per hand.
    progress: [u32; 3],
    /// The left hand has felt that the object is too heavy for one hand.
    too_heavy_for_one_hand: bool,
    grasped: bool,
    trace: Trace,
}

impl Grasper for World {
    fn object_grasped(&mut self) -> bool {
        let holds = self.grasped;
        self.trace.checked("object_grasped", holds)
    }

    fn grasp(&mut self, hand: Hand) -> Status {
        let name = format!("grasp({hand:?})");
        let progress = &mut self.progress[hand as usize];
        let status = match hand {
            // The right hand is busy holding a tool.
            Hand::Right => Status::Failure,
            // The left hand closes and lifts, and feels the object is too heavy for it.
            Hand::Left if self.too_heavy_for_one_hand => Status::Failure,
            Hand::Left => {
                *progress += 1;
                if *progress < 2 {
                    Status::Running
                } else {
                    self.too_heavy_for_one_hand = true;
                    Status::Failure
                }
            }
            // Both hands together take three ticks and hold it.
            Hand::Both => {
                *progress += 1;
                if *progress < 3 {
                    Status::Running
                } else {
                    self.grasped = true;
                    Status::Success
                }
            }
        };
        if status != Status::Running {
            self.progress[hand as usize] = 0;
        }
        self.trace.ticked(&name, status)
    }

    fn halt_grasp(&mut self, hand: Hand) {
        self.progress[hand as usize] = 0;
        self.trace.halted(&format!("grasp({hand:?})"));
    }
}

fn main() {
    let mut world = World::default();
    let mut tree = Grasp::new();
    for tick in 1..=20 {
        let status = tree.tick(&mut world);
        world.trace.finish(tick, status);
        if status != Status::Running {
            println!("\nthe grasp ended with {status:?} after {tick} ticks");
            return;
        }
    }
}
