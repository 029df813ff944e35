//! `import` in `bt_file!` (relative to the importing file) and in `bt!` (relative to
//! the crate's manifest directory): the imported trees and leaves are usable as if
//! written in place.

use bt_runtime::Status::{self, Running, Success};

mod from_file {
    bt_runtime::bt_file!("trees/errands.bt");
}

mod inline {
    bt_runtime::bt! {
        import "trees/go_to.bt"
        pub tree Twice { sequence* { GoTo(3) GoTo(3) } }
    }
}

/// Logs every call; `navigate` takes two ticks, and then the robot is there.
#[derive(Default)]
struct Sim {
    log: Vec<String>,
    ticks: std::collections::HashMap<u8, u8>,
}

macro_rules! robot_impl {
    ($trait:path) => {
        impl $trait for Sim {
            fn at(&mut self, place: u8) -> bool {
                self.log.push(format!("at({place})"));
                self.ticks.get(&place) == Some(&2)
            }
            fn navigate(&mut self, place: u8) -> Status {
                self.log.push(format!("navigate({place})"));
                let ticks = self.ticks.entry(place).or_default();
                *ticks += 1;
                if *ticks == 2 { Success } else { Running }
            }
        }
    };
}
robot_impl!(from_file::Robot);
robot_impl!(inline::Robot);

#[test]
fn a_file_with_imports_runs_its_imported_trees_with_their_arguments() {
    let mut sim = Sim::default();
    let mut tree = from_file::Errands::new();
    let statuses: Vec<Status> = (0..3).map(|_| tree.tick(&mut sim)).collect();
    assert_eq!(statuses, [Running, Running, Success]);
    assert_eq!(
        sim.log,
        [
            "at(1)",
            "navigate(1)",
            "at(1)",
            "navigate(1)",
            "at(2)",
            "navigate(2)",
            "at(1)",
            "at(2)",
            "navigate(2)",
        ]
    );
}

#[test]
fn an_inline_import_is_relative_to_the_manifest_directory() {
    let mut sim = Sim::default();
    let mut tree = inline::Twice::new();
    let statuses: Vec<Status> = (0..2).map(|_| tree.tick(&mut sim)).collect();
    assert_eq!(statuses, [Running, Success]);
    // The second `GoTo(3)` finds the robot there already.
    assert_eq!(
        sim.log,
        ["at(3)", "navigate(3)", "at(3)", "navigate(3)", "at(3)"]
    );
}
