//! Properties that hold are proved by the build: these trees compile because every
//! `assert` item of their source holds (`tests/ui/refuted_property.rs` shows the other
//! side), and the trees they prove things about run as usual.

use bt_runtime::Status;

mod inline {
    bt_runtime::bt! {
        pub leaves Grasper { action grasp(hand: u8) }
        pub tree Grasp { fallback { grasp(0) grasp(1) grasp(2) } }
        assert Grasp { exclusive grasp(0), grasp(1), grasp(2) }
    }
}

mod timed {
    // Timing nodes and `parallel*` are proved too: with timeouts that do not expire and
    // delays that pass, the door opens, the beep sounds, and the tree succeeds.
    bt_runtime::bt! {
        pub leaves Door {
            clock now
            condition open
            action open_door ensures open
            action beep ensures open
        }
        pub tree Both { parallel*(2) { fallback { open timeout(5s) open_door } delay(1s) beep } }
        assert Both {
            converges
            open_door requires !open
        }
    }
}

mod from_file {
    bt_runtime::bt_file!("proofs/pick_and_place.bt");
}

struct Robot;

impl inline::Grasper for Robot {
    fn grasp(&mut self, hand: u8) -> Status {
        if hand == 2 {
            Status::Success
        } else {
            Status::Failure
        }
    }
}

impl from_file::Manipulator for Robot {
    fn object_close(&mut self) -> bool {
        true
    }
    fn object_picked(&mut self) -> bool {
        true
    }
    fn object_placed(&mut self) -> bool {
        false
    }
    fn approach_object(&mut self) -> Status {
        Status::Success
    }
    fn pick_object(&mut self) -> Status {
        Status::Success
    }
    fn place_object(&mut self) -> Status {
        Status::Success
    }
}

/// A door that is open once it was pushed, a beep that succeeds at once, a clock that
/// moves by a second each time it is read.
#[derive(Default)]
struct Door {
    ticks: u32,
    opened: u32,
}

impl timed::Door for Door {
    fn now(&mut self) -> core::time::Duration {
        self.ticks += 1;
        core::time::Duration::from_secs(u64::from(self.ticks))
    }
    fn open(&mut self) -> bool {
        self.opened > 0
    }
    fn open_door(&mut self) -> Status {
        self.opened += 1;
        if self.opened >= 2 {
            Status::Success
        } else {
            Status::Running
        }
    }
    fn beep(&mut self) -> Status {
        Status::Success
    }
}

#[test]
fn proved_trees_run() {
    assert_eq!(inline::Grasp::new().tick(&mut Robot), Status::Success);
    assert_eq!(
        from_file::PickAndPlace::new().tick(&mut Robot),
        Status::Success
    );
    let mut both = timed::Both::new();
    let mut door = Door::default();
    // Tick 1: the door is pushed (Running) and the delay waits for the second after 1 s.
    assert_eq!(both.tick(&mut door), Status::Running);
    // Tick 2: the door is open, the delay has passed at 2 s, the beep sounds.
    assert_eq!(both.tick(&mut door), Status::Success);
}
