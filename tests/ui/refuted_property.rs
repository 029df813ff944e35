// A refuted property is a compile error at the property, with the counterexample.
bt_runtime::bt! {
    leaves Manipulator {
        condition object_close
        condition object_picked
        condition object_placed
        action approach_object
        action pick_object
        action place_object
    }
    tree PickAndPlace {
        sequence {
            fallback { object_close approach_object }
            fallback { object_picked pick_object }
            fallback { object_placed place_object }
        }
    }
    assert PickAndPlace {
        place_object requires !object_placed
        place_object requires object_close
    }
}

fn main() {
    let _ = PickAndPlace::new();
}
