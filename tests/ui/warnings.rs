// The checker's warnings are rustc warnings at their tokens, with code and message;
// `deny(deprecated)` makes them errors here, since a compile-fail test needs one.
// `#[allow(deprecated)]` on the module around a call silences its warnings. A name
// against the style is W0202 alone: rustc's own style lints stay quiet about it.
#![deny(deprecated)]

bt_runtime::bt! {
    leaves Door {
        condition door_open
        action open_door
        action OpenWindow
    }
    pub tree Enter { fallback { force_success open_door door_open } }
}

#[allow(deprecated)]
mod quiet {
    bt_runtime::bt! {
        leaves Door { condition door_open  action open_door  action unused }
        pub tree Enter { fallback { door_open open_door } }
    }
}

mod styles {
    bt_runtime::bt! {
        leaves door_leaves { action push }
        pub tree enter_room { push }
    }
}

mod from_file {
    bt_runtime::bt_file!("../../../../tests/ui/trees/unused_leaf.bt");
}

fn main() {}
