//! The paper's Example 1 in a simulated world: a reactive pick and place.
//!
//! While the robot is picking, a person moves the object away: the tree aborts
//! `pick_object` (its halt is in the trace) and approaches again. Later the object slips
//! out of the hand while the robot places it: the tree goes back to picking. The task
//! completes anyway; no state machine had to foresee either event.
//!
//! Each attempt to pick sends the gripper its close command once, in the start hook of
//! `pick_object`, which the tree calls on the first tick of every attempt (and only
//! then): the action needs no flag of its own to know which tick is its first.
//!
//! `cargo run --example pick_and_place` prints what the leaves did, one line a tick.
//! With `-- --log`, the runtime's `StatusChangeLogger` prints the nodes whose status
//! changed instead; with `-- --json`, `JsonLinesTrace` prints the lines of `btc run --json`.

use bt_examples::Trace;
use bt_runtime::Status;
use bt_runtime::trace::{JsonLinesTrace, StatusChangeLogger, TickTrace, tick_traced};
use std::io::Stdout;

bt_runtime::bt_file!("trees/pick_and_place.bt");

/// The simulated world and the robot's actions in it.
#[derive(Default)]
struct World {
    /// Steps the robot still has to go to reach the object.
    distance: u32,
    /// Ticks spent closing the gripper on the object, in this attempt.
    grip: u32,
    /// How many close commands the gripper was sent.
    gripper_commands: u32,
    /// Ticks spent moving the object to the goal.
    carry: u32,
    holding: bool,
    placed: bool,
    trace: Trace,
}

impl Manipulator for World {
    fn object_close(&mut self) -> bool {
        let holds = self.distance == 0;
        self.trace.checked("object_close", holds)
    }

    fn object_picked(&mut self) -> bool {
        let holds = self.holding;
        self.trace.checked("object_picked", holds)
    }

    fn object_placed(&mut self) -> bool {
        let holds = self.placed;
        self.trace.checked("object_placed", holds)
    }

    fn approach_object(&mut self) -> Status {
        self.distance = self.distance.saturating_sub(1);
        let status = if self.distance == 0 {
            Status::Success
        } else {
            Status::Running
        };
        self.trace.ticked("approach_object", status)
    }

    fn start_pick_object(&mut self) {
        // A new attempt: the gripper is commanded to close, once, and closes from open.
        self.grip = 0;
        self.gripper_commands += 1;
        self.trace.started("pick_object", "gripper: close");
    }

    fn pick_object(&mut self) -> Status {
        self.grip += 1;
        let status = if self.grip >= 3 {
            self.holding = true;
            Status::Success
        } else {
            Status::Running
        };
        self.trace.ticked("pick_object", status)
    }

    fn halt_pick_object(&mut self) {
        self.trace.halted("pick_object");
    }

    fn place_object(&mut self) -> Status {
        self.carry += 1;
        let status = if self.carry >= 3 {
            self.placed = true;
            self.holding = false;
            Status::Success
        } else {
            Status::Running
        };
        self.trace.ticked("place_object", status)
    }

    fn halt_place_object(&mut self) {
        self.carry = 0;
        self.trace.halted("place_object");
    }
}

/// How the run is shown.
enum Show {
    /// The example's own line per tick.
    Leaves,
    /// The runtime's status-change logger.
    Log(StatusChangeLogger<Stdout>),
    /// The runtime's JSON-lines trace.
    Json(JsonLinesTrace<Stdout>),
}

fn main() {
    let mut show = match std::env::args().nth(1).as_deref() {
        Some("--log") => Show::Log(StatusChangeLogger::new(std::io::stdout())),
        Some("--json") => Show::Json(JsonLinesTrace::new(std::io::stdout())),
        _ => Show::Leaves,
    };
    let mut world = World {
        distance: 2,
        ..World::default()
    };
    let mut tree = PickAndPlace::new();
    for tick in 1..=30 {
        match tick {
            4 => {
                world.distance = 2;
                world
                    .trace
                    .note("a person moves the object away while the robot picks it");
            }
            9 => {
                world.holding = false;
                world
                    .trace
                    .note("the object slips out of the hand while the robot places it");
            }
            _ => {}
        }
        let status = match &mut show {
            Show::Leaves => {
                let status = tree.tick(&mut world);
                world.trace.finish(tick, status);
                status
            }
            Show::Log(trace) => traced(tick, &mut tree, &mut world, trace),
            Show::Json(trace) => traced(tick, &mut tree, &mut world, trace),
        };
        if status != Status::Running {
            eprintln!("\nthe task ended with {status:?} after {tick} ticks");
            eprintln!(
                "the gripper was sent {} close commands, one per attempt to pick",
                world.gripper_commands
            );
            return;
        }
    }
    eprintln!("\nthe task did not finish in 30 ticks");
}

/// One tick shown by one of the runtime's observers instead of the world's own trace;
/// the world's notes go to stderr, so that stdout is the observer's alone.
fn traced(
    tick: u32,
    tree: &mut PickAndPlace,
    world: &mut World,
    trace: &mut impl TickTrace,
) -> Status {
    world.trace.eprint_notes(tick);
    let status = tick_traced(tree, world, trace).expect("stdout is writable");
    world.trace.clear();
    status
}
