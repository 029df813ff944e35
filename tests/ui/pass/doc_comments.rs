//! Doc comments inside `bt!`, as in a `.bt` file: `///` and `/** */` (which reach the
//! macro as `#[doc]` attributes) are accepted and documented items stay documented, so
//! `missing_docs` has nothing to say.
#![deny(missing_docs)]

/// The trees of the door robot.
pub mod door {
    bt_runtime::bt! {
        /// What the door robot can sense and do.
        pub leaves Door {
            /// Whether the door is open.
            condition door_open
            /** Pushes the door. */
            action push
        }

        /// Gets through the door, pushing when it is closed.
        pub tree Enter { fallback { door_open push } }
    }
}

struct Robot;

impl door::Door for Robot {
    fn door_open(&mut self) -> bool {
        false
    }
    fn push(&mut self) -> bt_runtime::Status {
        bt_runtime::Status::Success
    }
}

fn main() {
    let mut tree = door::Enter::new();
    assert_eq!(tree.tick(&mut Robot), bt_runtime::Status::Success);
}
