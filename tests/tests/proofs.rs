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

#[test]
fn proved_trees_run() {
    assert_eq!(inline::Grasp::new().tick(&mut Robot), Status::Success);
    assert_eq!(
        from_file::PickAndPlace::new().tick(&mut Robot),
        Status::Success
    );
}
