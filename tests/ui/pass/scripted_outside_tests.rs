//! Scripted leaves outside the crate's own `#[cfg(test)]`: an integration test in
//! `tests/`, like this file, is another crate, built without `cfg(test)` for the crate
//! whose `bt!` generated the trait. `Scripted<S>` still implements it.

use core::time::Duration;

use bt_runtime::Status;
use bt_runtime::testing::{Leaf, Script, Scripted};

mod door {
    bt_runtime::bt! {
        pub leaves Door {
            condition door_open
            action open(speed: u8) state u32
            clock now
        }
        pub tree OpenDoor { fallback { door_open timeout(1s) open(3) } }
    }
}

/// The door stays shut and opening it takes two ticks; the clock stands at zero.
#[derive(Default)]
struct Shut {
    opens: u32,
    starts: u32,
}

impl Script for Shut {
    fn tick(&mut self, leaf: Leaf<'_>) -> Status {
        match leaf.name {
            "door_open" => Status::Failure,
            _ => {
                self.opens += 1;
                if self.opens < 2 { Status::Running } else { Status::Success }
            }
        }
    }

    fn start(&mut self, _: Leaf<'_>) {
        self.starts += 1;
    }

    fn now(&mut self) -> Duration {
        Duration::ZERO
    }
}

fn main() {
    let mut leaves = Scripted(Shut::default());
    let mut tree = door::OpenDoor::new();
    assert_eq!(tree.tick(&mut leaves), Status::Running);
    assert_eq!(tree.tick(&mut leaves), Status::Success);
    assert_eq!((leaves.opens, leaves.starts), (2, 1));
}
