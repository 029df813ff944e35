//! Trees compiled through a renamed dependency (`bt` is `bt-runtime`), in a module without
//! the prelude and beside types that shadow the primitive and marker names: the
//! generated code must reach the runtime through the macro's `$crate` and write every
//! other path in full.
#![warn(missing_docs)]

/// Every name the generated code could use bare is taken here by a unit struct.
pub mod hostile {
    #![no_implicit_prelude]
    #![allow(non_camel_case_types, dead_code)]

    struct u8;
    struct u16;
    struct u32;
    struct usize;
    struct bool;
    struct str;
    struct Sized;
    struct Option;
    struct Some;
    struct None;
    struct Default;
    struct Debug;
    struct Clone;
    struct Status;
    mod bt_runtime {}
    mod core {}

    ::bt::bt! {

        pub leaves Door {
            condition open
            action push
            action wait
        }


        pub tree Enter {
            fallback {
                open
                retry(3) push
            }
        }


        pub tree Both {
            parallel(2) { Enter wait }
        }
    }

    ::bt::bt_file!("trees/wide.bt");
}

#[cfg(test)]
mod tests {
    use super::hostile::{Both, Door, Enter, Long, Wide};
    use bt::Status;

    struct Robot {
        pushes: u32,
        steps: u32,
    }

    impl Door for Robot {
        fn open(&mut self) -> bool {
            false
        }
        fn push(&mut self) -> Status {
            self.pushes += 1;
            if self.pushes < 2 {
                Status::Failure
            } else {
                Status::Success
            }
        }
        fn wait(&mut self) -> Status {
            Status::Success
        }
    }

    impl Wide for Robot {
        fn ready(&mut self) -> bool {
            false
        }
        fn step(&mut self) -> Status {
            self.steps += 1;
            Status::Success
        }
    }

    #[test]
    fn a_renamed_runtime_ticks() {
        let mut robot = Robot {
            pushes: 0,
            steps: 0,
        };
        let mut enter = Enter::new();
        assert_eq!(enter.tick(&mut robot), Status::Running);
        assert_eq!(enter.tick(&mut robot), Status::Success);
        assert_eq!(robot.pushes, 2);
        robot.pushes = 0;
        assert_eq!(Both::new().tick(&mut robot), Status::Running);
    }

    #[test]
    fn a_split_tree_from_a_file_ticks() {
        let mut robot = Robot {
            pushes: 0,
            steps: 0,
        };
        // `ready` fails first, so the sequence stops at once.
        assert_eq!(Long::new().tick(&mut robot), Status::Failure);
        assert_eq!(robot.steps, 0);
        assert!(Long::INFO.nodes.len() > 64);
    }
}
